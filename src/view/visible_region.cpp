#include "penumbra/view/visible_region.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"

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
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3& a = poly[i];
    const Point_3& b = poly[(i + 1) % n];
    Rational fa = h.value(a), fb = h.value(b);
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
  std::vector<std::array<int, 3>> triangles;
};

/// A blocker's projected features, for tagging region vertices.
struct ProjectedBlocker {
  int polygon = 0;
  std::vector<std::optional<Point_2>> vertices; ///< projection of vertex i if it lies in the pyramid
  std::vector<std::optional<std::pair<Point_2, Point_2>>> edges; ///< projected clipped edge i
  bool crosses_source_plane = false;
};

} // namespace

struct ExactViewer::Impl {
  const Scene* scene = nullptr;
  std::vector<PreparedPolygon> polygons;
  internal::BoxTree tree;
};

ExactViewer::ExactViewer(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->scene = &scene;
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

/// The pyramid (p, source element): planes through p and each edge of the source's convex hull,
/// and the source's half-space; with the central projection from p onto the source's plane.
struct Pyramid {
  Point_3 p;
  PlaneFrame frame;
  HalfSpace source_side; ///< δ(X) >= 0: on p's side of the source plane
  Rational h;            ///< δ(p) > 0
  std::vector<HalfSpace> planes;
  std::vector<Point_2> s2; ///< the source element's points in the frame

  Pyramid(const Vector_3& normal, const std::vector<Point_3>& s3, const Point_3& viewpoint)
      : p(viewpoint), frame(normal, s3[0]), source_side{normal, s3[0]}, h(source_side.value(viewpoint)) {
    for (const Point_3& v : s3) s2.push_back(frame.to_2d(v));
    std::vector<Point_3> hull3;
    for (const Point_2& q : convex_hull(s2)) hull3.push_back(frame.to_3d(q));
    Vector_3 centroid_offset{0, 0, 0};
    for (const Point_3& v : hull3) centroid_offset = centroid_offset + (v - p);
    for (std::size_t i = 0; i < hull3.size(); ++i) {
      Vector_3 m = cross(hull3[i] - p, hull3[(i + 1) % hull3.size()] - p);
      if (sgn(dot(m, centroid_offset)) < 0) m = -m;
      planes.push_back({m, p});
    }
    planes.push_back(source_side);
  }
  /// X' = p + (X - p) h / (h - δ(X)), in the source's 2D frame
  Point_2 project(const Point_3& x) const {
    Rational t = h / (h - source_side.value(x));
    return frame.to_2d(p + t * (x - p));
  }
  bool contains(const Point_3& v) const {
    return std::all_of(planes.begin(), planes.end(), [&](const HalfSpace& hs) { return sgn(hs.value(v)) >= 0; });
  }
};

/// Clip polygon b's triangles to the pyramid and project them as cutters; keep its projected
/// vertices and edges for tagging. False if it removes nothing: seen edge-on from p, coplanar with
/// the source or behind it (it meets open sight lines at most at their ends), or outside.
bool project_blocker(const Pyramid& pyr, int b, const Vector_3& normal, const PreparedPolygon& prep,
                     std::vector<std::vector<Point_2>>& cutters, std::vector<ProjectedBlocker>& blockers) {
  HalfSpace bplane{normal, prep.points[0]};
  if (sgn(bplane.value(pyr.p)) == 0) return false;
  bool any_positive = false, any_negative = false;
  for (const Point_3& v : prep.points) {
    int sg = sgn(pyr.source_side.value(v));
    any_positive |= sg > 0;
    any_negative |= sg < 0;
  }
  if (!any_positive) return false;
  std::size_t before = cutters.size();
  for (const std::array<int, 3>& t : prep.triangles) {
    std::vector<Point_3> piece{prep.points[static_cast<std::size_t>(t[0])], prep.points[static_cast<std::size_t>(t[1])],
                               prep.points[static_cast<std::size_t>(t[2])]};
    for (const HalfSpace& hs : pyr.planes) {
      piece = clip(piece, hs);
      if (piece.size() < 3) break;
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

/// The region vertex at q, tagged with the elements whose lines through p meet there.
RegionVertex tag_vertex(const Point_2& q, const Pyramid& pyr, int source, const std::vector<Point_3>& s3,
                        const std::vector<ProjectedBlocker>& blockers, const std::vector<PreparedPolygon>& polygons,
                        const Scene& sc) {
  const std::vector<Point_2>& s2 = pyr.s2;
  RegionVertex rv;
  rv.point = pyr.frame.to_3d(q);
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
  for (const ProjectedBlocker& pb : blockers) {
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
      const std::optional<Point_2>& e0 = pb.vertices[i];
      const std::optional<Point_2>& e1 = pb.vertices[(i + 1) % nb];
      if ((e0 && *e0 == q) || (e1 && *e1 == q)) continue; // the edge's own endpoint
      if (!on_closed_segment(q, pb.edges[i]->first, pb.edges[i]->second)) continue;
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
  std::size_t nvtx = vertex_positions.size(), nedge = edge_lines.size() + static_cast<std::size_t>(plane_lines);
  classify_region_vertex(rv, nvtx, nedge, plane_lines);
  return rv;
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
  std::vector<int> candidates;
  if (list) {
    candidates.assign(list->begin(), list->end());
  } else {
    std::vector<Point_3> box_points = s3;
    box_points.push_back(p);
    candidates = m_impl->tree.query(internal::Box3::around(box_points));
  }
  std::vector<std::vector<Point_2>> cutters;
  std::vector<ProjectedBlocker> blockers;
  for (int b : candidates) {
    if (b == source.polygon) continue;
    ++region.candidates;
    if (project_blocker(pyr, b, sc.polygons.at(static_cast<std::size_t>(b)).normal,
                        m_impl->polygons[static_cast<std::size_t>(b)], cutters, blockers)) {
      ++region.blockers;
      region.blocker_polygons.push_back(b);
    }
  }
  std::sort(region.blocker_polygons.begin(), region.blocker_polygons.end());

  // Subtract the union of the projections from the source
  std::vector<std::vector<Point_2>> loops2;
  if (cutters.empty()) {
    region.unoccluded = true;
    loops2.push_back(s2);
    if (sgn(signed_area_2x(s2)) < 0) std::reverse(loops2.back().begin(), loops2.back().end());
  } else {
    for (PolygonWithHoles_2& piece : difference(s2, cutters)) {
      loops2.push_back(std::move(piece.outer));
      for (std::vector<Point_2>& hole : piece.holes) loops2.push_back(std::move(hole));
    }
  }

  for (const std::vector<Point_2>& loop2 : loops2) {
    std::vector<RegionVertex> loop;
    for (const Point_2& q : loop2) loop.push_back(tag_vertex(q, pyr, source.polygon, s3, blockers, m_impl->polygons, sc));
    region.loops.push_back(std::move(loop));
  }
  return region;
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
