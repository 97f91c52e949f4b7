#include "penumbra/scene/point_location.hpp"

#include "penumbra/exact/polygon_2.hpp"

#include <stdexcept>

namespace penumbra {

bool polygon_contains(const Scene& scene, int polygon, const Point_3& p) {
  // On the polygon's plane, then inside or on the boundary of its projection
  const Polygon& poly = scene.polygons[static_cast<std::size_t>(polygon)];
  std::vector<Point_3> pts = scene.points_of(poly);
  if (sgn(dot(poly.normal, p - pts[0])) != 0) return false;
  int axis = dominant_axis(poly.normal);
  std::vector<Point_2> flat;
  for (const Point_3& v : pts) flat.push_back(project(v, axis, false));
  return bounded_side(flat, project(p, axis, false)) != BoundedSide::outside;
}

std::vector<int> polygons_containing(const Scene& scene, const Point_3& p) {
  std::vector<int> out;
  for (std::size_t i = 0; i < scene.polygons.size(); ++i)
    if (polygon_contains(scene, static_cast<int>(i), p)) out.push_back(static_cast<int>(i));
  return out;
}

PointLocation locate_point(const Scene& scene, const Point_3& p, const Vector_3& n) {
  if (n.is_zero()) throw std::invalid_argument("locate_point: zero normal");
  // Among the polygons holding p whose front faces n, the one whose normal m is most nearly along
  // n: the largest cos² = (m·n)² / |m|² (|n| is common), compared exactly; ties keep the first
  PointLocation out;
  Rational best_num = 0, best_den = 1;
  for (int i : polygons_containing(scene, p)) {
    const Vector_3& m = scene.polygons[static_cast<std::size_t>(i)].normal;
    const Rational d = dot(m, n);
    if (sgn(d) <= 0) {
      if (out.kind == PointLocation::Kind::off_surface) out.kind = PointLocation::Kind::facing_away;
      continue;
    }
    const Rational num = d * d, den = dot(m, m);
    if (out.kind != PointLocation::Kind::on_front || num * best_den > best_num * den) {
      out = {PointLocation::Kind::on_front, i};
      best_num = num, best_den = den;
    }
  }
  return out;
}

} // namespace penumbra
