#pragma once
// Closed-form form factors from Howell's catalogue (../shared/notes/reference-values.md sec. 4.1,
// 4.2) and small builders of exact regions for the formfactor tests.

#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace penumbra::test {

/// Differential element at the origin, normal +z, to the rectangle [0,a]×[0,b] at height c
/// (Howell B-3; notes sec. 4.1), as a function of A = a/c, B = b/c. Odd in A and in B, so signed
/// arguments give the signed corner rectangles of a superposition.
template <class T = double>
T parallel_corner(T A, T B) {
  const T sa = std::sqrt(1 + A * A), sb = std::sqrt(1 + B * B);
  return (A / sa * std::atan(B / sa) + B / sb * std::atan(A / sb)) / (2 * std::numbers::pi_v<T>);
}

/// Element at (px, py, 0) with normal +z to the rectangle [x0,x1]×[y0,y1] at height c > 0, by
/// superposition of four signed corner rectangles. Evaluated in long double: the four terms can
/// cancel (a small rectangle far off the normal), and the reference must stay the more accurate.
inline double parallel_rectangle(double px, double py, double x0, double x1, double y0, double y1, double c) {
  auto f = [&](long double x, long double y) { return parallel_corner<long double>((x - px) / c, (y - py) / c); };
  return static_cast<double>(f(x1, y1) - f(x0, y1) - f(x1, y0) + f(x0, y0));
}

/// Element at the origin, normal +z, to the rectangle in the plane y = d, x in [0,w], z in [0,h]
/// (Howell B-?, notes sec. 4.2): an edge in the element's plane, the element facing a corner.
inline double perpendicular_corner(double w, double d, double h) {
  const double s = std::sqrt(d * d + h * h);
  return (std::atan(w / d) - d / s * std::atan(w / s)) / (2 * std::numbers::pi);
}

/// The quadrilateral o, o+e1, o+e1+e2, o+e2: its front normal is e1 × e2.
inline std::vector<Point_3> quad(const Point_3& o, const Vector_3& e1, const Vector_3& e2) {
  return {o, o + e1, o + e1 + e2, o + e2};
}

/// A region of one or more loops, its plane and front normal taken from the first loop.
inline Region3 region(std::vector<std::vector<Point_3>> loops) {
  Region3 r;
  r.normal = newell_normal(loops.at(0));
  r.plane_point = loops[0][0];
  r.loops = std::move(loops);
  return r;
}

inline std::vector<Point_3> reversed(std::vector<Point_3> loop) {
  std::reverse(loop.begin(), loop.end());
  return loop;
}

/// The six walls of the box [lo, hi], each facing inward.
inline std::vector<std::vector<Point_3>> inward_box(const Point_3& lo, const Point_3& hi) {
  const Rational dx = hi.x - lo.x, dy = hi.y - lo.y, dz = hi.z - lo.z;
  const Vector_3 X{dx, 0, 0}, Y{0, dy, 0}, Z{0, 0, dz};
  return {quad(lo, X, Y),                         // z = lo, facing +z
          quad(Point_3{lo.x, lo.y, hi.z}, Y, X),  // z = hi, facing -z
          quad(lo, Y, Z),                         // x = lo, facing +x
          quad(Point_3{hi.x, lo.y, lo.z}, Z, Y),  // x = hi, facing -x
          quad(lo, Z, X),                         // y = lo, facing +y
          quad(Point_3{lo.x, hi.y, lo.z}, X, Z)}; // y = hi, facing -y
}

inline double ff(const Region3& r, const Point_3& p, const Vector_3& n) { return contour_form_factor(r, p, n).value; }

} // namespace penumbra::test
