#pragma once
// Checks of visibility events on a receiver (skeleton/events.hpp) against the exact Boolean viewer
// (view/visible_region.hpp), shared by the property tests and the events fuzz target:
//   - across an event the view changes: points just on its two sides have different combinatorial
//     views (the multiset of region vertices by kind and generators), one side of a light boundary
//     sees the whole source and one side of an umbra boundary sees none of it;
//   - away from every event it does not: two nearby receiver points joined by a segment that meets
//     no event have the same combinatorial view;
//   - a conic event's polyline vertices lie on the regulus of its three edges (each is on a line
//     meeting all three, tested with coplanarity, not with the event's own construction).

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/skeleton/events.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"
#include "penumbra/view/element.hpp"
#include "penumbra/view/visible_region.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace penumbra::event_checks {

/// The skeleton, the exact viewer and an event finder of one scene.
struct EventSetup {
  explicit EventSetup(const Scene& s)
      : scene(s), adjacency(Adjacency::build(s)), sk(std::make_unique<SkeletonScene>(s, adjacency)),
        nodes(SkeletonNodes::find(*sk)), viewer(std::make_unique<ExactViewer>(s)),
        finder(std::make_unique<EventFinder>(*sk, nodes, *viewer, find_contacts(s))) {}
  const Scene& scene;
  Adjacency adjacency;
  std::unique_ptr<SkeletonScene> sk;
  SkeletonNodes nodes;
  std::unique_ptr<ExactViewer> viewer;
  std::unique_ptr<EventFinder> finder;
};

/// The combinatorial view of `source` from p: each region vertex as its kind and generators, sorted.
inline std::vector<std::string> view_key(const VisibleRegion& r) {
  std::vector<std::string> out;
  for (const auto& loop : r.loops)
    for (const RegionVertex& v : loop) {
      std::ostringstream s;
      s << to_string(v.kind);
      for (const ViewGenerator& g : v.generators) s << ' ' << to_string(g.kind) << ':' << g.polygon << '.' << g.index;
      out.push_back(s.str());
    }
  std::sort(out.begin(), out.end());
  return out;
}
inline std::vector<std::string> view_key(const ExactViewer& viewer, int source, const Point_3& p) {
  return view_key(viewer.visible_region(source, p));
}

/// Whether x lies in the interior of polygon f (on its plane).
inline bool strictly_inside(const Scene& scene, int f, const Point_3& x) {
  const Polygon& p = scene.polygons[static_cast<std::size_t>(f)];
  int axis = dominant_axis(p.normal);
  std::vector<Point_2> ring;
  for (int v : p.vertices) ring.push_back(project(scene.vertices[static_cast<std::size_t>(v)], axis, false));
  return polygon_contains(scene, f, x) && bounded_side(ring, project(x, axis, false)) == BoundedSide::inside;
}

/// A dyadic rational close to x (x > 0): 2^floor(log2 x).
inline Rational dyadic_below(double x) {
  int e = static_cast<int>(std::floor(std::log2(x)));
  Rational r = e >= 0 ? Rational(mpz_class(1) << e) : Rational(mpz_class(1), mpz_class(1) << -e);
  r.canonicalize();
  return r;
}

/// The in-plane normal of the event's curve at its sample point (exact, not unit).
inline Vector_3 curve_normal(const ReceiverFrame& f, const Vector_3& receiver_normal, const ReceiverEvent& e) {
  if (e.shape == EventShape::segment) return cross(receiver_normal, e.ends[1].rational - e.ends[0].rational);
  Point_2 s = f.coordinates(e.sample);
  const std::vector<Rational>& c = e.conic;
  Rational ga = 2 * c[0] * s.x + c[1] * s.y + c[3], gb = c[1] * s.x + 2 * c[2] * s.y + c[4];
  return (ga / dot(f.u, f.u)) * f.u + (gb / dot(f.v, f.v)) * f.v;
}

inline double length(const Vector_3& v) { return std::sqrt(to_real(dot(v, v))); }

/// Whether x lies on a line meeting the three lines p[k] + t u[k]: the planes through x and the
/// first two lines meet in a line (x, w) coplanar with the third.
inline bool on_regulus(const std::array<Point_3, 3>& p, const std::array<Vector_3, 3>& u, const Point_3& x) {
  Vector_3 n0 = cross(p[0] - x, u[0]), n1 = cross(p[1] - x, u[1]);
  Vector_3 w = cross(n0, n1);
  if (w.is_zero()) return true; // x on one of the lines, or the planes coincide: every line through x in them
  return sgn(dot(cross(w, u[2]), p[2] - x)) == 0;
}

struct SideResult {
  std::size_t checked = 0, skipped = 0;
  std::size_t degenerate_unchanged = 0; ///< degenerate events with the same view on both sides
  std::vector<std::string> failures;
};

/// The views on the two sides of every event differ; light and umbra boundaries bound what they say.
inline SideResult check_sides(const EventSetup& s, const ReceiverEvents& events) {
  SideResult out;
  const Polygon& r = s.scene.polygons[static_cast<std::size_t>(events.receiver)];
  const Vector_3& full = s.scene.polygons[static_cast<std::size_t>(events.source)].normal;
  double diam = polygon_diameter(s.scene, events.receiver);
  const double source_area = s.scene.polygons[static_cast<std::size_t>(events.source)].area;
  for (const ReceiverEvent& e : events.events) {
    Vector_3 w = curve_normal(events.frame, r.normal, e);
    if (w.is_zero()) {
      ++out.skipped;
      continue;
    }
    Vector_3 step = dyadic_below(diam * std::ldexp(1.0, -24) / length(w)) * w;
    Point_3 plus = e.sample + step, minus = e.sample + (-step);
    if (!polygon_contains(s.scene, events.receiver, plus) || !polygon_contains(s.scene, events.receiver, minus)) {
      ++out.skipped;
      continue;
    }
    ++out.checked;
    VisibleRegion a = s.viewer->visible_region(events.source, plus), b = s.viewer->visible_region(events.source, minus);
    std::string where = to_string(e.support) + " at " + to_string(e.sample);
    // A degenerate event may change nothing: lines in a blocker's plane (Fv and FE events) see a
    // face edge-on that shrinks to nothing from both sides; a tagged coincidence (a blocker's vertex
    // on the source's edge, an edge along another) can leave the same generators on both sides.
    // Untagged arcs of other types must change the view.
    bool degenerate = e.support.type == ArcType::Fv || e.support.type == ArcType::FE || !e.tags.empty();
    if (degenerate && view_key(a) == view_key(b)) {
      ++out.degenerate_unchanged;
      continue;
    }
    if (view_key(a) == view_key(b)) out.failures.push_back("the same view on both sides of " + where);
    // The kind is a one-sided limit: on one side the hidden area (umbra boundary) or the visible
    // one's deficit (light boundary) is zero, or shrinks with the offset (by at least 16 when the
    // offset shrinks by 256, as a degenerate sliver's does: linearly)
    if (e.kind == EventKind::penumbra_interior) continue;
    Vector_3 tiny = dyadic_below(1.0 / 256) * step;
    VisibleRegion a2 = s.viewer->visible_region(events.source, e.sample + tiny),
                  b2 = s.viewer->visible_region(events.source, e.sample + (-tiny));
    auto measure = [&](const VisibleRegion& x) {
      return e.kind == EventKind::umbra_boundary ? (x.vector_area_2x().is_zero() ? 0.0 : x.area())
                                                 : (x.vector_area_2x() == full ? 0.0 : source_area - x.area());
    };
    auto limit_zero = [&](const VisibleRegion& far, const VisibleRegion& near) {
      return measure(near) == 0 || measure(near) * 16 <= measure(far);
    };
    if (!limit_zero(a, a2) && !limit_zero(b, b2))
      out.failures.push_back(std::string("neither side of the ") + std::string(to_string(e.kind)) + " " + where +
                             " tends to " + (e.kind == EventKind::umbra_boundary ? "the umbra" : "the whole source"));
  }
  return out;
}

/// 2D segment intersection, closed, exact.
inline bool segments_meet(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& d) {
  auto o = [](const Point_2& p, const Point_2& q, const Point_2& r) { return static_cast<int>(orientation(p, q, r)); };
  int d1 = o(a, b, c), d2 = o(a, b, d), d3 = o(c, d, a), d4 = o(c, d, b);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto on = [&](const Point_2& p, const Point_2& q, const Point_2& x) {
    return o(p, q, x) == 0 && std::min(p.x, q.x) <= x.x && x.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= x.y &&
           x.y <= std::max(p.y, q.y);
  };
  return on(a, b, c) || on(a, b, d) || on(c, d, a) || on(c, d, b);
}

inline double distance_2d(const Point_2& a, const Point_2& b, const Point_2& x) {
  double ax = to_real(a.x), ay = to_real(a.y), bx = to_real(b.x), by = to_real(b.y), px = to_real(x.x),
         py = to_real(x.y);
  double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(ax + t * dx - px, ay + t * dy - py);
}

struct AwayResult {
  std::size_t checked = 0, separated = 0;
  std::vector<std::string> failures;
};

/// Random nearby pairs of points of the receiver: where no event separates them, their views of
/// the source are combinatorially the same.
inline AwayResult check_away(const EventSetup& s, const ReceiverEvents& events, int pairs, unsigned seed) {
  AwayResult out;
  const Polygon& r = s.scene.polygons[static_cast<std::size_t>(events.receiver)];
  std::vector<Point_3> v = s.scene.points_of(r);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(1, 1023);
  // Frame coordinates of every event's polyline
  std::vector<std::vector<Point_2>> curves;
  for (const ReceiverEvent& e : events.events) {
    std::vector<Point_2> c;
    for (const Point_3& x : e.polyline) c.push_back(events.frame.coordinates(x));
    curves.push_back(c);
  }
  Point_2 u0 = events.frame.coordinates(v[0]), u1 = events.frame.coordinates(v[1]);
  double frame_scale =
      std::hypot(to_real(u1.x - u0.x), to_real(u1.y - u0.y)) / polygon_diameter(s.scene, events.receiver);
  for (int k = 0; k < pairs; ++k) {
    // q: a random point of a fan triangle; q2: q moved by up to 1/64 of the triangle's size
    std::size_t t = 1 + static_cast<std::size_t>(rng() % (v.size() - 2));
    Rational a(coord(rng), 1024), b(coord(rng), 1024);
    a.canonicalize();
    b.canonicalize();
    if (a + b >= 1) {
      a = 1 - a;
      b = 1 - b;
    }
    Point_3 q = v[0] + a * (v[t] - v[0]) + b * (v[t + 1] - v[0]);
    Rational da(coord(rng) - 512, 1 << 16), db(coord(rng) - 512, 1 << 16);
    da.canonicalize();
    db.canonicalize();
    Point_3 q2 = q + da * (v[t] - v[0]) + db * (v[t + 1] - v[0]);
    if (a + b == 1 || !strictly_inside(s.scene, events.receiver, q2)) continue; // a boundary's view is a limit
    Point_2 a2 = events.frame.coordinates(q), b2 = events.frame.coordinates(q2);
    bool separated = false;
    for (const auto& c : curves)
      for (std::size_t i = 0; i + 1 < c.size() && !separated; ++i)
        separated = segments_meet(a2, b2, c[i], c[i + 1]) ||
                    std::min({distance_2d(c[i], c[i + 1], a2), distance_2d(c[i], c[i + 1], b2),
                              distance_2d(a2, b2, c[i]), distance_2d(a2, b2, c[i + 1])}) < 1e-5 * frame_scale;
    if (separated) {
      ++out.separated;
      continue;
    }
    ++out.checked;
    if (view_key(*s.viewer, events.source, q) != view_key(*s.viewer, events.source, q2))
      out.failures.push_back("views differ between " + to_string(q) + " and " + to_string(q2) +
                             " with no event between");
  }
  return out;
}

/// Every conic event's polyline vertices on the regulus of its edges, and on its conic.
inline std::vector<std::string> check_polylines(const EventSetup& s, const ReceiverEvents& events) {
  std::vector<std::string> out;
  for (const ReceiverEvent& e : events.events) {
    for (const Point_3& x : e.polyline)
      if (!polygon_contains(s.scene, events.receiver, x))
        out.push_back(to_string(e.support) + ": a polyline vertex off the receiver");
    if (e.shape != EventShape::conic) continue;
    std::array<Point_3, 3> p;
    std::array<Vector_3, 3> u;
    for (std::size_t k = 0; k < 3; ++k) {
      const SkeletonEdge& edge = s.sk->edges()[static_cast<std::size_t>(e.support.edges[k])];
      p[k] = s.sk->point(edge.v0);
      u[k] = s.sk->point(edge.v1) - p[k];
    }
    for (const Point_3& x : e.polyline) {
      if (!on_regulus(p, u, x))
        out.push_back(to_string(e.support) + ": polyline vertex " + to_string(x) + " off the regulus");
      Point_2 c = events.frame.coordinates(x);
      const std::vector<Rational>& k = e.conic;
      if (sgn(k[0] * c.x * c.x + k[1] * c.x * c.y + k[2] * c.y * c.y + k[3] * c.x + k[4] * c.y + k[5]) != 0)
        out.push_back(to_string(e.support) + ": polyline vertex " + to_string(x) + " off the conic");
    }
  }
  return out;
}

} // namespace penumbra::event_checks
