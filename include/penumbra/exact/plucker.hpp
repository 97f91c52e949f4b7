#pragma once
// Exact lines in Plücker coordinates and the line-space predicates of the Visibility Skeleton
// (paper sec. 2; DDP97 sec. 3): side of two lines, incidence of a point, stabbing of a segment,
// and the line through a point and two lines (the VEE construction).

#include "penumbra/exact/point.hpp"
#include "penumbra/exact/predicates.hpp"

#include <optional>
#include <ostream>

namespace penumbra {

/// An oriented line with exact Plücker coordinates: direction d = q - p and moment m = p × q for
/// two distinct points p, q on it. Coordinates depend on the chosen points up to a positive factor
/// (when the orientation is kept), so compare lines with same_line(), not field by field.
struct PluckerLine {
  Vector_3 d; ///< direction q - p, never zero
  Vector_3 m; ///< moment p × q = p × d, the same for every point p of the line

  /// The line through p and q, oriented from p to q.
  /// Precondition: p != q (checked: throws std::invalid_argument).
  static PluckerLine through(const Point_3& p, const Point_3& q);
};

/// Whether a and b are the same unoriented line: their coordinates are proportional.
/// Exact: degree 2.
bool same_line(const PluckerLine& a, const PluckerLine& b);

/// Side of line b relative to line a: sign of the permuted inner product d_a·m_b + d_b·m_a of their
/// Plücker coordinates, which equals (p_a - p_b)·(d_a × d_b) for any points p_a, p_b on the lines.
/// Symmetric: side(a, b) == side(b, a); reversing either line flips it.
/// Exact: degree 3 in the coordinates of the defining points.
/// Degenerate: zero iff the lines are coplanar (they meet or are parallel, or coincide).
/// Ref: DDP97 sec. 3; paper sec. 2.
Sign side(const PluckerLine& a, const PluckerLine& b);

/// Moment of the line about point p: m - p × d. Zero iff p lies on the line; otherwise the normal
/// of the plane through p and the line (the VEE construction's planes).
/// Exact: degree 2.
Vector_3 moment_about(const PluckerLine& l, const Point_3& p);

/// Whether p lies on the line (incidence). Exact: degree 2 (moment_about(l, p) == 0).
bool contains(const PluckerLine& l, const Point_3& p);

/// The point of the line closest to the origin: (d × m) / (d·d). Exact: rational.
Point_3 closest_point_to_origin(const PluckerLine& l);

/// How a line meets the closed segment [a, b].
enum class SegmentStab {
  miss,      ///< no common point (skew, parallel, or coplanar but crossing the segment's line outside it)
  interior,  ///< crosses the segment at one point strictly between a and b
  at_source, ///< passes through a only
  at_target, ///< passes through b only
  along,     ///< contains the whole segment (Degenerate: the line is the segment's supporting line)
};

/// Where line l meets the closed segment [a, b].
/// Precondition: a != b (checked: throws std::invalid_argument).
/// Exact: degree 4 (side, then signs of coplanar moments).
/// Degenerate: at_source / at_target when l passes through an endpoint; along when l contains the
/// segment. A line parallel to the segment in its plane is a miss.
SegmentStab classify_segment(const PluckerLine& l, const Point_3& a, const Point_3& b);

/// The lines through a point p that meet two lines l1 and l2 (a VEE node when l1 and l2 are edge lines).
struct PointLinesResult {
  enum class Kind {
    one,           ///< exactly one line, meeting l1 and l2 at finite points
    at_infinity,   ///< the only candidate is parallel to l1 or to l2: no line meets both at finite points
    point_on_line, ///< p lies on l1 or l2: infinitely many (Degenerate: every line through p meeting the other)
    coplanar,      ///< p, l1 and l2 lie in one plane: infinitely many (Degenerate: the pencil in that plane)
  };
  Kind kind = Kind::coplanar;
  /// For one and at_infinity: the line, through p, direction (n1 × n2) for the planes' normals.
  std::optional<PluckerLine> line;
  /// For one: where the line meets l1 and l2. For at_infinity: the one that is finite, if any.
  std::optional<Point_3> on_first, on_second;
};

/// The line through p meeting l1 and l2: the intersection of the planes (p, l1) and (p, l2).
/// Exact: rational; the line's coordinates have degree 5, the meeting points are rational.
/// Degenerate: tagged in the result (Kind), never an exception.
/// Ref: paper sec. 2 (VEE nodes); DDP97 sec. 3.
PointLinesResult line_through_point_and_two_lines(const Point_3& p, const PluckerLine& l1, const PluckerLine& l2);

/// Where line l meets line g, given coplanar non-parallel lines: the unique common point.
/// Returns nullopt when they are parallel or skew or the same line. Exact: rational.
std::optional<Point_3> meeting_point(const PluckerLine& l, const PluckerLine& g);

std::ostream& operator<<(std::ostream& os, const PluckerLine& l);

} // namespace penumbra
