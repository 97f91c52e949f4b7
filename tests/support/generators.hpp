#pragma once
// RapidCheck generators shared by all test files (STYLE.md "Tests"): exact points on small integer
// lattices, where degeneracy is common; configurations that are degenerate on purpose (coplanar
// sets, aligned points, triangles sharing an edge, boxes touching along a face, an edge or a
// corner); and exact transformations for invariance properties.

#include "penumbra/exact/point.hpp"
#include "penumbra/exact/predicates.hpp"

#include <rapidcheck.h>

#include <algorithm>
#include <array>
#include <vector>

namespace penumbra::test {

/// A point with integer coordinates in [-range, range]: collinear and coplanar sets are common.
inline rc::Gen<Point_3> lattice_point(int range = 3) {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange(-range, range + 1), rc::gen::inRange(-range, range + 1),
                                     rc::gen::inRange(-range, range + 1)),
                      [](const std::tuple<int, int, int>& t) {
                        return Point_3{std::get<0>(t), std::get<1>(t), std::get<2>(t)};
                      });
}

/// An integer vector with coordinates in [-range, range], not zero.
inline rc::Gen<Vector_3> lattice_vector(int range = 2) {
  return rc::gen::suchThat(rc::gen::map(lattice_point(range), [](const Point_3& p) { return p - Point_3{0, 0, 0}; }),
                           [](const Vector_3& v) { return !(v == Vector_3{0, 0, 0}); });
}

/// `n` distinct lattice points on one plane: o + i u + j v for small integers i, j and two
/// non-parallel lattice vectors u, v. Every four of them are exactly coplanar; many triples are
/// collinear too.
inline rc::Gen<std::vector<Point_3>> coplanar_points(int n) {
  return rc::gen::exec([n] {
    Point_3 o = *lattice_point(3);
    auto [u, v] = *rc::gen::suchThat(rc::gen::pair(lattice_vector(), lattice_vector()),
                                     [](const std::pair<Vector_3, Vector_3>& uv) {
                                       return !(cross(uv.first, uv.second) == Vector_3{0, 0, 0});
                                     });
    // n distinct (i, j) in [-3, 3]^2, as distinct indices into the 49 of them
    std::vector<int> ij = *rc::gen::unique<std::vector<int>>(static_cast<std::size_t>(n), rc::gen::inRange(0, 49));
    std::vector<Point_3> pts;
    for (int k : ij) pts.push_back(o + (Rational(k / 7 - 3) * u + Rational(k % 7 - 3) * v));
    return pts;
  });
}

/// `n` distinct points on one lattice line, in order along it: o + k d for increasing integers k.
inline rc::Gen<std::vector<Point_3>> aligned_points(int n) {
  return rc::gen::exec([n] {
    Point_3 o = *lattice_point(3);
    Vector_3 d = *lattice_vector();
    std::vector<int> ks = *rc::gen::unique<std::vector<int>>(static_cast<std::size_t>(n), rc::gen::inRange(-6, 7));
    std::sort(ks.begin(), ks.end());
    std::vector<Point_3> pts;
    for (int k : ks) pts.push_back(o + Rational(k) * d);
    return pts;
  });
}

/// Two triangles (a, b, c) and (b, a, d) sharing the edge ab, c and d off its line. Coplanar on
/// purpose in about half the cases (d then on either side of ab, or on c's).
struct SharedEdge {
  Point_3 a, b, c, d;
};

inline rc::Gen<SharedEdge> shared_edge() {
  return rc::gen::exec([] {
    SharedEdge s;
    s.a = *lattice_point(3);
    s.b = *rc::gen::suchThat(lattice_point(3), [&](const Point_3& p) { return !(p == s.a); });
    s.c = *rc::gen::suchThat(lattice_point(3), [&](const Point_3& p) { return !collinear(s.a, s.b, p); });
    if (*rc::gen::arbitrary<bool>()) {
      // in the plane (a, b, c): d = a + i (b - a) + j (c - a), j != 0
      int i = *rc::gen::inRange(-2, 3), j = *rc::gen::element(-2, -1, 1, 2);
      s.d = s.a + (Rational(i) * (s.b - s.a) + Rational(j) * (s.c - s.a));
    } else {
      s.d = *rc::gen::suchThat(lattice_point(3), [&](const Point_3& p) { return !collinear(s.a, s.b, p); });
    }
    return s;
  });
}

/// An axis-aligned box with integer corners, lo < hi on every axis.
struct LatticeBox {
  std::array<int, 3> lo{}, hi{};
};

/// Two boxes whose interiors are disjoint and whose boundaries meet in a set of dimension `touch`:
/// 2 (a face on a face), 1 (along an edge) or 0 (at a corner). B lies beyond A's upper side on the
/// first `3 - touch` axes and its extent overlaps A's with positive length on the others (sharing
/// an end point in some cases, the common degeneracy of stacked boxes).
struct TouchingBoxes {
  LatticeBox a, b;
  int touch = 2;
};

inline rc::Gen<TouchingBoxes> touching_boxes() {
  return rc::gen::exec([] {
    TouchingBoxes t;
    t.touch = *rc::gen::element(0, 1, 2);
    for (std::size_t k = 0; k < 3; ++k) {
      t.a.lo[k] = *rc::gen::inRange(-3, 1);
      t.a.hi[k] = t.a.lo[k] + *rc::gen::inRange(1, 4);
      if (static_cast<int>(k) < 3 - t.touch) {
        t.b.lo[k] = t.a.hi[k]; // beyond A on this axis, touching
      } else {
        // overlapping extent: b.lo < a.hi and b.hi > a.lo
        t.b.lo[k] = *rc::gen::inRange(t.a.lo[k] - 2, t.a.hi[k]);
      }
      int lo_min = std::max(t.b.lo[k] + 1, static_cast<int>(k) < 3 - t.touch ? 0 : t.a.lo[k] + 1);
      t.b.hi[k] = *rc::gen::inRange(lo_min, lo_min + 3);
    }
    return t;
  });
}

/// An exact similarity of space: a signed axis permutation (the 48 rotations and mirrors of the
/// cube), a scale by a power of two, and an integer translation. Maps lattice points to lattice
/// points, preserves collinearity, coplanarity and contact exactly.
struct ExactTransform {
  std::array<int, 3> perm{0, 1, 2};
  std::array<int, 3> sign{1, 1, 1};
  int scale_log2 = 0;
  std::array<int, 3> shift{0, 0, 0};

  bool is_mirror() const {
    int parity = 0; // permutation parity
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) parity += perm[static_cast<std::size_t>(i)] > perm[static_cast<std::size_t>(j)];
    return ((parity % 2) != 0) != (sign[0] * sign[1] * sign[2] < 0);
  }

  Point_3 operator()(const Point_3& p) const {
    const Rational c[3] = {p.x, p.y, p.z};
    Rational s = scale_log2 >= 0 ? Rational(1 << scale_log2) : Rational(1, 1 << -scale_log2);
    Rational out[3];
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = sign[i] * c[static_cast<std::size_t>(perm[i])] * s + shift[i];
    return {out[0], out[1], out[2]};
  }
};

inline rc::Gen<ExactTransform> exact_transform() {
  return rc::gen::map(
      rc::gen::tuple(rc::gen::inRange(0, 6), rc::gen::inRange(0, 8), rc::gen::inRange(-3, 4),
                     rc::gen::tuple(rc::gen::inRange(-50, 51), rc::gen::inRange(-50, 51), rc::gen::inRange(-50, 51))),
      [](const std::tuple<int, int, int, std::tuple<int, int, int>>& t) {
        static const std::array<std::array<int, 3>, 6> perms = {
            {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
        ExactTransform x;
        x.perm = perms[static_cast<std::size_t>(std::get<0>(t))];
        int s = std::get<1>(t);
        x.sign = {(s & 1) ? -1 : 1, (s & 2) ? -1 : 1, (s & 4) ? -1 : 1};
        x.scale_log2 = std::get<2>(t);
        x.shift = {std::get<0>(std::get<3>(t)), std::get<1>(std::get<3>(t)), std::get<2>(std::get<3>(t))};
        return x;
      });
}

} // namespace penumbra::test
