#pragma once
// Shared by the one-sided limit tests and the fuzz target: gathering points on a receiver's
// boundary (vertices and edge midpoints, u toward its centroid), the limit form factor there, the
// ordinary exact form factor at a point, and the sum over a scene (1 in a closed scene).

#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/visible_region.hpp"

#include <cmath>
#include <vector>

namespace penumbra::limit_checks {

/// Where the solver gathers on receiver polygon `receiver`: v on its boundary, u into it.
struct GatherPoint {
  int receiver = 0;
  Point_3 v;
  Vector_3 u;
};

/// The vertex average of a polygon (inside it when it is convex).
inline Point_3 centroid(const std::vector<Point_3>& pts) {
  Vector_3 sum{0, 0, 0};
  for (const Point_3& p : pts) sum = sum + (p - Point_3{0, 0, 0});
  return Point_3{0, 0, 0} + Rational(1, static_cast<long>(pts.size())) * sum;
}

/// Every vertex and edge midpoint of polygon r, each with u = centroid - v.
inline std::vector<GatherPoint> gather_points(const Scene& s, int r) {
  std::vector<Point_3> pts = s.points_of(s.polygons[static_cast<std::size_t>(r)]);
  Point_3 c = centroid(pts);
  std::vector<GatherPoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point_3& a = pts[i];
    Point_3 mid = a + Rational(1, 2) * (pts[(i + 1) % pts.size()] - a);
    out.push_back({r, a, c - a});
    out.push_back({r, mid, c - mid});
  }
  return out;
}

/// The limit form factor at a gathering point to the whole polygon `source`, blocked by every
/// polygon, and the same from its stored contour.
struct LimitValue {
  double exact = 0;  ///< limit_form_factor on the limit region
  double stored = 0; ///< store_limit_contour's form factor
  LimitRegion view;
};

inline LimitValue limit_ff(const ExactViewer& viewer, int source, const GatherPoint& g) {
  const Scene& s = viewer.scene();
  const Vector_3& ns = s.polygons[static_cast<std::size_t>(source)].normal;
  const Vector_3& n = s.polygons[static_cast<std::size_t>(g.receiver)].normal;
  LimitValue out;
  out.view = viewer.limit_region(Element::whole(s, source), g.v, g.u);
  std::vector<std::vector<Point_3>> loops = out.view.region.point_loops();
  Point_3 plane_point = s.points_of(s.polygons[static_cast<std::size_t>(source)])[0];
  out.exact = limit_form_factor(plane_point, ns, loops, g.v, n, g.u).value;
  StoredContour stored = store_limit_contour(out.view.region, ns, n, g.u);
  out.stored = stored.form_factor({to_real(n.x), to_real(n.y), to_real(n.z)});
  return out;
}

/// The ordinary exact form factor at p with normal n to the whole polygon `source`, blocked by every polygon.
inline double exact_ff(const ExactViewer& viewer, int source, const Point_3& p, const Vector_3& n) {
  const Scene& s = viewer.scene();
  VisibleRegion r = viewer.visible_region(source, p);
  std::vector<std::vector<Point_3>> loops = r.point_loops();
  Point_3 plane_point = s.points_of(s.polygons[static_cast<std::size_t>(source)])[0];
  return contour_form_factor(plane_point, s.polygons[static_cast<std::size_t>(source)].normal, loops, p, n).value;
}

/// Σ over every polygon but the receiver of the limit form factor (exact, and stored).
struct LimitSum {
  double exact = 0, stored = 0;
};

inline LimitSum limit_sum(const ExactViewer& viewer, const GatherPoint& g) {
  LimitSum sum;
  for (std::size_t s = 0; s < viewer.scene().polygons.size(); ++s) {
    if (static_cast<int>(s) == g.receiver) continue;
    LimitValue f = limit_ff(viewer, static_cast<int>(s), g);
    sum.exact += f.exact;
    sum.stored += f.stored;
  }
  return sum;
}

} // namespace penumbra::limit_checks
