// The one CGAL translation unit of the mesh module: the hierarchy of constrained Delaunay
// triangulations (paper sec. 3.1). Compiling the CDT takes ~25 s; keep it in this file only.
#include "penumbra/mesh/hierarchical_triangulation.hpp"

#include "penumbra/exact/polygon_2.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace penumbra {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using CPoint_2 = K::Point_2;
static_assert(std::is_same_v<FT::ET, Rational>, "Epeck's exact number type is expected to be mpq_class");

struct VInfo {
  std::int64_t id = -1; ///< the hierarchy's VertexId, -1 until resolved
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_intersections_tag: crossing constraints meet at an exactly constructed vertex.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_intersections_tag>;

CPoint_2 to_cgal(const Point_2& p) { return CPoint_2(FT(p.x), FT(p.y)); }
Point_2 from_cgal(const CPoint_2& p) { return {CGAL::exact(p.x()), CGAL::exact(p.y())}; }

struct LessXY {
  bool operator()(const Point_2& a, const Point_2& b) const { return compare_xy(a, b) < 0; }
};

Rational cross(const Point_2& o, const Point_2& a, const Point_2& b) {
  Rational r = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  return r;
}
int orient(const Point_2& o, const Point_2& a, const Point_2& b) { return sgn(cross(o, a, b)); }

Rational dot_from(const Point_2& o, const Point_2& a, const Point_2& b) {
  Rational r = (a.x - o.x) * (b.x - o.x) + (a.y - o.y) * (b.y - o.y);
  return r;
}

/// p strictly inside segment ab (a != b).
bool on_open_segment(const Point_2& a, const Point_2& b, const Point_2& p) {
  // Bounding box first: comparisons are cheaper than the orientation's products
  if ((p.x < a.x && p.x < b.x) || (p.x > a.x && p.x > b.x) || (p.y < a.y && p.y < b.y) || (p.y > a.y && p.y > b.y))
    return false;
  return orient(a, b, p) == 0 && sgn(dot_from(a, b, p)) > 0 && sgn(dot_from(b, a, p)) > 0;
}
/// p on closed segment ab.
bool on_closed_segment(const Point_2& a, const Point_2& b, const Point_2& p) {
  return p == a || p == b || on_open_segment(a, b, p);
}

Point_2 lerp(const Point_2& a, const Point_2& b, const Rational& t) {
  Rational x = a.x + t * (b.x - a.x);
  Rational y = a.y + t * (b.y - a.y);
  return {x, y};
}

/// Parameter of p (on line ab) along ab.
Rational param(const Point_2& a, const Point_2& b, const Point_2& p) {
  Rational t = dot_from(a, b, p) / dot_from(a, b, b);
  return t;
}

Rational triangle_area(const Point_2& a, const Point_2& b, const Point_2& c) {
  Rational r = cross(a, b, c) / 2;
  return r;
}

bool in_closed_triangle(const std::array<Point_2, 3>& t, const Point_2& p) {
  return orient(t[0], t[1], p) >= 0 && orient(t[1], t[2], p) >= 0 && orient(t[2], t[0], p) >= 0;
}

/// The part of segment ab in the closed counter-clockwise triangle t, if it has positive length.
std::optional<std::pair<Point_2, Point_2>> clip(const Point_2& a, const Point_2& b, const std::array<Point_2, 3>& t) {
  Rational lo = 0, hi = 1;
  for (std::size_t i = 0; i < 3; ++i) {
    // Keep orient(t_i, t_i+1, a + s (b - a)) >= 0, linear in s
    const Point_2& e0 = t[i];
    const Point_2& e1 = t[(i + 1) % 3];
    Rational fa = cross(e0, e1, a), fb = cross(e0, e1, b);
    if (fa == fb) {
      if (sgn(fa) < 0) return std::nullopt;
      continue;
    }
    Rational s = fa / (fa - fb);
    if (fb > fa)
      lo = std::max(lo, s);
    else
      hi = std::min(hi, s);
  }
  if (lo >= hi) return std::nullopt;
  return std::make_pair(lerp(a, b, lo), lerp(a, b, hi));
}

/// The same point with coordinates in lowest terms (callers may pass mpq_class(n, d) as built).
Point_2 canonical(Point_2 p) {
  p.x.canonicalize();
  p.y.canonicalize();
  return p;
}

std::string str(const Point_2& p) {
  std::ostringstream os;
  os << p;
  return os.str();
}

void add_tag(MeshVertex& v, Degeneracy d) {
  if (!v.has(d)) {
    v.tags.push_back(d);
    std::sort(v.tags.begin(), v.tags.end());
  }
}

} // namespace

bool MeshVertex::has(Degeneracy d) const { return std::find(tags.begin(), tags.end(), d) != tags.end(); }

struct HierarchicalTriangulation::Impl {
  struct Node {
    std::optional<NodeId> parent;
    int level = -1;
    std::array<VertexId, 3> corners{};
    bool alive = true;
    std::vector<NodeId> children;
    std::unique_ptr<CDT> cdt; ///< set once the node is subdivided
  };
  /// What to insert in one node's CDT.
  struct Work {
    std::vector<Point_2> points;
    std::vector<std::pair<Point_2, Point_2>> segments;
  };

  std::vector<MeshVertex> vertices;
  std::map<Point_2, VertexId, LessXY> index;
  std::vector<VertexId> polygon;
  std::vector<Point_2> polygon_points;
  Rational area;
  std::vector<MeshConstraint> constraints;
  std::vector<Node> nodes; // nodes[0] is the root

  const Point_2& pos(VertexId v) const { return vertices[v].position; }
  std::array<Point_2, 3> triangle(NodeId n) const {
    const auto& c = nodes[n].corners;
    return {pos(c[0]), pos(c[1]), pos(c[2])};
  }
  bool is_leaf(NodeId n) const { return n != 0 && !nodes[n].cdt; }

  VertexId vertex_for(const Point_2& p, const Provenance& prov) {
    auto it = index.find(p);
    if (it != index.end()) return it->second;
    VertexId id = static_cast<VertexId>(vertices.size());
    vertices.push_back({p, prov, {}});
    index.emplace(p, id);
    return id;
  }

  bool in_node(NodeId n, const Point_2& p) const {
    if (n == 0) return bounded_side(polygon_points, p) != BoundedSide::outside;
    return in_closed_triangle(triangle(n), p);
  }

  bool all_children_leaves(NodeId n) const {
    return std::all_of(nodes[n].children.begin(), nodes[n].children.end(), [&](NodeId c) { return is_leaf(c); });
  }

  /// Placement rule: refine the leaf's level if its parent has only leaf children, else subdivide.
  NodeId target_for_leaf(NodeId leaf) const {
    NodeId p = *nodes[leaf].parent;
    return all_children_leaves(p) ? p : leaf;
  }

  std::vector<NodeId> live_leaves() const {
    std::vector<NodeId> out;
    for (NodeId n = 1; n < nodes.size(); ++n)
      if (nodes[n].alive && is_leaf(n)) out.push_back(n);
    return out;
  }

  // Insert points and constraints in node n's CDT, then rebuild n's children from its faces.
  //
  //   before: n a leaf (or with leaf children)   after: n's CDT holds p; each face a new leaf
  //        c2                                          c2
  //       /  \ .                                      / | \ .
  //      / p  \ .       insert p                    /  p  \ .
  //     c0----c1                                   c0--'--c1
  void apply(NodeId n, const Work& work, const Provenance& prov) {
    if (!nodes[n].cdt) {
      // Subdivide a leaf: its own CDT, its boundary constrained
      auto cdt = std::make_unique<CDT>();
      std::array<CDT::Vertex_handle, 3> h;
      for (std::size_t i = 0; i < 3; ++i) {
        h[i] = cdt->insert(to_cgal(pos(nodes[n].corners[i])));
        h[i]->info().id = nodes[n].corners[i];
      }
      for (std::size_t i = 0; i < 3; ++i) cdt->insert_constraint(h[i], h[(i + 1) % 3]);
      nodes[n].cdt = std::move(cdt);
    }
    CDT& cdt = *nodes[n].cdt;

    // Insert the points and segments, naming each known vertex
    for (const Point_2& p : work.points) cdt.insert(to_cgal(p))->info().id = vertex_for(p, prov);
    for (const auto& [a, b] : work.segments) {
      CDT::Vertex_handle ha = cdt.insert(to_cgal(a));
      ha->info().id = vertex_for(a, prov);
      CDT::Vertex_handle hb = cdt.insert(to_cgal(b));
      hb->info().id = vertex_for(b, prov);
      cdt.insert_constraint(ha, hb);
    }

    // Name the vertices CGAL constructed where constraints cross
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
      if (v->info().id >= 0) continue;
      Point_2 p = from_cgal(v->point());
      v->info().id = vertex_for(p, prov);
    }

    // Rebuild the children from the faces (the root keeps only faces inside the polygon)
    for (NodeId c : nodes[n].children) nodes[c].alive = false;
    nodes[n].children.clear();
    std::vector<std::array<VertexId, 3>> faces;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      std::array<VertexId, 3> c;
      for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = static_cast<VertexId>(f->vertex(i)->info().id);
      if (n == 0) {
        Rational cx = (pos(c[0]).x + pos(c[1]).x + pos(c[2]).x) / 3;
        Rational cy = (pos(c[0]).y + pos(c[1]).y + pos(c[2]).y) / 3;
        if (bounded_side(polygon_points, Point_2{cx, cy}) != BoundedSide::inside) continue;
      }
      // Rotate so the smallest id comes first: a deterministic key
      std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
      faces.push_back(c);
    }
    std::sort(faces.begin(), faces.end());
    for (const auto& c : faces) {
      NodeId id = static_cast<NodeId>(nodes.size());
      Node child;
      child.parent = n;
      child.level = nodes[n].level + 1;
      child.corners = c;
      nodes.push_back(std::move(child));
      nodes[n].children.push_back(id);
    }
  }

  void apply_all(const std::map<NodeId, Work>& groups, const Provenance& prov) {
    for (const auto& [n, work] : groups) apply(n, work, prov);
  }

  // Matching (paper Fig. 4): a vertex created by this operation that lies inside an edge of a leaf
  // is inserted in that leaf (by the placement rule), until no leaf has one. Vertices older than
  // the operation cannot hang (the leaves were conforming before), and matching creates none.
  // Cost: O(leaves * new vertices) per round.
  void match(VertexId first_new, const Provenance& prov) {
    for (;;) {
      std::map<NodeId, Work> groups;
      for (NodeId leaf : live_leaves()) {
        std::array<Point_2, 3> t = triangle(leaf);
        for (VertexId v = first_new; v < vertices.size(); ++v)
          for (std::size_t i = 0; i < 3; ++i)
            if (on_open_segment(t[i], t[(i + 1) % 3], pos(v))) groups[target_for_leaf(leaf)].points.push_back(pos(v));
      }
      if (groups.empty()) return;
      apply_all(groups, prov);
    }
  }

  void check_node_for_insertion(NodeId at) const {
    if (at >= nodes.size() || !nodes[at].alive)
      throw std::invalid_argument("mesh insertion: node " + std::to_string(at) + " is not a live node");
    if (!is_leaf(at) && !all_children_leaves(at))
      throw std::invalid_argument("mesh insertion: node " + std::to_string(at) +
                                  " has a subdivided child; insert at its leaves instead");
  }

  // Tag the vertices on ab (DESIGN.md sec. 4): coincident_discontinuities when another inserted
  // segment passes through the vertex, or when ab passes through a vertex that existed before it.
  // Cost: O(vertices * constraints).
  void tag_segment(const Point_2& a, const Point_2& b, VertexId first_new) {
    std::size_t self = constraints.size() - 1;
    for (VertexId v = 0; v < vertices.size(); ++v) {
      const Point_2& p = pos(v);
      if (!on_closed_segment(a, b, p)) continue;
      bool coincident = v < first_new && p != a && p != b;
      for (std::size_t c = 0; c < self && !coincident; ++c)
        coincident = on_closed_segment(constraints[c].a, constraints[c].b, p);
      if (coincident) add_tag(vertices[v], Degeneracy::coincident_discontinuities);
    }
  }

  // A new point where two inserted segments overlap or cross is coincident_discontinuities.
  // Cost: O(constraints).
  void tag_point(VertexId v) {
    int on = 0;
    for (const MeshConstraint& k : constraints) on += on_closed_segment(k.a, k.b, pos(v));
    if (on >= 2) add_tag(vertices[v], Degeneracy::coincident_discontinuities);
  }

  void check_segment_in_polygon(const Point_2& a, const Point_2& b) const {
    // Split ab where it meets the boundary; every piece's midpoint must be in the closed polygon
    std::vector<Rational> ts{0, 1};
    std::size_t n = polygon_points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point_2& p = polygon_points[i];
      const Point_2& q = polygon_points[(i + 1) % n];
      Rational dx = b.x - a.x, dy = b.y - a.y, ex = q.x - p.x, ey = q.y - p.y;
      Rational den = dx * ey - dy * ex;
      if (sgn(den) != 0) {
        Rational t = ((p.x - a.x) * ey - (p.y - a.y) * ex) / den;
        Rational s = ((p.x - a.x) * dy - (p.y - a.y) * dx) / den;
        if (sgn(s) >= 0 && s <= 1 && sgn(t) >= 0 && t <= 1) ts.push_back(t);
      } else if (orient(a, b, p) == 0) {
        for (const Point_2* e : {&p, &q}) {
          Rational t = param(a, b, *e);
          if (sgn(t) >= 0 && t <= 1) ts.push_back(t);
        }
      }
    }
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      Rational mid = (ts[i] + ts[i + 1]) / 2;
      Point_2 m = lerp(a, b, mid);
      if (bounded_side(polygon_points, m) == BoundedSide::outside)
        throw std::invalid_argument("mesh insert_segment: segment " + str(a) + " - " + str(b) +
                                    " leaves the polygon (its point " + str(m) + " is outside)");
    }
  }
};

HierarchicalTriangulation::HierarchicalTriangulation(const std::vector<Point_2>& polygon)
    : m(std::make_unique<Impl>()) {
  if (polygon.size() < 3) throw std::invalid_argument("mesh: a polygon needs at least 3 vertices");
  if (!is_simple(polygon)) throw std::invalid_argument("mesh: the polygon is not simple");
  // Orient counter-clockwise
  std::vector<Point_2> pts;
  for (const Point_2& p : polygon) pts.push_back(canonical(p));
  Rational twice = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point_2& p = pts[i];
    const Point_2& q = pts[(i + 1) % pts.size()];
    twice += p.x * q.y - p.y * q.x;
  }
  if (sgn(twice) < 0) {
    std::reverse(pts.begin(), pts.end());
    twice = -twice;
  }
  m->area = twice / 2;
  m->polygon_points = pts;
  Provenance original{ProvenanceKind::original, {}};
  for (const Point_2& p : pts) m->polygon.push_back(m->vertex_for(p, original));

  // Level 0: the CDT of the polygon, its boundary constrained
  m->nodes.emplace_back();
  auto cdt = std::make_unique<CDT>();
  std::vector<CDT::Vertex_handle> h;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    h.push_back(cdt->insert(to_cgal(pts[i])));
    h.back()->info().id = m->polygon[i];
  }
  for (std::size_t i = 0; i < h.size(); ++i) cdt->insert_constraint(h[i], h[(i + 1) % h.size()]);
  m->nodes[0].cdt = std::move(cdt);
  m->apply(0, {}, original);
}

HierarchicalTriangulation::~HierarchicalTriangulation() = default;
HierarchicalTriangulation::HierarchicalTriangulation(HierarchicalTriangulation&&) noexcept = default;
HierarchicalTriangulation& HierarchicalTriangulation::operator=(HierarchicalTriangulation&&) noexcept = default;

VertexId HierarchicalTriangulation::insert_point(const Point_2& p_in, Provenance provenance) {
  Point_2 p = canonical(p_in);
  if (auto v = find_vertex(p)) return *v;
  if (bounded_side(m->polygon_points, p) == BoundedSide::outside)
    throw std::invalid_argument("mesh insert_point: point " + str(p) + " is outside the polygon");
  VertexId first_new = static_cast<VertexId>(m->vertices.size());
  VertexId v = m->vertex_for(p, provenance);
  std::map<NodeId, Impl::Work> groups;
  for (NodeId leaf : m->live_leaves())
    if (in_closed_triangle(m->triangle(leaf), p)) groups[m->target_for_leaf(leaf)].points.push_back(p);
  m->apply_all(groups, provenance);
  m->match(first_new, provenance);
  m->tag_point(v);
  return v;
}

VertexId HierarchicalTriangulation::insert_point(const Point_2& p_in, Provenance provenance, NodeId at) {
  Point_2 p = canonical(p_in);
  m->check_node_for_insertion(at);
  if (!m->in_node(at, p))
    throw std::invalid_argument("mesh insert_point: point " + str(p) + " is not in node " + std::to_string(at));
  if (at != 0) {
    for (VertexId c : m->nodes[at].corners)
      if (m->pos(c) == p) return c;
  }
  VertexId first_new = static_cast<VertexId>(m->vertices.size());
  VertexId v = m->vertex_for(p, provenance);
  m->apply(at, Impl::Work{{p}, {}}, provenance);
  m->match(first_new, provenance);
  m->tag_point(v);
  return v;
}

void HierarchicalTriangulation::insert_segment(const Point_2& a_in, const Point_2& b_in, Provenance provenance) {
  Point_2 a = canonical(a_in), b = canonical(b_in);
  if (a == b) throw std::invalid_argument("mesh insert_segment: degenerate segment at " + str(a));
  m->check_segment_in_polygon(a, b);
  VertexId first_new = static_cast<VertexId>(m->vertices.size());
  m->constraints.push_back({a, b, provenance});

  // Clip ab to every leaf. A piece that is a whole edge of a leaf needs no new vertex, but the
  // edge must become constrained in the parent's CDT if that is refined (or a later insertion
  // could flip it away); a subdivided leaf constrains its boundary anyway.
  std::map<NodeId, Impl::Work> groups;
  for (NodeId leaf : m->live_leaves()) {
    std::array<Point_2, 3> t = m->triangle(leaf);
    auto piece = clip(a, b, t);
    if (!piece) continue;
    bool is_edge = false;
    for (std::size_t i = 0; i < 3; ++i) {
      const Point_2& e0 = t[i];
      const Point_2& e1 = t[(i + 1) % 3];
      if ((piece->first == e0 && piece->second == e1) || (piece->first == e1 && piece->second == e0)) is_edge = true;
    }
    NodeId target = m->target_for_leaf(leaf);
    if (!is_edge || target != leaf) groups[target].segments.push_back(*piece);
  }
  m->apply_all(groups, provenance);
  m->match(first_new, provenance);
  m->tag_segment(a, b, first_new);
}

void HierarchicalTriangulation::insert_segment(const Point_2& a_in, const Point_2& b_in, Provenance provenance,
                                               NodeId at) {
  Point_2 a = canonical(a_in), b = canonical(b_in);
  if (a == b) throw std::invalid_argument("mesh insert_segment: degenerate segment at " + str(a));
  m->check_node_for_insertion(at);
  if (at == 0)
    m->check_segment_in_polygon(a, b);
  else if (!m->in_node(at, a) || !m->in_node(at, b))
    throw std::invalid_argument("mesh insert_segment: segment " + str(a) + " - " + str(b) + " is not in node " +
                                std::to_string(at));
  VertexId first_new = static_cast<VertexId>(m->vertices.size());
  m->constraints.push_back({a, b, provenance});
  m->apply(at, Impl::Work{{}, {{a, b}}}, provenance);
  m->match(first_new, provenance);
  m->tag_segment(a, b, first_new);
}

std::size_t HierarchicalTriangulation::vertex_count() const { return m->vertices.size(); }
const MeshVertex& HierarchicalTriangulation::vertex(VertexId v) const { return m->vertices.at(v); }
std::optional<VertexId> HierarchicalTriangulation::find_vertex(const Point_2& p) const {
  auto it = m->index.find(canonical(p));
  if (it == m->index.end()) return std::nullopt;
  return it->second;
}
const std::vector<VertexId>& HierarchicalTriangulation::polygon() const { return m->polygon; }
Rational HierarchicalTriangulation::polygon_area() const { return m->area; }
const std::vector<MeshConstraint>& HierarchicalTriangulation::constraints() const { return m->constraints; }

NodeId HierarchicalTriangulation::root() const { return 0; }
bool HierarchicalTriangulation::is_alive(NodeId n) const { return n < m->nodes.size() && m->nodes[n].alive; }
bool HierarchicalTriangulation::is_leaf(NodeId n) const { return m->is_leaf(n); }
int HierarchicalTriangulation::level(NodeId n) const { return m->nodes.at(n).level; }
std::optional<NodeId> HierarchicalTriangulation::parent(NodeId n) const { return m->nodes.at(n).parent; }
const std::vector<NodeId>& HierarchicalTriangulation::children(NodeId n) const { return m->nodes.at(n).children; }
const std::array<VertexId, 3>& HierarchicalTriangulation::corners(NodeId n) const { return m->nodes.at(n).corners; }
std::vector<NodeId> HierarchicalTriangulation::leaves() const { return m->live_leaves(); }
std::vector<NodeId> HierarchicalTriangulation::nodes_at_level(int level) const {
  std::vector<NodeId> out;
  for (NodeId n = 1; n < m->nodes.size(); ++n)
    if (m->nodes[n].alive && m->nodes[n].level == level) out.push_back(n);
  return out;
}
int HierarchicalTriangulation::depth() const {
  int d = 0;
  for (NodeId n = 1; n < m->nodes.size(); ++n)
    if (m->nodes[n].alive) d = std::max(d, m->nodes[n].level);
  return d;
}

bool HierarchicalTriangulation::is_valid(std::ostream* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why << msg << '\n';
    return false;
  };
  const Impl& s = *m;
  auto tri_area = [&](NodeId n) {
    auto t = s.triangle(n);
    return triangle_area(t[0], t[1], t[2]);
  };
  // Every subdivided node is tiled by its children
  for (NodeId n = 0; n < s.nodes.size(); ++n) {
    if (!s.nodes[n].alive) continue;
    if (n != 0 && sgn(tri_area(n)) <= 0) return fail("node " + std::to_string(n) + " has area <= 0");
    if (!s.nodes[n].cdt) continue;
    Rational sum = 0;
    for (NodeId c : s.nodes[n].children) {
      if (!s.nodes[c].alive || s.nodes[c].parent != n) return fail("bad child link at node " + std::to_string(n));
      for (VertexId v : s.nodes[c].corners)
        if (!s.in_node(n, s.pos(v))) return fail("child corner outside node " + std::to_string(n));
      sum += tri_area(c);
    }
    Rational expected = n == 0 ? s.area : tri_area(n);
    if (sum != expected) return fail("children of node " + std::to_string(n) + " do not tile it");
  }
  // The leaves tile the polygon; none has a vertex inside an edge
  std::vector<NodeId> leaves = s.live_leaves();
  Rational sum = 0;
  std::map<std::pair<VertexId, VertexId>, int> directed;
  for (NodeId l : leaves) {
    sum += tri_area(l);
    auto t = s.triangle(l);
    const auto& c = s.nodes[l].corners;
    for (std::size_t i = 0; i < 3; ++i) {
      ++directed[{c[i], c[(i + 1) % 3]}];
      for (VertexId v = 0; v < s.vertices.size(); ++v)
        if (on_open_segment(t[i], t[(i + 1) % 3], s.pos(v)))
          return fail("T-junction: vertex " + std::to_string(v) + " inside an edge of leaf " + std::to_string(l));
    }
  }
  if (sum != s.area) return fail("leaf areas do not sum to the polygon's area");
  // Every leaf edge is on the boundary or shared by exactly two leaves (oppositely oriented)
  auto on_boundary = [&](const Point_2& a, const Point_2& b) {
    std::size_t n = s.polygon_points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point_2& p = s.polygon_points[i];
      const Point_2& q = s.polygon_points[(i + 1) % n];
      if (on_closed_segment(p, q, a) && on_closed_segment(p, q, b)) return true;
    }
    return false;
  };
  for (const auto& [e, count] : directed) {
    if (count != 1) return fail("a directed leaf edge appears twice");
    bool twin = directed.count({e.second, e.first}) != 0;
    if (!twin && !on_boundary(s.pos(e.first), s.pos(e.second)))
      return fail("leaf edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " is unmatched");
  }
  // Every constraint is a union of leaf edges
  for (const MeshConstraint& k : s.constraints) {
    std::vector<std::pair<Rational, Rational>> spans;
    for (const auto& [e, count] : directed) {
      const Point_2& p = s.pos(e.first);
      const Point_2& q = s.pos(e.second);
      if (!on_closed_segment(k.a, k.b, p) || !on_closed_segment(k.a, k.b, q)) continue;
      Rational tp = param(k.a, k.b, p), tq = param(k.a, k.b, q);
      spans.push_back(tp < tq ? std::make_pair(tp, tq) : std::make_pair(tq, tp));
    }
    std::sort(spans.begin(), spans.end());
    Rational reach = 0;
    for (const auto& [lo, hi] : spans) {
      if (lo > reach) break;
      reach = std::max(reach, hi);
    }
    if (reach != 1) return fail("constraint " + str(k.a) + " - " + str(k.b) + " is not a union of leaf edges");
  }
  // The vertex index names each point once
  for (VertexId v = 0; v < s.vertices.size(); ++v)
    if (s.index.at(s.pos(v)) != v) return fail("vertex index inconsistent at " + std::to_string(v));
  return true;
}

} // namespace penumbra
