// Source refinement: a stored view split among the children of its source (paper sec. 5.3).
#include "penumbra/view/split_view.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/scene.hpp"

#include <algorithm>

namespace penumbra {

namespace {

bool is_source_generator(const ViewGenerator& g) {
  return g.kind == ViewGenerator::Kind::source_vertex || g.kind == ViewGenerator::Kind::source_edge;
}

/// How many vertices and edge lines a vertex's stabbing line meets (classify_region_vertex's counts).
struct Counts {
  std::size_t vertices = 0, edges = 0;
  int planes = 0;
};

Counts source_counts(const std::vector<ViewGenerator>& g) {
  Counts c;
  for (const ViewGenerator& x : g) {
    if (x.kind == ViewGenerator::Kind::source_vertex) ++c.vertices;
    if (x.kind == ViewGenerator::Kind::source_edge) ++c.edges;
  }
  return c;
}

/// One child of the source: its corners, and the normal its sides are oriented by.
struct Child {
  const Element& element;
  Vector_3 normal;
  std::size_t sides() const { return element.points.size(); }
  const Point_3& corner(std::size_t k) const { return element.points[k % sides()]; }
  /// > 0 strictly inside side k's half-plane, 0 on its line.
  Rational side(std::size_t k, const Point_3& x) const {
    return dot(cross(corner(k + 1) - corner(k), x - corner(k)), normal);
  }
  /// The source generators x has as a point of the child: its corner j, or the sides j holding it.
  std::vector<ViewGenerator> source_generators(const Point_3& x) const {
    for (std::size_t j = 0; j < sides(); ++j)
      if (x == corner(j)) return {{ViewGenerator::Kind::source_vertex, element.polygon, static_cast<int>(j)}};
    std::vector<ViewGenerator> out;
    for (std::size_t j = 0; j < sides(); ++j)
      if (collinear(corner(j), corner(j + 1), x) && locate_on_segment(corner(j), corner(j + 1), x) == OnSegment::inside)
        out.push_back({ViewGenerator::Kind::source_edge, element.polygon, static_cast<int>(j)});
    return out;
  }
};

/// The parent's counts of a vertex, from its kind (a degenerate one keeps its tags' meaning).
Counts parent_counts(const RegionVertex& v) {
  switch (v.kind) {
  case RegionVertexKind::source_vertex:
  case RegionVertexKind::blocker_vertex:
    return {1, 0, 0};
  case RegionVertexKind::edge_crossing:
    return {0, 2, 0};
  case RegionVertexKind::degenerate:
    break;
  }
  Counts c{0, 3, 0}; // degenerate: at least a coincidence, which the child keeps
  bool aligned = std::find(v.tags.begin(), v.tags.end(), Degeneracy::aligned_vertices) != v.tags.end();
  bool grazing = std::find(v.tags.begin(), v.tags.end(), Degeneracy::grazing) != v.tags.end();
  if (aligned) c = {2, 0, 0};
  if (grazing) c = {1, 1, 0};
  if (std::find(v.tags.begin(), v.tags.end(), Degeneracy::touching) != v.tags.end()) c.planes = 1;
  return c;
}

/// A vertex of the region as a vertex of the child: the source's generators renamed to the child's,
/// its kind from the counts with the parent's source contacts replaced by the child's.
RegionVertex as_child_vertex(RegionVertex v, const Child& c, Counts counts) {
  Counts before = source_counts(v.generators);
  v.generators.erase(std::remove_if(v.generators.begin(), v.generators.end(), is_source_generator), v.generators.end());
  std::vector<ViewGenerator> now = c.source_generators(v.point);
  Counts after = source_counts(now);
  v.generators.insert(v.generators.end(), now.begin(), now.end());
  counts.vertices = counts.vertices - std::min(counts.vertices, before.vertices) + after.vertices;
  counts.edges = counts.edges - std::min(counts.edges, before.edges) + after.edges;
  std::vector<Degeneracy> old = v.tags;
  bool was_degenerate = v.kind == RegionVertexKind::degenerate;
  classify_region_vertex(v, counts.vertices, counts.edges, counts.planes);
  if (was_degenerate) { // a coincidence of the parent's stays one
    v.kind = RegionVertexKind::degenerate;
    v.tags.insert(v.tags.end(), old.begin(), old.end());
    std::sort(v.tags.begin(), v.tags.end());
    v.tags.erase(std::unique(v.tags.begin(), v.tags.end()), v.tags.end());
  }
  return v;
}

/// Where the region edge a -> b crosses side k's line: the point, with the edge's own generators
/// (those a and b share, the source's aside) and the child's there.
RegionVertex crossing(const Scene& scene, const RegionVertex& a, const RegionVertex& b, const Rational& sa,
                      const Rational& sb, const Child& c) {
  RegionVertex v;
  v.point = a.point + (sa / (sa - sb)) * (b.point - a.point);
  // The region edge's line: a blocker's edge or plane both ends lie on (one line, however many
  // polygons share it), or none when the edge runs along the source's boundary. An end that is a
  // blocker vertex lies on that polygon's two edges at it.
  auto on = [&](const RegionVertex& x, const ViewGenerator& g) {
    if (std::find(x.generators.begin(), x.generators.end(), g) != x.generators.end()) return true;
    if (g.kind != ViewGenerator::Kind::blocker_edge) return false;
    int n = static_cast<int>(scene.polygons[static_cast<std::size_t>(g.polygon)].vertices.size());
    return std::any_of(x.generators.begin(), x.generators.end(), [&](const ViewGenerator& h) {
      return h.kind == ViewGenerator::Kind::blocker_vertex && h.polygon == g.polygon &&
             (h.index == g.index || h.index == (g.index + 1) % n);
    });
  };
  Counts counts;
  for (const RegionVertex* x : {&a, &b})
    for (const ViewGenerator& g : x->generators)
      if ((g.kind == ViewGenerator::Kind::blocker_edge || g.kind == ViewGenerator::Kind::blocker_plane) &&
          on(x == &a ? b : a, g) && std::find(v.generators.begin(), v.generators.end(), g) == v.generators.end()) {
        v.generators.push_back(g);
        counts.edges = 1;
        if (g.kind == ViewGenerator::Kind::blocker_plane) counts.planes = 1;
      }
  // Two ends at consecutive vertices of one blocker: the edge between them
  for (const ViewGenerator& g : a.generators)
    for (const ViewGenerator& h : b.generators) {
      if (g.kind != ViewGenerator::Kind::blocker_vertex || h.kind != ViewGenerator::Kind::blocker_vertex ||
          g.polygon != h.polygon)
        continue;
      int n = static_cast<int>(scene.polygons[static_cast<std::size_t>(g.polygon)].vertices.size());
      int e = (g.index + 1) % n == h.index ? g.index : (h.index + 1) % n == g.index ? h.index : -1;
      ViewGenerator edge{ViewGenerator::Kind::blocker_edge, g.polygon, e};
      if (e >= 0 && std::find(v.generators.begin(), v.generators.end(), edge) == v.generators.end()) {
        v.generators.push_back(edge);
        counts.edges = 1;
      }
    }
  return as_child_vertex(v, c, counts);
}

/// Drop the zero-width spikes clipping leaves where the region runs along a child's side and back
/// (a vertex whose neighbours lie on one line with it, on the same side of it).
void drop_spikes(std::vector<RegionVertex>& loop) {
  bool changed = true;
  while (changed && loop.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < loop.size() && loop.size() >= 3; ++i) {
      const Point_3 &a = loop[(i + loop.size() - 1) % loop.size()].point, &b = loop[i].point,
                    &c = loop[(i + 1) % loop.size()].point;
      bool spike = a == c || (collinear(a, b, c) && sgn(dot(a - b, c - b)) > 0);
      if (!spike) continue;
      loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(i));
      if (a == c && loop.size() >= 2) loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(i % loop.size()));
      changed = true;
    }
  }
}

/// A loop clipped to the child (Sutherland-Hodgman: the child is convex), exactly.
std::vector<RegionVertex> clip_loop(const Scene& scene, const std::vector<RegionVertex>& loop, const Child& c) {
  std::vector<RegionVertex> cur;
  for (const RegionVertex& v : loop) cur.push_back(as_child_vertex(v, c, parent_counts(v)));
  for (std::size_t k = 0; k < c.sides() && !cur.empty(); ++k) {
    std::vector<RegionVertex> next;
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const RegionVertex &a = cur[i], &b = cur[(i + 1) % cur.size()];
      Rational sa = c.side(k, a.point), sb = c.side(k, b.point);
      if (sgn(sa) >= 0) next.push_back(a);
      if ((sgn(sa) > 0 && sgn(sb) < 0) || (sgn(sa) < 0 && sgn(sb) > 0))
        next.push_back(crossing(scene, a, b, sa, sb, c));
    }
    cur = std::move(next);
  }
  // Repeated points, from a corner or an edge on a side's line
  std::vector<RegionVertex> out;
  for (RegionVertex& v : cur)
    if (out.empty() || !(out.back().point == v.point)) out.push_back(std::move(v));
  while (out.size() > 1 && out.front().point == out.back().point) out.pop_back();
  drop_spikes(out);
  return out;
}

/// Split a clipped loop at its bridges: where the clip joins two parts of a child's view along a
/// side, the loop runs along the side and back. Each edge is cut at the loop's vertices lying
/// inside it, edges met both ways cancel, and the rest are linked into loops.
std::vector<std::vector<RegionVertex>> split_bridges(const std::vector<RegionVertex>& loop) {
  const std::size_t n = loop.size();
  // Vertices by exact point; each edge cut at the vertices strictly inside it, in order
  std::vector<std::size_t> id(n);
  std::vector<const RegionVertex*> vertex;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = 0;
    while (k < vertex.size() && !(vertex[k]->point == loop[i].point)) ++k;
    if (k == vertex.size()) vertex.push_back(&loop[i]);
    id[i] = k;
  }
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3 &a = loop[i].point, &b = loop[(i + 1) % n].point;
    Vector_3 d = b - a;
    std::vector<std::pair<Rational, std::size_t>> inside;
    for (std::size_t k = 0; k < vertex.size(); ++k) {
      const Point_3& x = vertex[k]->point;
      if (!collinear(a, b, x) || x == a || x == b) continue;
      Rational t = dot(x - a, d) / dot(d, d);
      if (t > 0 && t < 1) inside.emplace_back(t, k);
    }
    std::sort(inside.begin(), inside.end());
    std::size_t from = id[i];
    for (const auto& [t, k] : inside) {
      edges.emplace_back(from, k);
      from = k;
    }
    edges.emplace_back(from, id[(i + 1) % n]);
  }
  // Edges met both ways are a bridge: both go
  std::vector<bool> gone(edges.size(), false);
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size() && !gone[i]; ++j)
      if (!gone[j] && edges[i].first == edges[j].second && edges[i].second == edges[j].first) gone[i] = gone[j] = true;
  if (std::none_of(gone.begin(), gone.end(), [](bool g) { return g; })) return {loop};
  std::vector<std::vector<RegionVertex>> out;
  for (std::size_t start = 0; start < edges.size(); ++start) {
    if (gone[start]) continue;
    std::vector<RegionVertex> piece;
    std::size_t e = start;
    while (!gone[e]) {
      gone[e] = true;
      piece.push_back(*vertex[edges[e].first]);
      std::size_t next = edges.size();
      for (std::size_t f = 0; f < edges.size() && next == edges.size(); ++f)
        if (!gone[f] && edges[f].first == edges[e].second) next = f;
      if (next == edges.size()) break;
      e = next;
    }
    out.push_back(std::move(piece));
  }
  return out;
}

Vector_3 loop_area_2x(const std::vector<RegionVertex>& loop) {
  std::vector<Point_3> pts;
  for (const RegionVertex& v : loop) pts.push_back(v.point);
  return newell_normal(pts);
}

} // namespace

std::vector<VisibleRegion> split_view(const Scene& scene, const VisibleRegion& parent,
                                      const std::vector<Element>& children) {
  std::vector<VisibleRegion> out;
  for (const Element& e : children) {
    Child c{e, newell_normal(e.points)};
    VisibleRegion r;
    r.source = parent.source;
    r.viewpoint = parent.viewpoint;
    r.candidates = parent.candidates;
    r.blockers = parent.blockers;
    r.blocker_polygons = parent.blocker_polygons;
    for (const std::vector<RegionVertex>& loop : parent.loops)
      for (std::vector<RegionVertex>& piece : split_bridges(clip_loop(scene, loop, c)))
        if (piece.size() >= 3 && !loop_area_2x(piece).is_zero()) r.loops.push_back(std::move(piece));
    r.unoccluded = parent.unoccluded || r.vector_area_2x() == c.normal;
    out.push_back(std::move(r));
  }
  return out;
}

} // namespace penumbra
