// The one CGAL translation unit of the mesh module: the hierarchy of constrained Delaunay
// triangulations (paper sec. 3.1). Compiling the CDT takes ~25 s; keep it in this file only.
#include "penumbra/mesh/hierarchical_triangulation.hpp"

#include "penumbra/exact/polygon_2.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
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
struct FInfo {
  std::int64_t child = -1; ///< the node of this face, -1 for a face outside the polygon
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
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
    std::array<HEdgeId, 3> edges{}; ///< edge k runs from corner k to corner k + 1
    bool alive = true;
    std::vector<NodeId> children; ///< by increasing id
    std::size_t subdivided = 0;   ///< children that are not leaves
    std::unique_ptr<CDT> cdt;     ///< set once the node is subdivided
  };
  /// What to insert in one node.
  struct Work {
    std::vector<Point_2> points;
    std::vector<std::pair<Point_2, Point_2>> segments;
  };

  std::vector<MeshVertex> vertices;
  std::map<Point_2, VertexId, LessXY> index;
  std::vector<VertexId> polygon;
  std::vector<Point_2> polygon_points;
  std::vector<HEdgeId> polygon_edges; ///< the root's edges: polygon[i] to polygon[i + 1]
  Rational area;
  std::vector<MeshConstraint> constraints;
  std::vector<Node> nodes; // nodes[0] is the root
  std::vector<HEdge> hedges;
  std::map<std::pair<VertexId, VertexId>, HEdgeId> hedge_index;
  /// unsplit_top: may be recycled once unused; kept: split or a sub-HEdge (records a split point);
  /// free: recycled, awaiting reuse.
  enum class HEdgeState : std::uint8_t { unsplit_top, kept, free };
  std::vector<HEdgeState> hedge_state;
  std::vector<HEdgeId> free_hedges;
  std::vector<HEdgeId> newly_split; ///< HEdges split since the last anchoring round
  std::vector<std::uint64_t> mark;  ///< per node: the apply() that last saw it as a face
  std::uint64_t epoch = 0;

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

  bool all_children_leaves(NodeId n) const { return nodes[n].subdivided == 0; }

  /// Placement rule for anchoring a leaf: refine its parent if that has only leaf children, else
  /// subdivide the leaf.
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

  // HEdges --------------------------------------------------------------------------------------

  HEdgeId hedge_for(VertexId u, VertexId w) {
    std::pair<VertexId, VertexId> key = std::minmax(u, w);
    auto it = hedge_index.find(key);
    if (it != hedge_index.end()) return it->second;
    HEdgeId id;
    if (!free_hedges.empty()) {
      id = free_hedges.back();
      free_hedges.pop_back();
      hedges[id] = {key.first, key.second, {}, {}};
      hedge_state[id] = HEdgeState::unsplit_top;
    } else {
      id = static_cast<HEdgeId>(hedges.size());
      hedges.push_back({key.first, key.second, {}, {}});
      hedge_state.push_back(HEdgeState::unsplit_top);
    }
    hedge_index.emplace(key, id);
    return id;
  }

  /// Recycle e if nothing refers to it: no user, not split, not a sub-HEdge. (A segment that is
  /// an edge again later gets a new HEdge, which holds the same: nothing lies inside it.)
  void release_if_unused(HEdgeId e) {
    if (!hedges[e].users.empty() || hedge_state[e] != HEdgeState::unsplit_top) return;
    hedge_index.erase({hedges[e].a, hedges[e].b});
    hedges[e] = {};
    hedge_state[e] = HEdgeState::free;
    free_hedges.push_back(e);
  }

  /// Record that segment uw, a node edge on the line of HEdge x and inside it, exists: the sub-HEdge
  /// tree under x is split at u and w where they are inside the HEdge it reaches.
  //
  //   x: a ------------------ b      piece u-w inside x      x: a ---- u ------ w ---- b
  //      (unsplit)                   ----------------->         sub: au, uw, wb
  //
  // Partitions nest (the leaves were conforming before, and both sides of a segment receive the
  // same points), so a piece straddling a split point is a broken invariant.
  void add_piece(HEdgeId x, VertexId u, VertexId w) {
    const Point_2 a = pos(hedges[x].a), b = pos(hedges[x].b);
    Rational tu = param(a, b, pos(u)), tw = param(a, b, pos(w));
    if (tw < tu) {
      std::swap(tu, tw);
      std::swap(u, w);
    }
    if (sgn(tu) == 0 && tw == 1) return;
    if (hedges[x].sub.empty()) {
      std::vector<VertexId> ends{hedges[x].a};
      if (sgn(tu) > 0) ends.push_back(u);
      if (tw < 1) ends.push_back(w);
      ends.push_back(hedges[x].b);
      std::vector<HEdgeId> sub;
      for (std::size_t i = 0; i + 1 < ends.size(); ++i) sub.push_back(hedge_for(ends[i], ends[i + 1]));
      for (HEdgeId e : sub) hedge_state[e] = HEdgeState::kept;
      hedge_state[x] = HEdgeState::kept;
      hedges[x].sub = std::move(sub);
      newly_split.push_back(x);
      return;
    }
    std::vector<HEdgeId> sub = hedges[x].sub;
    for (HEdgeId s : sub) {
      Rational s0 = param(a, b, pos(hedges[s].a)), s1 = param(a, b, pos(hedges[s].b));
      if (s1 < s0) std::swap(s0, s1);
      if (s0 <= tu && tw <= s1) return add_piece(s, u, w);
      if (tu < s1 && s0 < tw)
        throw std::logic_error("mesh: a node edge straddles a split point of its HEdge (partitions do not nest)");
    }
    throw std::logic_error("mesh: a node edge is not inside its parent's HEdge");
  }

  /// The ends of the sub-HEdges under e, strictly inside e, in order from e.a to e.b.
  void collect_split_points(HEdgeId e, std::vector<VertexId>& out) const {
    std::vector<HEdgeId> stack{e};
    std::set<VertexId> inner;
    while (!stack.empty()) {
      const HEdge& h = hedges[stack.back()];
      stack.pop_back();
      for (HEdgeId s : h.sub) {
        inner.insert(hedges[s].a);
        inner.insert(hedges[s].b);
        stack.push_back(s);
      }
    }
    inner.erase(hedges[e].a);
    inner.erase(hedges[e].b);
    const Point_2& a = pos(hedges[e].a);
    const Point_2& b = pos(hedges[e].b);
    std::vector<std::pair<Rational, VertexId>> along;
    for (VertexId v : inner) along.emplace_back(param(a, b, pos(v)), v);
    std::sort(along.begin(), along.end());
    for (const auto& [t, v] : along) out.push_back(v);
  }

  /// Make c a user of its three edges' HEdges, and split its parent's HEdges where c's edges lie
  /// on them.
  void register_edges(NodeId c) {
    NodeId parent = *nodes[c].parent;
    for (std::size_t k = 0; k < 3; ++k) {
      VertexId u = nodes[c].corners[k], w = nodes[c].corners[(k + 1) % 3];
      HEdgeId e = hedge_for(u, w);
      nodes[c].edges[k] = e;
      hedges[e].users.push_back(c);
      // On the parent's boundary?
      std::size_t count = parent == 0 ? polygon.size() : 3;
      for (std::size_t j = 0; j < count; ++j) {
        HEdgeId pe = parent == 0 ? polygon_edges[j] : nodes[parent].edges[j];
        const Point_2& p0 = pos(hedges[pe].a);
        const Point_2& p1 = pos(hedges[pe].b);
        if (on_closed_segment(p0, p1, pos(u)) && on_closed_segment(p0, p1, pos(w))) {
          add_piece(pe, u, w);
          break;
        }
      }
    }
  }

  void kill(NodeId c) {
    for (NodeId g : nodes[c].children) kill(g);
    nodes[c].alive = false;
    if (nodes[c].cdt) --nodes[*nodes[c].parent].subdivided;
    for (HEdgeId e : nodes[c].edges) {
      auto& users = hedges[e].users;
      users.erase(std::remove(users.begin(), users.end(), c), users.end());
      release_if_unused(e);
    }
  }

  // Insertion -----------------------------------------------------------------------------------

  // Insert points and constraints in node n's CDT, then rebuild n's children from its faces: a
  // face already a child keeps its node, a new face becomes a new leaf, a child no longer a face dies.
  //
  //   before: n a leaf (or with leaf children)   after: n's CDT holds p; each face a leaf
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
      if (n != 0) ++nodes[*nodes[n].parent].subdivided;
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
    if (!work.segments.empty()) {
      for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
        if (v->info().id >= 0) continue;
        Point_2 p = from_cgal(v->point());
        v->info().id = vertex_for(p, prov);
      }
    }

    // Faces still a child keep their node (CGAL leaves untouched faces, and their info, alone);
    // the others are new. Key: corners rotated so the smallest id comes first.
    ++epoch;
    mark.resize(nodes.size(), 0);
    std::vector<std::pair<std::array<VertexId, 3>, CDT::Face_handle>> fresh;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      std::array<VertexId, 3> c;
      for (int i = 0; i < 3; ++i) c[static_cast<std::size_t>(i)] = static_cast<VertexId>(f->vertex(i)->info().id);
      std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
      std::int64_t id = f->info().child;
      if (id >= 0) {
        const Node& old = nodes[static_cast<std::size_t>(id)];
        if (old.alive && old.parent == n && old.corners == c) {
          mark[static_cast<std::size_t>(id)] = epoch;
          continue;
        }
      }
      f->info().child = -1;
      // The root keeps only faces inside the polygon
      if (n == 0) {
        Rational cx = (pos(c[0]).x + pos(c[1]).x + pos(c[2]).x) / 3;
        Rational cy = (pos(c[0]).y + pos(c[1]).y + pos(c[2]).y) / 3;
        if (bounded_side(polygon_points, Point_2{cx, cy}) != BoundedSide::inside) continue;
      }
      fresh.emplace_back(c, f);
    }
    std::sort(fresh.begin(), fresh.end(), [](const auto& x, const auto& y) { return x.first < y.first; });

    // Keep, kill, create (new ids are larger, so children stay by increasing id)
    std::vector<NodeId> children;
    for (NodeId c : nodes[n].children) {
      if (mark[c] == epoch)
        children.push_back(c);
      else
        kill(c);
    }
    for (const auto& [c, f] : fresh) {
      NodeId id = static_cast<NodeId>(nodes.size());
      Node child;
      child.parent = n;
      child.level = nodes[n].level + 1;
      child.corners = c;
      nodes.push_back(std::move(child));
      register_edges(id);
      f->info().child = id;
      children.push_back(id);
    }
    nodes[n].children = std::move(children);
  }

  /// The children of n whose closed triangle holds p, where p is not a vertex of n's CDT.
  std::vector<NodeId> children_holding(NodeId n, const Point_2& p) const {
    CDT::Locate_type lt;
    int li = 0;
    CDT::Face_handle f = nodes[n].cdt->locate(to_cgal(p), lt, li);
    std::vector<NodeId> out;
    auto add = [&](CDT::Face_handle g) {
      if (!nodes[n].cdt->is_infinite(g) && g->info().child >= 0) out.push_back(static_cast<NodeId>(g->info().child));
    };
    if (lt == CDT::FACE) add(f);
    if (lt == CDT::EDGE) {
      add(f);
      add(f->neighbor(li));
    }
    return out;
  }

  void leaves_holding(NodeId n, const Point_2& p, std::vector<NodeId>& out) const {
    if (is_leaf(n)) {
      out.push_back(n);
      return;
    }
    CDT::Locate_type lt;
    int li = 0;
    CDT::Face_handle f = nodes[n].cdt->locate(to_cgal(p), lt, li);
    if (lt == CDT::VERTEX) {
      // p is a corner of every child around it
      CDT::Face_circulator fc = nodes[n].cdt->incident_faces(f->vertex(li)), done = fc;
      do {
        if (!nodes[n].cdt->is_infinite(fc) && fc->info().child >= 0)
          leaves_holding(static_cast<NodeId>(fc->info().child), p, out);
      } while (++fc != done);
      return;
    }
    for (NodeId c : children_holding(n, p)) leaves_holding(c, p, out);
  }

  /// Placement rule (see the header): insert into n's CDT if n is a leaf or has only leaf children,
  /// else pass each point and each clipped piece of segment to the children holding it.
  /// A piece that is a whole edge of a leaf does not subdivide it: that edge is constrained in the
  /// leaf's parent if the parent has only leaf children (it may be refined later), and needs nothing
  /// otherwise (it stays a leaf edge while the parent has a subdivided child, and a subdivided leaf
  /// constrains its boundary).
  void distribute(NodeId n, const Work& work, const Provenance& prov) {
    if (is_leaf(n) || all_children_leaves(n)) {
      if (is_leaf(n)) {
        Work needed, edges;
        needed.points = work.points;
        std::array<Point_2, 3> t = triangle(n);
        for (const auto& s : work.segments) (is_edge_of(t, s) ? edges : needed).segments.push_back(s);
        // A whole edge must be constrained in a parent that may be refined later
        NodeId parent = *nodes[n].parent;
        if (!edges.segments.empty() && all_children_leaves(parent)) apply(parent, edges, prov);
        if (needed.points.empty() && needed.segments.empty()) return;
        apply(n, needed, prov);
      } else {
        apply(n, work, prov);
      }
      return;
    }
    std::map<NodeId, Work> parts;
    for (const Point_2& p : work.points)
      for (NodeId c : children_holding(n, p)) parts[c].points.push_back(p);
    for (const auto& [a, b] : work.segments) {
      for (NodeId c : nodes[n].children) {
        std::array<Point_2, 3> t = triangle(c);
        if (!boxes_meet(a, b, t)) continue;
        if (auto piece = clip(a, b, t)) parts[c].segments.push_back(*piece);
      }
    }
    for (const auto& [c, w] : parts) distribute(c, w, prov);
  }

  static bool is_edge_of(const std::array<Point_2, 3>& t, const std::pair<Point_2, Point_2>& s) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Point_2& e0 = t[i];
      const Point_2& e1 = t[(i + 1) % 3];
      if ((s.first == e0 && s.second == e1) || (s.first == e1 && s.second == e0)) return true;
    }
    return false;
  }

  static bool boxes_meet(const Point_2& a, const Point_2& b, const std::array<Point_2, 3>& t) {
    auto lo_hi = [](const Rational& x, const Rational& y, const Rational& z, const Rational& lo, const Rational& hi) {
      return !(std::max({x, y, z}) < lo || std::min({x, y, z}) > hi);
    };
    return lo_hi(t[0].x, t[1].x, t[2].x, std::min(a.x, b.x), std::max(a.x, b.x)) &&
           lo_hi(t[0].y, t[1].y, t[2].y, std::min(a.y, b.y), std::max(a.y, b.y));
  }

  // Anchoring (paper Fig. 4): a leaf using a split HEdge gets the split points (by the placement
  // rule), until no leaf edge is split. Only insertions split HEdges, and anchoring inserts only
  // existing points on existing edges, so this ends.
  // Cost: proportional to the leaves along the split HEdges, per round.
  void anchor(const Provenance& prov) {
    while (!newly_split.empty()) {
      std::vector<HEdgeId> split;
      split.swap(newly_split);
      std::sort(split.begin(), split.end());
      split.erase(std::unique(split.begin(), split.end()), split.end());
      std::map<NodeId, Work> groups;
      for (HEdgeId e : split) {
        std::vector<VertexId> points;
        collect_split_points(e, points);
        for (NodeId u : hedges[e].users) {
          if (!nodes[u].alive || !is_leaf(u)) continue;
          for (VertexId v : points) groups[target_for_leaf(u)].points.push_back(pos(v));
        }
      }
      for (const auto& [n, work] : groups) apply(n, work, prov);
    }
  }

  void check_live(NodeId at) const {
    if (at >= nodes.size() || !nodes[at].alive)
      throw std::invalid_argument("mesh insertion: node " + std::to_string(at) + " is not a live node");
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

  void insert_segment(const Point_2& a, const Point_2& b, const Provenance& prov, NodeId at) {
    VertexId first_new = static_cast<VertexId>(vertices.size());
    constraints.push_back({a, b, prov});
    distribute(at, Work{{}, {{a, b}}}, prov);
    anchor(prov);
    tag_segment(a, b, first_new);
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
  for (std::size_t i = 0; i < pts.size(); ++i) {
    HEdgeId e = m->hedge_for(m->polygon[i], m->polygon[(i + 1) % pts.size()]);
    m->hedges[e].users.push_back(0);
    m->polygon_edges.push_back(e);
  }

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
  m->newly_split.clear();
}

HierarchicalTriangulation::~HierarchicalTriangulation() = default;
HierarchicalTriangulation::HierarchicalTriangulation(HierarchicalTriangulation&&) noexcept = default;
HierarchicalTriangulation& HierarchicalTriangulation::operator=(HierarchicalTriangulation&&) noexcept = default;

VertexId HierarchicalTriangulation::insert_point(const Point_2& p, Provenance provenance) {
  return insert_point(p, std::move(provenance), root());
}

VertexId HierarchicalTriangulation::insert_point(const Point_2& p_in, Provenance provenance, NodeId at) {
  Point_2 p = canonical(p_in);
  m->check_live(at);
  if (!m->in_node(at, p)) {
    if (at == 0) throw std::invalid_argument("mesh insert_point: point " + str(p) + " is outside the polygon");
    throw std::invalid_argument("mesh insert_point: point " + str(p) + " is not in node " + std::to_string(at));
  }
  // An existing vertex in at's closed triangle is already at every level below at that holds it
  if (auto v = find_vertex(p)) return *v;
  VertexId v = m->vertex_for(p, provenance);
  m->distribute(at, Impl::Work{{p}, {}}, provenance);
  m->anchor(provenance);
  m->tag_point(v);
  return v;
}

void HierarchicalTriangulation::insert_segment(const Point_2& a, const Point_2& b, Provenance provenance) {
  insert_segment(a, b, std::move(provenance), root());
}

void HierarchicalTriangulation::insert_segment(const Point_2& a_in, const Point_2& b_in, Provenance provenance,
                                               NodeId at) {
  Point_2 a = canonical(a_in), b = canonical(b_in);
  if (a == b) throw std::invalid_argument("mesh insert_segment: degenerate segment at " + str(a));
  m->check_live(at);
  if (at == 0)
    m->check_segment_in_polygon(a, b);
  else if (!m->in_node(at, a) || !m->in_node(at, b))
    throw std::invalid_argument("mesh insert_segment: segment " + str(a) + " - " + str(b) + " is not in node " +
                                std::to_string(at));
  m->insert_segment(a, b, provenance, at);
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
std::vector<NodeId> HierarchicalTriangulation::locate(const Point_2& p_in) const {
  Point_2 p = canonical(p_in);
  std::vector<NodeId> out;
  if (bounded_side(m->polygon_points, p) == BoundedSide::outside) return out;
  m->leaves_holding(0, p, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t HierarchicalTriangulation::hedge_count() const { return m->hedges.size() - m->free_hedges.size(); }
const HEdge& HierarchicalTriangulation::hedge(HEdgeId e) const { return m->hedges.at(e); }
HEdgeId HierarchicalTriangulation::edge(NodeId n, std::size_t k) const { return m->nodes.at(n).edges.at(k); }
std::optional<HEdgeId> HierarchicalTriangulation::find_hedge(VertexId u, VertexId w) const {
  auto it = m->hedge_index.find(std::minmax(u, w));
  if (it == m->hedge_index.end()) return std::nullopt;
  return it->second;
}
std::vector<VertexId> HierarchicalTriangulation::split_points(HEdgeId e) const {
  std::vector<VertexId> out;
  m->collect_split_points(e, out);
  return out;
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
  // Every vertex is a corner of a leaf
  std::vector<bool> cornered(s.vertices.size(), false);
  for (NodeId l : leaves)
    for (VertexId v : s.nodes[l].corners) cornered[v] = true;
  for (VertexId v = 0; v < s.vertices.size(); ++v)
    if (!cornered[v]) return fail("vertex " + std::to_string(v) + " is a corner of no leaf");
  // HEdges: node edges name their HEdge, users are live, subs tile their HEdge, leaf edges unsplit
  for (NodeId n = 1; n < s.nodes.size(); ++n) {
    if (!s.nodes[n].alive) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const HEdge& e = s.hedges[s.nodes[n].edges[k]];
      std::pair<VertexId, VertexId> ends = std::minmax(s.nodes[n].corners[k], s.nodes[n].corners[(k + 1) % 3]);
      if (e.a != ends.first || e.b != ends.second) return fail("node " + std::to_string(n) + " has a wrong HEdge");
      if (std::find(e.users.begin(), e.users.end(), n) == e.users.end())
        return fail("node " + std::to_string(n) + " is not a user of its HEdge");
      if (s.is_leaf(n) && !e.sub.empty()) return fail("leaf " + std::to_string(n) + " has a split HEdge");
    }
  }
  for (HEdgeId id = 0; id < s.hedges.size(); ++id) {
    if (s.hedge_state[id] == Impl::HEdgeState::free) continue;
    const HEdge& e = s.hedges[id];
    auto found = s.hedge_index.find({e.a, e.b});
    if (found == s.hedge_index.end() || found->second != id)
      return fail("HEdge " + std::to_string(id) + " is not indexed by its ends");
    for (NodeId u : e.users)
      if (!s.nodes[u].alive) return fail("HEdge " + std::to_string(id) + " has a dead user");
    if (e.sub.empty()) continue;
    const Point_2& a = s.pos(e.a);
    const Point_2& b = s.pos(e.b);
    Rational reach = 0;
    for (HEdgeId sid : e.sub) {
      const HEdge& x = s.hedges[sid];
      if (!on_closed_segment(a, b, s.pos(x.a)) || !on_closed_segment(a, b, s.pos(x.b)))
        return fail("a sub-HEdge of HEdge " + std::to_string(id) + " is off its segment");
      Rational t0 = param(a, b, s.pos(x.a)), t1 = param(a, b, s.pos(x.b));
      if (t1 < t0) std::swap(t0, t1);
      if (t0 != reach || t1 <= t0) return fail("the sub-HEdges of HEdge " + std::to_string(id) + " do not tile it");
      reach = t1;
    }
    if (reach != 1) return fail("the sub-HEdges of HEdge " + std::to_string(id) + " do not reach its end");
  }
  // The vertex index names each point once
  for (VertexId v = 0; v < s.vertices.size(); ++v)
    if (s.index.at(s.pos(v)) != v) return fail("vertex index inconsistent at " + std::to_string(v));
  return true;
}

} // namespace penumbra
