#pragma once
// Reference points for the line BVH (SkeletonScene::faces_near_line): the point of a rational line
// nearest the scene's centre and one an extent away along it. Doubles, far inside the BVH margin.

#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace penumbra::internal {

inline std::array<double, 3> to_doubles(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

inline std::pair<std::array<double, 3>, std::array<double, 3>> trace_refs(const SkeletonScene& s, const Point_3& p,
                                                                          const Vector_3& d) {
  std::array<double, 3> c = s.centre();
  Point_3 centre{Rational(c[0]), Rational(c[1]), Rational(c[2])};
  Point_3 near = p + Rational(dot(centre - p, d) / dot(d, d)) * d;
  std::array<double, 3> r0 = to_doubles(near), dd{to_real(d.x), to_real(d.y), to_real(d.z)};
  double len = std::sqrt(dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]);
  std::array<double, 3> r1;
  for (std::size_t k = 0; k < 3; ++k) r1[k] = r0[k] + dd[k] / len * s.extent();
  return {r0, r1};
}

} // namespace penumbra::internal
