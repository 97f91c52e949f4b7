#pragma once
// RapidCheck generators shared by all test files (STYLE.md "Tests"): exact points on small integer
// lattices, where degeneracy is common, and exact transformations for invariance properties.

#include "penumbra/exact/point.hpp"

#include <rapidcheck.h>

#include <array>

namespace penumbra::test {

/// A point with integer coordinates in [-range, range]: collinear and coplanar sets are common.
inline rc::Gen<Point_3> lattice_point(int range = 3) {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange(-range, range + 1), rc::gen::inRange(-range, range + 1),
                                     rc::gen::inRange(-range, range + 1)),
                      [](const std::tuple<int, int, int>& t) {
                        return Point_3{std::get<0>(t), std::get<1>(t), std::get<2>(t)};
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
