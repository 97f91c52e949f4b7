#include "penumbra/scene/point_location.hpp"

#include "penumbra/exact/polygon_2.hpp"

#include <stdexcept>

namespace penumbra {

std::vector<int> polygons_containing(const Scene& scene, const Point_3& p) {
  std::vector<int> out;
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
    // On the polygon's plane, then inside or on the boundary of its projection
    const Polygon& poly = scene.polygons[i];
    std::vector<Point_3> pts = scene.points_of(poly);
    if (sgn(dot(poly.normal, p - pts[0])) != 0) continue;
    int axis = dominant_axis(poly.normal);
    std::vector<Point_2> flat;
    for (const Point_3& v : pts) flat.push_back(project(v, axis, false));
    if (bounded_side(flat, project(p, axis, false)) != BoundedSide::outside) out.push_back(static_cast<int>(i));
  }
  return out;
}

PointLocation locate_point(const Scene& scene, const Point_3& p, const Vector_3& n) {
  if (n.is_zero()) throw std::invalid_argument("locate_point: zero normal");
  PointLocation out;
  for (int i : polygons_containing(scene, p)) {
    if (sgn(dot(scene.polygons[static_cast<std::size_t>(i)].normal, n)) > 0) return {PointLocation::Kind::on_front, i};
    out.kind = PointLocation::Kind::facing_away;
  }
  return out;
}

} // namespace penumbra
