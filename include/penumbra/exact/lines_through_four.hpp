#pragma once
// Lines through four lines (E4 nodes of the Visibility Skeleton, paper sec. 2), exactly: the
// transversals are the roots of a quadratic, so their coordinates are QuadraticNumbers a + b·√Δ.
//
// Derivation. Let line k (the parameter line) be X(t) = A + t·e, A = p_k, e = q_k - p_k, and let the
// other three lines be L_i = (d_i, m_i). The plane through X and L_i has normal
//     n_i(t) = m_i - X(t) × d_i = u_i + t·v_i,   u_i = m_i - A × d_i,   v_i = d_i × e
// (moment_about in plucker.hpp). A line through X meets (or is parallel to) all three L_i iff it lies
// in the three planes, which for X on none of the L_i and distinct planes happens iff the normals are
// linearly dependent:
//     f(t) = det[n_1(t), n_2(t), n_3(t)] = c + b·t + a·t² = 0.
// The t³ coefficient det[v_1, v_2, v_3] vanishes (all v_i are orthogonal to e), so f is a quadratic:
//     c = det[u1,u2,u3],  b = det[v1,u2,u3] + det[u1,v2,u3] + det[u1,u2,v3],
//     a = det[v1,v2,u3] + det[v1,u2,v3] + det[u1,v2,v3].
// (Homogeneously f is the quadric through L_1, L_2, L_3 restricted to line k; its roots are where
// line k pierces it.) Each root t gives the transversal through X(t) with direction n_i × n_j for the
// first pair of non-parallel normals; it meets line i at p_i + t_i (q_i - p_i) with
//     t_i = ((X - p_i) × D)·((q_i - p_i) × D) / |(q_i - p_i) × D|².
// Roots: a ≠ 0: t = (-b ± √Δ) / (2a), Δ = b² - 4ac (two, one double, or none); a = 0: one root at
// infinity (a transversal parallel to line k, not listed: it meets no finite segment of line k).
// When f ≡ 0 (every point of line k lies on a transversal of the other three) the next line is
// taken as parameter line; if f ≡ 0 for all four (four lines of one regulus, through one point, in
// one plane, ...) there are infinitely many transversals. There are too when, at a root, no two of
// the planes through X(t) are distinct (they coincide, or X(t) lies on two generators): a pencil
// through X(t); and when the same holds at the point at infinity of line k, whose planes are
// v_i·X = v_i·p_i (parallel distinct planes meet in one line at infinity, not a pencil).
// Infinitely many is meant projectively, as the Plücker count (a 2-dimensional null space meeting the
// Klein quadric in 0, 1 or 2 points, or more): lines meeting a generator at infinity count.

#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/plucker.hpp"
#include "penumbra/exact/quadratic_number.hpp"

#include <array>
#include <optional>
#include <vector>

namespace penumbra {

/// A generator line of an E4 node, given by two distinct points (usually an edge's endpoints, so that
/// parameter t in [0, 1] is the edge).
struct E4Generator {
  Point_3 p, q;
};

/// One transversal of the four lines.
struct E4Line {
  QuadraticPoint_3 point;      ///< where it meets the parameter line
  QuadraticVector_3 direction; ///< never zero
  /// Parameter along generator i (point p_i + t_i (q_i - p_i)); nullopt when the transversal is
  /// parallel to generator i (it meets it at infinity).
  std::array<std::optional<QuadraticNumber>, 4> t;
  /// The meeting points themselves, nullopt as t.
  std::array<std::optional<QuadraticPoint_3>, 4> meets;
};

struct E4Result {
  enum class Kind {
    none,            ///< no finite transversal (Δ < 0, or all roots at infinity)
    one,             ///< one (a double root: Δ = 0, or one root at infinity)
    two,             ///< two distinct transversals, ordered along the first generator
    infinitely_many, ///< Degenerate: a regulus, concurrent or coplanar generators, or a pencil at a root
  };
  Kind kind = Kind::none;
  /// For infinitely_many: which family (Degenerate: tag coplanar_generators or parallel_edges).
  enum class Family {
    none,               ///< finitely many lines
    quadric,            ///< f ≡ 0 on every generator: a regulus, concurrent or coplanar generators, parallel ones
    pencil,             ///< at a root, the three planes coincide or two generators meet: a pencil there
    pencil_at_infinity, ///< the same at the point at infinity of the parameter line: lines parallel to it
  };
  Family family = Family::none;
  /// 0, 1 or 2 lines. Two lines come in increasing t[0] when both meet generator 0 at finite points,
  /// otherwise in increasing parameter along the parameter line.
  std::vector<E4Line> lines;
  int parameter_line = 0;    ///< the generator whose parametrisation gave f (0 unless f ≡ 0 on it)
  Rational a, b, c;          ///< f(t) = a t² + b t + c on the parameter line (all zero: infinitely_many)
  Rational discriminant;     ///< b² - 4ac
  int roots_at_infinity = 0; ///< roots of f lost to a = 0: transversals parallel to the parameter line
};

/// The lines meeting four lines.
/// Precondition: p != q for each generator (checked: throws std::invalid_argument).
/// Exact: yes, in QuadraticNumber with radicand Δ (degree 12 in the input coordinates); Δ a perfect
/// square gives rational lines.
/// Degenerate: infinitely_many is a result, not a failure; transversals parallel to a generator have
/// no t for it; lines of the configuration that coincide with a generator are reported like others.
/// Cost: a few hundred rational operations.
/// Ref: paper sec. 2 (E4 nodes); Teller & Hohmeyer, "Determining the lines through four lines" (1999).
E4Result lines_through_four(const std::array<E4Generator, 4>& generators);

/// The filter of lines_through_four: true when interval arithmetic proves that its result is not
/// infinitely_many and that none of its lines meets all four generators strictly between their p
/// and q (the quadratic on generator 0 has no real root, or each root's transversal exists and
/// certainly meets some generator outside (0, 1), or is parallel to it). False: undecided, the exact
/// computation decides. A true is certain. Cost: a few hundred interval operations, no allocation.
bool certainly_none_inside(const std::array<E4Generator, 4>& generators);
/// The same from enclosures of the generators' end points (p[i], q[i]), for callers that keep them.
bool certainly_none_inside(const std::array<IntervalVector_3, 4>& p, const std::array<IntervalVector_3, 4>& q);

/// Side of a rational line relative to a transversal: the permuted inner product evaluated exactly.
/// Exact: yes. Degenerate: zero iff they are coplanar (what every generator must give).
Sign side(const E4Line& transversal, const PluckerLine& l);

} // namespace penumbra
