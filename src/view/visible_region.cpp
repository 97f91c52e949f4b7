#include "penumbra/view/visible_region.hpp"

#include "penumbra/exact/bounded.hpp"
#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"
#include "penumbra/view/internal/convex_difference.hpp"

#include <span>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <set>
#include <stdexcept>
#include <tuple>

namespace penumbra {

std::string_view to_string(ViewGenerator::Kind k) {
  switch (k) {
  case ViewGenerator::Kind::source_vertex: return "source_vertex";
  case ViewGenerator::Kind::source_edge: return "source_edge";
  case ViewGenerator::Kind::blocker_vertex: return "blocker_vertex";
  case ViewGenerator::Kind::blocker_edge: return "blocker_edge";
  case ViewGenerator::Kind::blocker_plane: return "blocker_plane";
  }
  return "?";
}

std::string_view to_string(RegionVertexKind k) {
  switch (k) {
  case RegionVertexKind::source_vertex: return "source_vertex";
  case RegionVertexKind::blocker_vertex: return "blocker_vertex";
  case RegionVertexKind::edge_crossing: return "edge_crossing";
  case RegionVertexKind::degenerate: return "degenerate";
  }
  return "?";
}

namespace {

/// A closed half-space f(X) = m·(X - o) >= 0.
struct HalfSpace {
  Vector_3 m;
  Point_3 o;
  Rational value(const Point_3& x) const { return dot(m, x - o); }
};

/// A polygon's plane in 2D: drop the dominant axis of its normal, keeping counter-clockwise.
struct PlaneFrame {
  Vector_3 n;
  Point_3 origin;
  int axis = 2;
  bool flip = false;

  PlaneFrame() = default;
  PlaneFrame(const Vector_3& normal, const Point_3& on_plane) : n(normal), origin(on_plane) {
    axis = dominant_axis(n);
    const Rational& na = axis == 0 ? n.x : axis == 1 ? n.y : n.z;
    flip = sgn(na) < 0;
  }
  Point_2 to_2d(const Point_3& p) const { return project(p, axis, flip); }
  /// The point of the plane that projects to q (exact: the dropped coordinate from the plane equation).
  Point_3 to_3d(const Point_2& q) const {
    Rational a = flip ? q.y : q.x, b = flip ? q.x : q.y;
    Point_3 p;
    switch (axis) {
    case 0: p = {0, a, b}; break;
    case 1: p = {b, 0, a}; break;
    default: p = {a, b, 0}; break;
    }
    // n·p + n_axis·t = n·origin, with p's dropped coordinate 0
    Rational rhs = dot(n, origin - Point_3{0, 0, 0}) - dot(n, p - Point_3{0, 0, 0});
    switch (axis) {
    case 0: p.x = rhs / n.x; break;
    case 1: p.y = rhs / n.y; break;
    default: p.z = rhs / n.z; break;
    }
    return p;
  }
};

/// Sutherland-Hodgman clip of a convex polygon by a closed half-space, exactly.
std::vector<Point_3> clip(const std::vector<Point_3>& poly, const HalfSpace& h) {
  std::vector<Point_3> out;
  std::size_t n = poly.size();
  std::vector<Rational> f; // each vertex's value once
  f.reserve(n);
  for (const Point_3& a : poly) f.push_back(h.value(a));
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3& a = poly[i];
    const Point_3& b = poly[(i + 1) % n];
    const Rational &fa = f[i], &fb = f[(i + 1) % n];
    if (sgn(fa) >= 0) out.push_back(a);
    if ((sgn(fa) > 0 && sgn(fb) < 0) || (sgn(fa) < 0 && sgn(fb) > 0)) {
      Rational t = fa / (fa - fb);
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}

/// Clip of segment [a, b] by half-spaces: the parameter interval kept, if it has positive length.
std::optional<std::pair<Rational, Rational>> clip_segment(const Point_3& a, const Point_3& b,
                                                          const std::vector<HalfSpace>& hs) {
  Rational lo = 0, hi = 1;
  for (const HalfSpace& h : hs) {
    Rational fa = h.value(a), fb = h.value(b);
    if (sgn(fa) < 0 && sgn(fb) < 0) return std::nullopt;
    if (sgn(fa) >= 0 && sgn(fb) >= 0) continue;
    Rational t = fa / (fa - fb);
    if (sgn(fa) < 0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  }
  if (lo >= hi) return std::nullopt;
  return std::make_pair(lo, hi);
}

/// Drop consecutive repeats and collinear middle vertices (cyclically) of a convex 2D polygon.
std::vector<Point_2> simplify_convex(std::vector<Point_2> poly) {
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
      const Point_2& a = poly[(i + poly.size() - 1) % poly.size()];
      const Point_2& b = poly[i];
      const Point_2& c = poly[(i + 1) % poly.size()];
      if (b == a || orientation(a, b, c) == Sign::zero) {
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return poly;
}

bool on_closed_segment(const Point_2& p, const Point_2& a, const Point_2& b) {
  if (orientation(a, b, p) != Sign::zero) return false;
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

/// An undirected 3D segment, as a key for "the same edge seen from two polygons".
std::pair<Point_3, Point_3> edge_key(const Point_3& a, const Point_3& b) {
  return compare_xyz(a, b) < 0 ? std::make_pair(a, b) : std::make_pair(b, a);
}

struct LessEdge {
  bool operator()(const std::pair<Point_3, Point_3>& a, const std::pair<Point_3, Point_3>& b) const {
    std::strong_ordering c = compare_xyz(a.first, b.first);
    return c < 0 || (c == 0 && compare_xyz(a.second, b.second) < 0);
  }
};

struct PreparedPolygon {
  std::vector<Point_3> points;
  std::vector<IntervalVector_3> approx; ///< the points' enclosures, for the pyramid filter
  std::vector<std::array<int, 3>> triangles;
  bool convex = false; ///< every turn to one side or straight: projected whole, one convex cutter
  Double_3 normal_d{}, origin_d{}; ///< the plane's normal and points[0], for the side filter
  bool in_range = true;             ///< those within the filter's range (exact/bounded.hpp)

  /// Sign of normal·(v - points[0]) for the polygon's own plane normal: in double with a running
  /// error bound first (vd: v's doubles, v_in_range: theirs in range), exactly where it cannot tell.
  int side(const Vector_3& normal, const Point_3& v, const Double_3& vd, bool v_in_range) const {
    if (in_range && v_in_range) {
      int s = certain_sign(dot(bounded(normal_d), bounded(vd) - bounded(origin_d)));
      if (s != uncertain) return s;
    }
    return sgn(dot(normal, v - points[0]));
  }
};

/// A blocker's projected features, for tagging region vertices.
struct ProjectedBlocker {
  int polygon = 0;
  std::vector<std::optional<Point_2>> vertices; ///< projection of vertex i if it lies in the pyramid
  std::vector<std::optional<std::pair<Point_2, Point_2>>> edges; ///< projected clipped edge i
  bool crosses_source_plane = false;
  /// Set when the blocker was projected whole (project_whole): `vertices` and `edges` are then the
  /// whole projections, which hold a point q of the source exactly when the clipped ones do, except
  /// that an edge meeting the pyramid in a single point counts at q only if it reaches the source's
  /// hull (this) with length from q (edge_reaches_hull)
  const std::vector<Point_2>* hull = nullptr;
};

/// Whether the segment [a, b] through q, a point of the closed convex hull (counter-clockwise),
/// meets the hull in more than q: one of its directions from q points into the closed hull at q,
/// on the inner side of every hull edge whose line holds q.
bool edge_reaches_hull(const Point_2& q, const Point_2& a, const Point_2& b, const std::vector<Point_2>& hull) {
  auto into = [&](const Point_2& e) {
    if (e == q) return false;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Point_2 &h0 = hull[i], &h1 = hull[(i + 1) % hull.size()];
      if (orientation(h0, h1, q) == Sign::zero && orientation(h0, h1, {q.x + (e.x - q.x), q.y + (e.y - q.y)}) == Sign::negative)
        return false;
    }
    return true;
  };
  return into(a) || into(b);
}

} // namespace

struct ExactViewer::Impl {
  const Scene* scene = nullptr;
  bool clip_first = false; ///< ViewConstruction::clip_then_project
  std::vector<PreparedPolygon> polygons;
  internal::BoxTree tree;
};

ExactViewer::ExactViewer(const Scene& scene, ViewConstruction construction) : m_impl(std::make_unique<Impl>()) {
  m_impl->scene = &scene;
  m_impl->clip_first = construction == ViewConstruction::clip_then_project;
  std::vector<internal::Box3> boxes;
  for (const Polygon& poly : scene.polygons) {
    // Triangulate each polygon once, in its own plane
    PreparedPolygon prepared;
    prepared.points = scene.points_of(poly);
    PlaneFrame frame(poly.normal, prepared.points[0]);
    std::vector<Point_2> flat;
    for (const Point_3& p : prepared.points) flat.push_back(frame.to_2d(p));
    std::optional<std::vector<std::array<int, 3>>> tris = internal::ear_clip(flat);
    if (!tris) throw std::logic_error("ExactViewer: a scene polygon could not be triangulated (not simple)");
    prepared.triangles = std::move(*tris);
    prepared.convex = weakly_convex(flat);
    for (const Point_3& p : prepared.points) prepared.approx.push_back(to_interval(p));
    prepared.normal_d = filter_input(poly.normal, prepared.in_range);
    prepared.origin_d = filter_input(prepared.points[0], prepared.in_range);
    boxes.push_back(internal::Box3::around(prepared.points));
    m_impl->polygons.push_back(std::move(prepared));
  }
  m_impl->tree = internal::BoxTree(std::move(boxes));
}

ExactViewer::~ExactViewer() = default;
ExactViewer::ExactViewer(ExactViewer&&) noexcept = default;
ExactViewer& ExactViewer::operator=(ExactViewer&&) noexcept = default;

const Scene& ExactViewer::scene() const { return *m_impl->scene; }

ViewpointSide ExactViewer::side(int source, const Point_3& p) const {
  const Polygon& s = scene().polygons.at(static_cast<std::size_t>(source));
  int sign = sgn(dot(s.normal, p - m_impl->polygons[static_cast<std::size_t>(source)].points[0]));
  return sign > 0 ? ViewpointSide::in_front : sign == 0 ? ViewpointSide::in_plane : ViewpointSide::behind;
}

namespace {

/// The convex hull of a source's points, counter-clockwise: the points themselves when every turn
/// is strictly to one side (a simple polygon, so convex: every element of a hierarchy), else CGAL's.
std::vector<Point_2> source_hull(const std::vector<Point_2>& s2) {
  int turn = 0;
  for (std::size_t i = 0; i < s2.size(); ++i) {
    int o = static_cast<int>(orientation(s2[i], s2[(i + 1) % s2.size()], s2[(i + 2) % s2.size()]));
    if (o == 0 || (turn != 0 && o != turn)) return convex_hull(s2);
    turn = o;
  }
  std::vector<Point_2> hull = s2;
  if (turn < 0) std::reverse(hull.begin(), hull.end());
  return hull;
}

/// The pyramid (p, source element): planes through p and each edge of the source's convex hull,
/// and the source's half-space; with the central projection from p onto the source's plane.
struct Pyramid {
  Point_3 p;
  PlaneFrame frame;
  HalfSpace source_side; ///< δ(X) >= 0: on p's side of the source plane
  Rational h;            ///< δ(p) > 0
  std::vector<HalfSpace> planes;
  std::vector<std::pair<IntervalVector_3, Interval>> approx_planes; ///< enclosures of m and m·o per plane
  std::vector<Point_2> s2;    ///< the source element's points in the frame
  std::vector<Point_2> hull2; ///< their convex hull, counter-clockwise in the frame
  bool p_in_range = true;     ///< p_d within the filter's range (declared first: p_d's initializer sets it)
  Double_3 p_d{};             ///< p for the side filter

  Pyramid(const Vector_3& normal, const std::vector<Point_3>& s3, const Point_3& viewpoint)
      : p(viewpoint), frame(normal, s3[0]), source_side{normal, s3[0]}, h(source_side.value(viewpoint)),
        p_d(filter_input(viewpoint, p_in_range)) {
    for (const Point_3& v : s3) s2.push_back(frame.to_2d(v));
    hull2 = source_hull(s2);
    std::vector<Point_3> hull3;
    for (const Point_2& q : hull2) hull3.push_back(frame.to_3d(q));
    Vector_3 centroid_offset{0, 0, 0};
    for (const Point_3& v : hull3) centroid_offset = centroid_offset + (v - p);
    for (std::size_t i = 0; i < hull3.size(); ++i) {
      Vector_3 m = cross(hull3[i] - p, hull3[(i + 1) % hull3.size()] - p);
      if (sgn(dot(m, centroid_offset)) < 0) m = -m;
      planes.push_back({m, p});
    }
    planes.push_back(source_side);
    for (const HalfSpace& hs : planes) {
      IntervalVector_3 m = to_interval(hs.m);
      approx_planes.push_back({m, dot(m, to_interval(hs.o))});
    }
  }
  /// Whether every point lies strictly inside plane k, certainly (interval filter).
  bool certainly_inside(std::size_t k, std::span<const IntervalVector_3> pts) const {
    const std::pair<IntervalVector_3, Interval>& plane = approx_planes[k];
    return std::all_of(pts.begin(), pts.end(), [&](const IntervalVector_3& x) { return (dot(plane.first, x) - plane.second).lo > 0; });
  }
  /// Whether every point lies strictly outside one of the planes, certainly (interval filter): then
  /// clipping would leave nothing. False says nothing.
  bool certainly_outside(std::span<const IntervalVector_3> pts) const {
    for (const std::pair<IntervalVector_3, Interval>& plane : approx_planes)
      if (std::all_of(pts.begin(), pts.end(), [&](const IntervalVector_3& x) { return (dot(plane.first, x) - plane.second).hi < 0; }))
        return true;
    return false;
  }
  /// X' = p + (X - p) h / (h - δ(X)), in the source's 2D frame
  Point_2 project(const Point_3& x) const { return project(x, source_side.value(x)); }
  /// The same with δ(X) known.
  Point_2 project(const Point_3& x, const Rational& delta) const {
    // Only the two coordinates the frame keeps (point.hpp's project: (y,z), (z,x) or (x,y))
    Rational t = h / (h - delta);
    auto along = [&](const Rational& pc, const Rational& xc) { return Rational(pc + t * (xc - pc)); };
    Point_2 q;
    switch (frame.axis) {
    case 0: q = {along(p.y, x.y), along(p.z, x.z)}; break;
    case 1: q = {along(p.z, x.z), along(p.x, x.x)}; break;
    default: q = {along(p.x, x.x), along(p.y, x.y)}; break;
    }
    if (frame.flip) std::swap(q.x, q.y);
    return q;
  }
  bool contains(const Point_3& v) const {
    return std::all_of(planes.begin(), planes.end(), [&](const HalfSpace& hs) { return sgn(hs.value(v)) >= 0; });
  }
};

/// Whether the interiors of two convex polygons of positive area, counter-clockwise, overlap: no
/// edge of either has the other on its closed outer side (separating axes). Exact, filtered.
bool interiors_overlap(const std::vector<Point_2>& a, const std::vector<Point_2>& b) {
  auto separates = [](const std::vector<Point_2>& x, const std::vector<Point_2>& y) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (std::all_of(y.begin(), y.end(), [&](const Point_2& q) { return orientation(x[i], x[(i + 1) % x.size()], q) != Sign::positive; }))
        return true;
    return false;
  };
  return !separates(a, b) && !separates(b, a);
}

/// Project polygon b whole and keep, as cutters, its projection if b is convex, else its
/// triangles' projections, where they overlap the source's hull:
/// valid when every vertex lies strictly between p's plane parallel to the source and the source's
/// plane or on the latter (0 <= δ < h), where the central projection from p maps the polygon's plane
/// onto the source's one to one, segments to segments; clipping to the pyramid then commutes with
/// projecting (the pyramid's sides project onto the hull's edge lines), and the subtraction only
/// reads the cutters inside the source. The cutters are the clipped ones extended beyond the hull
/// (and, for a convex polygon, joined).
bool project_whole(const Pyramid& pyr, const PreparedPolygon& prep, const std::vector<Rational>& delta,
                   std::vector<std::vector<Point_2>>& cutters, std::vector<Point_2>& projected) {
  projected.clear();
  for (std::size_t i = 0; i < prep.points.size(); ++i) projected.push_back(pyr.project(prep.points[i], delta[i]));
  if (prep.convex) {
    // The projection of a convex polygon, in the slab, is convex: one cutter, the union of its
    // triangles' (the same region, one subtraction instead of one per triangle)
    std::vector<Point_2> whole = projected;
    if (area_sign(whole) == Sign::negative) std::reverse(whole.begin(), whole.end());
    if (!interiors_overlap(whole, pyr.hull2)) return false;
    cutters.push_back(std::move(whole));
    return true;
  }
  std::size_t before = cutters.size();
  for (const std::array<int, 3>& t : prep.triangles) {
    std::vector<Point_2> tri{projected[static_cast<std::size_t>(t[0])], projected[static_cast<std::size_t>(t[1])],
                             projected[static_cast<std::size_t>(t[2])]};
    Sign turn = orientation(tri[0], tri[1], tri[2]);
    if (turn == Sign::zero) continue; // cannot happen: p is not in b's plane
    if (turn == Sign::negative) std::swap(tri[1], tri[2]);
    if (interiors_overlap(tri, pyr.hull2)) cutters.push_back(std::move(tri));
  }
  return cutters.size() > before;
}

/// Clip polygon b's triangles to the pyramid and project them as cutters; keep its projected
/// vertices and edges for tagging. False if it removes nothing: seen edge-on from p, coplanar with
/// the source or behind it (it meets open sight lines at most at their ends), or outside.
/// With `clip_first` false, a polygon wholly between p's parallel plane and the source's plane is
/// projected whole instead (project_whole), the same cutters inside the source at less cost.
bool project_blocker(const Pyramid& pyr, int b, const Vector_3& normal, const PreparedPolygon& prep,
                     std::vector<std::vector<Point_2>>& cutters, std::vector<ProjectedBlocker>& blockers,
                     bool clip_first) {
  if (pyr.certainly_outside(prep.approx)) return false;
  if (prep.side(normal, pyr.p, pyr.p_d, pyr.p_in_range) == 0) return false; // seen edge-on
  bool any_positive = false, any_negative = false, in_slab = true;
  std::vector<Rational> delta;
  delta.reserve(prep.points.size());
  for (const Point_3& v : prep.points) {
    delta.push_back(pyr.source_side.value(v));
    int sg = sgn(delta.back());
    any_positive |= sg > 0;
    any_negative |= sg < 0;
    in_slab = in_slab && sg >= 0 && delta.back() < pyr.h;
  }
  if (!any_positive) return false;
  if (!clip_first && in_slab) {
    std::vector<Point_2> projected;
    if (!project_whole(pyr, prep, delta, cutters, projected)) return false;
    // The whole projections: a point of the source is the projection of a vertex in the slab only
    // if the vertex lies on its sight line before it, in the pyramid; on a whole projected edge
    // only if the edge's point behind it lies in the pyramid
    ProjectedBlocker pb;
    pb.polygon = b;
    pb.hull = &pyr.hull2;
    std::size_t nv = prep.points.size();
    for (std::size_t i = 0; i < nv; ++i) {
      pb.vertices.push_back(projected[i]);
      pb.edges.push_back(std::make_pair(projected[i], projected[(i + 1) % nv]));
    }
    blockers.push_back(std::move(pb));
    return true;
  }
  std::size_t before = cutters.size();
  for (const std::array<int, 3>& t : prep.triangles) {
    std::vector<Point_3> piece{prep.points[static_cast<std::size_t>(t[0])], prep.points[static_cast<std::size_t>(t[1])],
                               prep.points[static_cast<std::size_t>(t[2])]};
    std::vector<IntervalVector_3> approx{prep.approx[static_cast<std::size_t>(t[0])], prep.approx[static_cast<std::size_t>(t[1])],
                                         prep.approx[static_cast<std::size_t>(t[2])]};
    for (std::size_t k = 0; k < pyr.planes.size(); ++k) {
      // A piece certainly strictly inside the plane is what clipping would return: skip it
      if (pyr.certainly_inside(k, approx)) continue;
      piece = clip(piece, pyr.planes[k]);
      if (piece.size() < 3) break;
      approx.clear();
      for (const Point_3& x : piece) approx.push_back(to_interval(x));
    }
    if (piece.size() < 3) continue;
    std::vector<Point_2> flat;
    for (const Point_3& x : piece) flat.push_back(pyr.project(x));
    flat = simplify_convex(std::move(flat));
    if (flat.size() >= 3) cutters.push_back(std::move(flat));
  }
  if (cutters.size() == before) return false;

  ProjectedBlocker pb;
  pb.polygon = b;
  pb.crosses_source_plane = any_negative;
  std::size_t nv = prep.points.size();
  for (std::size_t i = 0; i < nv; ++i) {
    const Point_3& v = prep.points[i];
    pb.vertices.push_back(pyr.contains(v) ? std::optional<Point_2>(pyr.project(v)) : std::nullopt);
    const Point_3& w = prep.points[(i + 1) % nv];
    std::optional<std::pair<Rational, Rational>> kept = clip_segment(v, w, pyr.planes);
    if (kept) {
      Point_3 a = v + kept->first * (w - v), c = v + kept->second * (w - v);
      pb.edges.push_back(std::make_pair(pyr.project(a), pyr.project(c)));
    } else {
      pb.edges.push_back(std::nullopt);
    }
  }
  blockers.push_back(std::move(pb));
  return true;
}

/// A closed box of the source's plane enclosing a segment, for ruling points off it cheaply.
struct SegmentBox {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  SegmentBox(const Point_2& a, const Point_2& b) {
    Interval ax = to_interval(a.x), ay = to_interval(a.y), bx = to_interval(b.x), by = to_interval(b.y);
    x0 = std::min(ax.lo, bx.lo);
    x1 = std::max(ax.hi, bx.hi);
    y0 = std::min(ay.lo, by.lo);
    y1 = std::max(ay.hi, by.hi);
  }
  /// False: no point with these enclosures lies on the segment.
  bool may_hold(const Interval& x, const Interval& y) const { return !(x.hi < x0 || x.lo > x1 || y.hi < y0 || y.lo > y1); }
};

/// Per blocker, per edge, the box of its projected edge, made on first use by tag_vertex.
using EdgeBoxes = std::vector<std::vector<std::optional<SegmentBox>>>;
EdgeBoxes edge_boxes(const std::vector<ProjectedBlocker>& blockers) {
  EdgeBoxes out(blockers.size());
  for (std::size_t b = 0; b < blockers.size(); ++b) out[b].resize(blockers[b].edges.size());
  return out;
}

/// A line of the source's plane bounding a blocker's shadow in a one-sided limit: the plane through
/// v that cuts the shadow out, and the element generating it (docs/design.md, one-sided limits).
struct LimitLine {
  HalfSpace plane;
  ViewGenerator generator;
};

/// The region vertex at q, tagged with the elements whose lines through p meet there, and the limit
/// lines through it (each counted as an edge; a blocker_plane line as a plane line).
RegionVertex tag_vertex(const Point_2& q, const PlaneFrame& frame, const std::vector<Point_2>& s2, int source,
                        const std::vector<Point_3>& s3, const std::vector<ProjectedBlocker>& blockers,
                        EdgeBoxes& boxes,
                        std::span<const LimitLine> lines, const std::vector<PreparedPolygon>& polygons,
                        const Scene& sc) {
  const Interval qx = to_interval(q.x), qy = to_interval(q.y);
  RegionVertex rv;
  rv.point = frame.to_3d(q);
  std::set<Point_3, LessXYZ> vertex_positions;
  std::set<std::pair<Point_3, Point_3>, LessEdge> edge_lines; // distinct edges, as 3D segments
  int plane_lines = 0;
  auto by_3d = [](const std::vector<Point_3>& pts, std::size_t i) { return pts[i % pts.size()]; };
  std::size_t ns = s2.size();
  for (std::size_t i = 0; i < ns; ++i) {
    if (s2[i] == q) {
      rv.generators.push_back({ViewGenerator::Kind::source_vertex, source, static_cast<int>(i)});
      vertex_positions.insert(s3[i]);
    } else if (s2[(i + 1) % ns] != q && on_closed_segment(q, s2[i], s2[(i + 1) % ns])) {
      rv.generators.push_back({ViewGenerator::Kind::source_edge, source, static_cast<int>(i)});
      edge_lines.insert(edge_key(s3[i], by_3d(s3, i + 1)));
    }
  }
  for (std::size_t bi = 0; bi < blockers.size(); ++bi) {
    const ProjectedBlocker& pb = blockers[bi];
    const std::vector<Point_3>& b3 = polygons[static_cast<std::size_t>(pb.polygon)].points;
    std::size_t nb = b3.size();
    for (std::size_t i = 0; i < nb; ++i) {
      if (pb.vertices[i] && *pb.vertices[i] == q) {
        rv.generators.push_back({ViewGenerator::Kind::blocker_vertex, pb.polygon, static_cast<int>(i)});
        vertex_positions.insert(b3[i]);
      }
    }
    for (std::size_t i = 0; i < nb; ++i) {
      if (!pb.edges[i]) continue;
      std::optional<SegmentBox>& box = boxes[bi][i];
      if (!box) box.emplace(pb.edges[i]->first, pb.edges[i]->second);
      if (!box->may_hold(qx, qy)) continue;
      const std::optional<Point_2>& e0 = pb.vertices[i];
      const std::optional<Point_2>& e1 = pb.vertices[(i + 1) % nb];
      if ((e0 && *e0 == q) || (e1 && *e1 == q)) continue; // the edge's own endpoint
      if (!on_closed_segment(q, pb.edges[i]->first, pb.edges[i]->second)) continue;
      if (pb.hull && !edge_reaches_hull(q, pb.edges[i]->first, pb.edges[i]->second, *pb.hull)) continue;
      rv.generators.push_back({ViewGenerator::Kind::blocker_edge, pb.polygon, static_cast<int>(i)});
      edge_lines.insert(edge_key(b3[i], by_3d(b3, i + 1)));
    }
    if (pb.crosses_source_plane) {
      const Polygon& bp = sc.polygons[static_cast<std::size_t>(pb.polygon)];
      if (sgn(dot(bp.normal, rv.point - b3[0])) == 0) {
        rv.generators.push_back({ViewGenerator::Kind::blocker_plane, pb.polygon, 0});
        ++plane_lines;
      }
    }
  }
  // An edge shared with a vertex already counted (a blocker's edge ending at a source vertex) is
  // the same sight line: drop edges through a counted vertex
  std::erase_if(edge_lines, [&](const std::pair<Point_3, Point_3>& e) {
    return vertex_positions.count(e.first) > 0 || vertex_positions.count(e.second) > 0;
  });
  // Limit lines through q, each generator once
  std::vector<ViewGenerator> limit_generators;
  for (const LimitLine& line : lines) {
    if (sgn(line.plane.value(rv.point)) != 0) continue;
    if (std::find(limit_generators.begin(), limit_generators.end(), line.generator) != limit_generators.end()) continue;
    limit_generators.push_back(line.generator);
    rv.generators.push_back(line.generator);
    if (line.generator.kind == ViewGenerator::Kind::blocker_plane) ++plane_lines;
  }
  std::size_t nvtx = vertex_positions.size(), nedge = edge_lines.size() + static_cast<std::size_t>(plane_lines);
  for (const ViewGenerator& g : limit_generators) nedge += g.kind != ViewGenerator::Kind::blocker_plane;
  classify_region_vertex(rv, nvtx, nedge, plane_lines);
  return rv;
}

/// Whether the convex polygon c (either orientation) holds every point of s in its closed region.
bool covers(const std::vector<Point_2>& c, const std::vector<Point_2>& s) {
  const Sign turn = area_sign(c) == Sign::positive ? Sign::negative : Sign::positive; // the outer side
  for (std::size_t i = 0; i < c.size(); ++i)
    for (const Point_2& q : s)
      if (orientation(c[i], c[(i + 1) % c.size()], q) == turn) return false;
  return true;
}

/// The source as convex pieces for the subtraction: itself if convex, else its ear-clipped triangles.
std::vector<std::vector<Point_2>> convex_pieces(const std::vector<Point_2>& s2) {
  const Sign turn = sgn(signed_area_2x(s2)) > 0 ? Sign::negative : Sign::positive; // a reflex turn
  bool convex = true;
  for (std::size_t i = 0; i < s2.size() && convex; ++i)
    convex = orientation(s2[i], s2[(i + 1) % s2.size()], s2[(i + 2) % s2.size()]) != turn;
  if (convex) return {s2};
  std::optional<std::vector<std::array<int, 3>>> tris = internal::ear_clip(s2);
  if (!tris) throw std::logic_error("visible_region: a source element could not be triangulated (not simple)");
  std::vector<std::vector<Point_2>> pieces;
  for (const std::array<int, 3>& t : *tris)
    pieces.push_back({s2[static_cast<std::size_t>(t[0])], s2[static_cast<std::size_t>(t[1])], s2[static_cast<std::size_t>(t[2])]});
  return pieces;
}

/// Subtract the cutters' union from the source (2D, in the source's frame) and tag every vertex
/// of what is left; the region's loops.
void subtract_and_tag(VisibleRegion& region, const PlaneFrame& frame, const std::vector<Point_2>& s2,
                      const std::vector<Point_3>& s3, const std::vector<std::vector<Point_2>>& cutters,
                      const std::vector<ProjectedBlocker>& blockers, std::span<const LimitLine> lines,
                      const std::vector<PreparedPolygon>& polygons, const Scene& sc) {
  std::vector<std::vector<Point_2>> loops2;
  if (cutters.empty()) {
    region.unoccluded = true;
    loops2.push_back(s2);
    if (area_sign(s2) == Sign::negative) std::reverse(loops2.back().begin(), loops2.back().end());
  } else if (std::any_of(cutters.begin(), cutters.end(), [&](const std::vector<Point_2>& c) { return covers(c, s2); })) {
    // One (convex) cutter hides the whole source: nothing is left, no Boolean operation needed
  } else {
    loops2 = internal::subtract_convex(convex_pieces(s2), cutters);
  }
  EdgeBoxes boxes = edge_boxes(blockers);
  for (const std::vector<Point_2>& loop2 : loops2) {
    std::vector<RegionVertex> loop;
    for (const Point_2& q : loop2)
      loop.push_back(tag_vertex(q, frame, s2, region.source, s3, blockers, boxes, lines, polygons, sc));
    region.loops.push_back(std::move(loop));
  }
}

} // namespace

VisibleRegion ExactViewer::visible_region(int source, const Point_3& p) const {
  if (source < 0 || static_cast<std::size_t>(source) >= scene().polygons.size())
    throw std::out_of_range("visible_region: no polygon " + std::to_string(source));
  return view(Element{source, m_impl->polygons[static_cast<std::size_t>(source)].points}, p, std::nullopt);
}

VisibleRegion ExactViewer::visible_region(const Element& source, const Point_3& p) const {
  return view(source, p, std::nullopt);
}

VisibleRegion ExactViewer::visible_region(const Element& source, const Point_3& p, std::span<const int> blockers) const {
  return view(source, p, blockers);
}

std::vector<int> ExactViewer::candidates(const Element& source, const Point_3& p,
                                         std::optional<std::span<const int>> list) const {
  if (list) return std::vector<int>(list->begin(), list->end());
  std::vector<Point_3> box_points = source.points;
  box_points.push_back(p);
  return m_impl->tree.query(internal::Box3::around(box_points));
}

VisibleRegion ExactViewer::view(const Element& source, const Point_3& p, std::optional<std::span<const int>> list) const {
  const Scene& sc = scene();
  if (source.polygon < 0 || static_cast<std::size_t>(source.polygon) >= sc.polygons.size())
    throw std::out_of_range("visible_region: no polygon " + std::to_string(source.polygon));
  if (source.points.size() < 3) throw std::invalid_argument("visible_region: a source element needs 3 points");
  VisibleRegion region;
  region.source = source.polygon;
  region.viewpoint = p;
  if (side(source.polygon, p) != ViewpointSide::in_front) return region;
  if (list && list->empty()) { // the unoccluded fast path: the element itself, no geometry
    region.unoccluded = true;
    std::vector<RegionVertex> loop;
    for (std::size_t i = 0; i < source.points.size(); ++i) {
      RegionVertex rv;
      rv.point = source.points[i];
      rv.generators.push_back({ViewGenerator::Kind::source_vertex, source.polygon, static_cast<int>(i)});
      classify_region_vertex(rv, 1, 0, 0);
      loop.push_back(std::move(rv));
    }
    region.loops.push_back(std::move(loop));
    return region;
  }

  // The pyramid (p, source element), then the blockers' projections inside it
  const Polygon& src = sc.polygons[static_cast<std::size_t>(source.polygon)];
  const std::vector<Point_3>& s3 = source.points;
  Pyramid pyr(src.normal, s3, p);
  const std::vector<Point_2>& s2 = pyr.s2;
  std::vector<std::vector<Point_2>> cutters;
  std::vector<ProjectedBlocker> blockers;
  for (int b : candidates(source, p, list)) {
    if (b == source.polygon) continue;
    ++region.candidates;
    if (project_blocker(pyr, b, sc.polygons.at(static_cast<std::size_t>(b)).normal,
                        m_impl->polygons[static_cast<std::size_t>(b)], cutters, blockers, m_impl->clip_first)) {
      ++region.blockers;
      region.blocker_polygons.push_back(b);
    }
  }
  std::sort(region.blocker_polygons.begin(), region.blocker_polygons.end());

  // Subtract the union of the projections from the source
  subtract_and_tag(region, pyr.frame, s2, s3, cutters, blockers, {}, m_impl->polygons, sc);
  return region;
}

std::string_view to_string(LimitRule r) {
  switch (r) {
  case LimitRule::ordinary:
    return "ordinary";
  case LimitRule::touching:
    return "touching";
  case LimitRule::in_source_plane:
    return "in_source_plane";
  case LimitRule::away:
    return "away";
  }
  return "?";
}

namespace {

/// Polygon b's edge index of its triangle edge (i, j), or nullopt for a diagonal of its triangulation.
std::optional<int> polygon_edge(int i, int j, std::size_t n) {
  int m = static_cast<int>(n);
  if (j == (i + 1) % m) return i;
  if (i == (j + 1) % m) return j;
  return std::nullopt;
}

/// The triangles of a polygon whose closed region holds v (none if v is off its plane). Exact.
std::vector<std::size_t> triangles_holding(const PreparedPolygon& prep, const Vector_3& normal, const Point_3& v,
                                           const Double_3& vd, bool v_in_range) {
  std::vector<std::size_t> out;
  if (prep.side(normal, v, vd, v_in_range) != 0) return out;
  PlaneFrame frame(normal, prep.points[0]);
  Point_2 q = frame.to_2d(v);
  for (std::size_t k = 0; k < prep.triangles.size(); ++k) {
    const std::array<int, 3>& t = prep.triangles[k];
    Point_2 a = frame.to_2d(prep.points[static_cast<std::size_t>(t[0])]);
    Point_2 b = frame.to_2d(prep.points[static_cast<std::size_t>(t[1])]);
    Point_2 c = frame.to_2d(prep.points[static_cast<std::size_t>(t[2])]);
    int s = static_cast<int>(orientation(a, b, c));
    if (static_cast<int>(orientation(a, b, q)) * s >= 0 && static_cast<int>(orientation(b, c, q)) * s >= 0 &&
        static_cast<int>(orientation(c, a, q)) * s >= 0)
      out.push_back(k);
  }
  return out;
}

/// What a one-sided limit collects: cutters in the source's frame, the lines bounding them, tags.
struct LimitShadows {
  const PlaneFrame& frame;
  const std::vector<Point_3>& hull3; ///< the source element's convex hull, on its plane
  std::vector<std::vector<Point_2>> cutters;
  std::vector<LimitLine> lines;
  std::array<bool, degeneracy_count> tags{};

  void tag(Degeneracy d) { tags[static_cast<std::size_t>(d)] = true; }
  /// Add the source's hull clipped by the closed half-spaces hs as a cutter, with its lines, if it
  /// has area. True if it was added.
  bool add(const std::vector<HalfSpace>& hs, const std::vector<ViewGenerator>& generators) {
    std::vector<Point_3> piece = hull3;
    for (const HalfSpace& h : hs) {
      piece = clip(piece, h);
      if (piece.size() < 3) return false;
    }
    std::vector<Point_2> flat;
    for (const Point_3& x : piece) flat.push_back(frame.to_2d(x));
    flat = simplify_convex(std::move(flat));
    if (flat.size() < 3) return false;
    cutters.push_back(std::move(flat));
    for (std::size_t i = 0; i < hs.size(); ++i) lines.push_back({hs[i], generators[i]});
    return true;
  }
};

/// The limit shadow of triangle t of blocker b, whose closed region holds v; u not in b's plane
/// (m·u != 0). Sight lines from v + δu cross b's plane within O(δ) of v, at v + δw + O(δ²) with
/// w = u + λ(x - v), λ > 0, so x is blocked iff x is strictly beyond the plane (away from u) and w
/// lies inside t's tangent cone at v: for each edge of t through v, x on t's side of the plane
/// through the edge's line and u (docs/design.md).
bool add_touching_shadow(LimitShadows& out, const Point_3& v, const Vector_3& u, int b, const Vector_3& m,
                         const PreparedPolygon& prep, const std::array<int, 3>& t) {
  std::vector<HalfSpace> hs{{sgn(dot(m, u)) > 0 ? -m : m, v}};
  std::vector<ViewGenerator> gens{{ViewGenerator::Kind::blocker_plane, b, 0}};
  for (std::size_t k = 0; k < 3; ++k) {
    int ia = t[k], ic = t[(k + 1) % 3], iq = t[(k + 2) % 3];
    const Point_3 &a = prep.points[static_cast<std::size_t>(ia)], &c = prep.points[static_cast<std::size_t>(ic)];
    if (!collinear(a, c, v)) continue;
    Vector_3 normal = cross(c - a, u);
    if (sgn(dot(normal, prep.points[static_cast<std::size_t>(iq)] - v)) < 0) normal = -normal;
    hs.push_back({normal, v});
    std::optional<int> edge = polygon_edge(ia, ic, prep.points.size());
    gens.push_back(edge ? ViewGenerator{ViewGenerator::Kind::blocker_edge, b, *edge}
                        : ViewGenerator{ViewGenerator::Kind::blocker_plane, b, 0});
  }
  return out.add(hs, gens);
}

/// For v in the source's plane: the shadow, inside that plane, of the segment c where triangle t of
/// blocker b (not holding v) meets it, {x : the open segment (v, x) crosses c}, if t has a vertex
/// strictly in front (sight lines run within O(δ) above the plane). Dropped, tagged grazing, when
/// c's line passes through v (no area). True if a cutter was added.
bool add_in_plane_shadow(LimitShadows& out, const Point_3& v, const HalfSpace& source_side, int b,
                         const PreparedPolygon& prep, const std::array<int, 3>& t) {
  std::array<int, 3> sign{};
  bool in_front = false;
  for (std::size_t k = 0; k < 3; ++k) {
    sign[k] = sgn(source_side.value(prep.points[static_cast<std::size_t>(t[k])]));
    in_front |= sign[k] > 0;
  }
  if (!in_front) return false;
  // The segment c: t's vertices on the plane and its edges' strict crossings
  std::vector<std::pair<Point_3, ViewGenerator>> ends;
  std::vector<int> end_vertex; // t's vertex index of each end, -1 for a crossing
  for (std::size_t k = 0; k < 3; ++k) {
    const Point_3& a = prep.points[static_cast<std::size_t>(t[k])];
    if (sign[k] == 0) {
      ends.push_back({a, {ViewGenerator::Kind::blocker_vertex, b, t[k]}});
      end_vertex.push_back(t[k]);
    }
    std::size_t l = (k + 1) % 3;
    if (sign[k] * sign[l] < 0) {
      const Point_3& c = prep.points[static_cast<std::size_t>(t[l])];
      Rational fa = source_side.value(a), fc = source_side.value(c);
      std::optional<int> edge = polygon_edge(t[k], t[l], prep.points.size());
      ends.push_back({a + (fa / (fa - fc)) * (c - a), edge ? ViewGenerator{ViewGenerator::Kind::blocker_edge, b, *edge}
                                                           : ViewGenerator{ViewGenerator::Kind::blocker_plane, b, 0}});
      end_vertex.push_back(-1);
    }
  }
  if (ends.size() != 2) return false; // t touches the plane at a point, or not at all
  const Point_3 &a = ends[0].first, &c = ends[1].first;
  if (collinear(v, a, c)) {
    out.tag(Degeneracy::grazing);
    return false;
  }
  const Vector_3& n = source_side.m;
  Vector_3 side_a = cross(a - v, n), side_c = cross(c - v, n), beyond = cross(c - a, n);
  if (sgn(dot(side_a, c - v)) < 0) side_a = -side_a;
  if (sgn(dot(side_c, a - v)) < 0) side_c = -side_c;
  if (sgn(dot(beyond, v - a)) > 0) beyond = -beyond;
  std::optional<int> edge = end_vertex[0] >= 0 && end_vertex[1] >= 0
                                ? polygon_edge(end_vertex[0], end_vertex[1], prep.points.size())
                                : std::nullopt;
  ViewGenerator along = edge ? ViewGenerator{ViewGenerator::Kind::blocker_edge, b, *edge}
                             : ViewGenerator{ViewGenerator::Kind::blocker_plane, b, 0};
  return out.add({{side_a, v}, {side_c, v}, {beyond, a}}, {ends[0].second, ends[1].second, along});
}

} // namespace

LimitRegion ExactViewer::limit_region(const Element& source, const Point_3& v, const Vector_3& u,
                                      std::span<const int> blockers) const {
  return limit(source, v, u, blockers);
}

LimitRegion ExactViewer::limit_region(const Element& source, const Point_3& v, const Vector_3& u) const {
  return limit(source, v, u, std::nullopt);
}

LimitRegion ExactViewer::limit(const Element& source, const Point_3& v, const Vector_3& u,
                               std::optional<std::span<const int>> list) const {
  const Scene& sc = scene();
  if (source.polygon < 0 || static_cast<std::size_t>(source.polygon) >= sc.polygons.size())
    throw std::out_of_range("limit_region: no polygon " + std::to_string(source.polygon));
  if (source.points.size() < 3) throw std::invalid_argument("limit_region: a source element needs 3 points");
  if (u.is_zero()) throw std::invalid_argument("limit_region: zero direction u");
  const Polygon& src = sc.polygons[static_cast<std::size_t>(source.polygon)];
  const std::vector<Point_3>& s3 = source.points;
  LimitRegion out;
  out.region.source = source.polygon;
  out.region.viewpoint = v;
  ViewpointSide where = side(source.polygon, v);

  // Decide the rule: where v is, and which blockers hold it
  std::array<bool, degeneracy_count> tags{};
  auto tag = [&](Degeneracy d) { tags[static_cast<std::size_t>(d)] = true; };
  auto finish = [&]() -> LimitRegion& {
    for (Degeneracy d : DegeneracyCounts::all())
      if (tags[static_cast<std::size_t>(d)]) out.tags.push_back(d);
    return out;
  };
  if (where == ViewpointSide::behind) {
    out.rule = LimitRule::away;
    return finish();
  }
  if (where == ViewpointSide::in_plane) {
    tag(Degeneracy::point_on_source_plane);
    for (std::size_t i = 0; i < s3.size(); ++i)
      if (!(s3[i] == s3[(i + 1) % s3.size()]) && collinear(s3[i], s3[(i + 1) % s3.size()], v))
        tag(Degeneracy::point_on_source_edge);
    if (sgn(dot(src.normal, u)) <= 0) {
      out.rule = LimitRule::away;
      return finish();
    }
  }
  std::vector<int> cands = candidates(source, v, list);
  std::vector<std::vector<std::size_t>> holding(cands.size());
  bool v_in_range = true;
  const Double_3 vd = filter_input(v, v_in_range);
  for (std::size_t i = 0; i < cands.size(); ++i) {
    int b = cands[i];
    if (b == source.polygon) continue;
    holding[i] = triangles_holding(m_impl->polygons[static_cast<std::size_t>(b)],
                                   sc.polygons.at(static_cast<std::size_t>(b)).normal, v, vd, v_in_range);
    if (!holding[i].empty()) out.touching.push_back(b);
  }
  std::sort(out.touching.begin(), out.touching.end());
  if (!out.touching.empty()) tag(Degeneracy::touching);
  // A blocker holding v with u in its plane is seen edge-on from every v + δu: no effect
  const HalfSpace source_side{src.normal, s3[0]};
  auto edge_on = [&](int b) { return sgn(dot(sc.polygons[static_cast<std::size_t>(b)].normal, u)) == 0; };
  auto coplanar = [&](int b) {
    const Vector_3& m = sc.polygons[static_cast<std::size_t>(b)].normal;
    return cross(m, src.normal).is_zero() &&
           sgn(source_side.value(m_impl->polygons[static_cast<std::size_t>(b)].points[0])) == 0;
  };
  bool effective = false;
  for (int b : out.touching) {
    if (edge_on(b)) tag(Degeneracy::grazing);
    effective |= !edge_on(b) && !coplanar(b);
  }
  if (where == ViewpointSide::in_front && !effective) {
    out.rule = LimitRule::ordinary;
    out.region = view(source, v, list);
    return finish();
  }
  out.rule = where == ViewpointSide::in_front ? LimitRule::touching : LimitRule::in_source_plane;

  // The source's frame and convex hull, which every limit cutter is clipped to
  PlaneFrame frame(src.normal, s3[0]);
  std::vector<Point_2> s2;
  for (const Point_3& x : s3) s2.push_back(frame.to_2d(x));
  std::vector<Point_3> hull3;
  for (const Point_2& q : source_hull(s2)) hull3.push_back(frame.to_3d(q));
  LimitShadows shadows{frame, hull3, {}, {}, {}};
  std::vector<std::vector<Point_2>> projected;
  std::vector<ProjectedBlocker> blockers;
  std::optional<Pyramid> pyr;
  if (where == ViewpointSide::in_front) pyr.emplace(src.normal, s3, v);

  // Each blocker's shadow in the limit
  for (std::size_t i = 0; i < cands.size(); ++i) {
    int b = cands[i];
    if (b == source.polygon) continue;
    ++out.region.candidates;
    const Vector_3& m = sc.polygons.at(static_cast<std::size_t>(b)).normal;
    const PreparedPolygon& prep = m_impl->polygons[static_cast<std::size_t>(b)];
    bool removed = false;
    if (!holding[i].empty()) {
      // v in b's closed polygon: b seen edge-on in the limit too if u lies in its plane; a polygon
      // coplanar with the source meets sight lines at their ends only
      if (edge_on(b) || coplanar(b)) continue;
      for (std::size_t k : holding[i]) removed |= add_touching_shadow(shadows, v, u, b, m, prep, prep.triangles[k]);
    } else if (pyr) {
      // Continuity: b is projected from v
      removed = project_blocker(*pyr, b, m, prep, projected, blockers, m_impl->clip_first);
    } else {
      for (const std::array<int, 3>& t : prep.triangles)
        removed |= add_in_plane_shadow(shadows, v, source_side, b, prep, t);
    }
    if (removed) {
      ++out.region.blockers;
      out.region.blocker_polygons.push_back(b);
    }
  }
  std::sort(out.region.blocker_polygons.begin(), out.region.blocker_polygons.end());
  for (Degeneracy d : DegeneracyCounts::all())
    if (shadows.tags[static_cast<std::size_t>(d)]) tag(d);

  // Subtract every cutter from the source
  std::vector<std::vector<Point_2>> cutters = std::move(projected);
  for (std::vector<Point_2>& c : shadows.cutters) cutters.push_back(std::move(c));
  subtract_and_tag(out.region, frame, s2, s3, cutters, blockers, shadows.lines, m_impl->polygons, sc);
  return finish();
}

std::vector<std::vector<Point_3>> VisibleRegion::point_loops() const {
  std::vector<std::vector<Point_3>> out;
  for (const auto& loop : loops) {
    std::vector<Point_3> pts;
    for (const RegionVertex& v : loop) pts.push_back(v.point);
    out.push_back(std::move(pts));
  }
  return out;
}

Vector_3 VisibleRegion::vector_area_2x() const {
  Vector_3 total{0, 0, 0};
  for (const std::vector<Point_3>& loop : point_loops()) total = total + newell_normal(loop);
  return total;
}

Real VisibleRegion::area() const { return std::sqrt(to_real(dot(vector_area_2x(), vector_area_2x()))) / 2; }

std::size_t VisibleRegion::vertex_count() const {
  std::size_t n = 0;
  for (const auto& loop : loops) n += loop.size();
  return n;
}

std::array<int, 4> VisibleRegion::kind_counts() const {
  std::array<int, 4> c{};
  for (const auto& loop : loops)
    for (const RegionVertex& v : loop) ++c[static_cast<std::size_t>(v.kind)];
  return c;
}

DegeneracyCounts VisibleRegion::degeneracies() const {
  DegeneracyCounts d;
  for (const auto& loop : loops)
    for (const RegionVertex& v : loop)
      for (Degeneracy t : v.tags) d.add(t);
  return d;
}

bool VisibleRegion::is_valid(std::ostream* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why << "visible region of polygon " << source << ": " << msg << "\n";
    return false;
  };
  for (const auto& loop : loops) {
    if (loop.size() < 3) return fail("a loop has fewer than 3 vertices");
    for (const RegionVertex& v : loop) {
      if (v.generators.empty()) return fail("vertex " + to_string(v.point) + " has no generator");
      bool generic = v.kind != RegionVertexKind::degenerate;
      if (generic != v.tags.empty()) return fail("vertex " + to_string(v.point) + ": kind and tags disagree");
    }
  }
  return true;
}

void classify_region_vertex(RegionVertex& rv, std::size_t vertices, std::size_t edges, int plane_lines) {
  std::sort(rv.generators.begin(), rv.generators.end(), [](const ViewGenerator& a, const ViewGenerator& b) {
    return std::tie(a.kind, a.polygon, a.index) < std::tie(b.kind, b.polygon, b.index);
  });
  rv.generators.erase(std::unique(rv.generators.begin(), rv.generators.end()), rv.generators.end());
  rv.tags.clear();
  // One vertex alone, or two edges alone, is generic; anything else coincides
  if (vertices == 1 && edges == 0) {
    bool is_source = std::any_of(rv.generators.begin(), rv.generators.end(),
                                 [](const ViewGenerator& g) { return g.kind == ViewGenerator::Kind::source_vertex; });
    rv.kind = is_source ? RegionVertexKind::source_vertex : RegionVertexKind::blocker_vertex;
  } else if (vertices == 0 && edges == 2) {
    rv.kind = RegionVertexKind::edge_crossing;
  } else {
    rv.kind = RegionVertexKind::degenerate;
    if (vertices >= 2) rv.tags.push_back(Degeneracy::aligned_vertices);
    if (vertices == 0 && edges >= 3) rv.tags.push_back(Degeneracy::many_edges);
    if (vertices >= 1 && edges >= 1) rv.tags.push_back(Degeneracy::grazing);
    if (plane_lines > 0) rv.tags.push_back(Degeneracy::touching);
  }
}

Element Element::whole(const Scene& scene, int index) {
  return Element{index, scene.points_of(scene.polygons.at(static_cast<std::size_t>(index)))};
}

Element Element::point(const Point_3& p, int polygon) { return Element{polygon, {p}}; }

} // namespace penumbra
