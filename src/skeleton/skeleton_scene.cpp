#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/skeleton/internal/face_location.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

namespace penumbra {

namespace {

double round_down(const Rational& q) { return std::nextafter(to_real(q), -std::numeric_limits<double>::infinity()); }
double round_up(const Rational& q) { return std::nextafter(to_real(q), std::numeric_limits<double>::infinity()); }

/// Union-find over the faces at one vertex.
int find_root(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i)
    i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

} // namespace

/// A BVH over face boxes, queried with lines (slab test on inflated boxes).
struct SkeletonScene::Bvh {
  struct Node {
    LineBox box;
    int first = 0, count = 0, left = -1, right = -1;
  };
  std::vector<LineBox> boxes;
  std::vector<int> order;
  std::vector<Node> nodes;
  double margin = 0;

  static void expand(LineBox& a, const LineBox& b) {
    for (std::size_t k = 0; k < 3; ++k) {
      a.lo[k] = std::min(a.lo[k], b.lo[k]);
      a.hi[k] = std::max(a.hi[k], b.hi[k]);
    }
  }

  int build(int first, int count) {
    Node n;
    n.box = boxes[static_cast<std::size_t>(order[static_cast<std::size_t>(first)])];
    for (int i = first + 1; i < first + count; ++i)
      expand(n.box, boxes[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    int index = static_cast<int>(nodes.size());
    nodes.push_back(n);
    if (count <= 4) {
      nodes[static_cast<std::size_t>(index)].first = first;
      nodes[static_cast<std::size_t>(index)].count = count;
      return index;
    }
    // Split at the median of box centres along the longest axis
    std::size_t axis = 0;
    for (std::size_t k = 1; k < 3; ++k)
      if (n.box.hi[k] - n.box.lo[k] > n.box.hi[axis] - n.box.lo[axis]) axis = k;
    auto begin = order.begin() + first, mid = begin + count / 2, end = begin + count;
    std::nth_element(begin, mid, end, [&](int a, int b) {
      const LineBox &x = boxes[static_cast<std::size_t>(a)], &y = boxes[static_cast<std::size_t>(b)];
      double cx = x.lo[axis] + x.hi[axis], cy = y.lo[axis] + y.hi[axis];
      return cx < cy || (cx == cy && a < b);
    });
    int left = build(first, count / 2);
    int right = build(first + count / 2, count - count / 2);
    nodes[static_cast<std::size_t>(index)].left = left;
    nodes[static_cast<std::size_t>(index)].right = right;
    return index;
  }

  /// Whether the line p + t d (any real t) meets the box inflated by the margin.
  bool meets(const LineBox& b, const std::array<double, 3>& p, const std::array<double, 3>& d) const {
    double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < 3; ++k) {
      double lo = b.lo[k] - margin, hi = b.hi[k] + margin;
      if (d[k] == 0) {
        if (p[k] < lo || p[k] > hi) return false;
        continue;
      }
      double a = (lo - p[k]) / d[k], c = (hi - p[k]) / d[k];
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
      if (t0 > t1) return false;
    }
    return true;
  }
};

SkeletonScene::SkeletonScene(const Scene& scene, const Adjacency& adjacency)
    : m_scene(&scene), m_bvh(std::make_unique<Bvh>()) {
  m_vertices.resize(scene.vertices.size());
  std::vector<std::vector<int>> edge_objects = build_edges_and_faces(adjacency);
  find_closed();
  find_hollow();
  renumber_edges(edge_objects);
  link_vertices();
  build_fans();
  cache_planes();
  find_touching();
  build_bvh();
  rank_faces();
}

/// face_rank: the faces ordered by their sorted vertex points, then their normals.
void SkeletonScene::rank_faces() {
  std::vector<std::vector<Point_3>> keys;
  for (const SkeletonFace& face : m_faces) {
    std::vector<Point_3> key;
    for (int v : face.vertices) key.push_back(point(v));
    std::sort(key.begin(), key.end(), LessXYZ{});
    key.push_back(Point_3{face.normal.x, face.normal.y, face.normal.z});
    keys.push_back(std::move(key));
  }
  std::vector<int> order(m_faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const std::vector<Point_3>&x = keys[static_cast<std::size_t>(a)], &y = keys[static_cast<std::size_t>(b)];
    if (std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), LessXYZ{})) return true;
    if (std::lexicographical_compare(y.begin(), y.end(), x.begin(), x.end(), LessXYZ{})) return false;
    return a < b; // the same points and normal: a duplicate face, which loading drops
  });
  m_face_rank.assign(m_faces.size(), 0);
  for (std::size_t r = 0; r < order.size(); ++r) m_face_rank[static_cast<std::size_t>(order[r])] = static_cast<int>(r);
}

int SkeletonScene::first_face(const std::vector<int>& fs) const {
  int best = -1;
  for (int f : fs)
    if (best < 0 || face_rank(f) < face_rank(best)) best = f;
  return best;
}

/// Edges merged from the adjacency's (the same end points across objects) and faces with their
/// planes and sides' edges (an edge the adjacency did not list is added: robustness). Returns
/// each edge's objects, for renumber_edges.
std::vector<std::vector<int>> SkeletonScene::build_edges_and_faces(const Adjacency& adjacency) {
  const Scene& scene = *m_scene;
  const std::size_t nf = scene.polygons.size();
  std::map<std::pair<int, int>, int> edge_index;
  std::vector<std::vector<int>> edge_objects;
  for (const SceneEdge& se : adjacency.edges()) {
    auto key = std::make_pair(std::min(se.v0, se.v1), std::max(se.v0, se.v1));
    auto [it, inserted] = edge_index.emplace(key, static_cast<int>(m_edges.size()));
    if (inserted) {
      m_edges.push_back({key.first, key.second, {}, false});
      edge_objects.emplace_back();
    }
    SkeletonEdge& e = m_edges[static_cast<std::size_t>(it->second)];
    e.faces.insert(e.faces.end(), se.polygons.begin(), se.polygons.end());
    edge_objects[static_cast<std::size_t>(it->second)].push_back(se.object);
  }
  // Faces: planes and their sides' edges (an edge adjacency did not list is added: robustness)
  for (std::size_t f = 0; f < nf; ++f) {
    const Polygon& poly = scene.polygons[f];
    SkeletonFace face;
    face.vertices = poly.vertices;
    face.normal = poly.normal;
    face.origin = scene.vertices[static_cast<std::size_t>(poly.vertices[0])];
    face.axis = dominant_axis(poly.normal);
    std::size_t n = poly.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      int a = poly.vertices[i], b = poly.vertices[(i + 1) % n];
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto [it, inserted] = edge_index.emplace(key, static_cast<int>(m_edges.size()));
      if (inserted) {
        m_edges.push_back({key.first, key.second, {static_cast<int>(f)}, false});
        edge_objects.push_back({poly.object});
      }
      face.edges.push_back(it->second);
    }
    m_faces.push_back(std::move(face));
  }
  return edge_objects;
}

/// Edges renumbered in (v0, v1) order, so that indices do not depend on the adjacency's order;
/// their faces sorted, and `touching` where the edge joins several objects.
void SkeletonScene::renumber_edges(std::vector<std::vector<int>>& edge_objects) {
  std::vector<int> renumber(m_edges.size());
  {
    std::vector<int> perm(m_edges.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::sort(perm.begin(), perm.end(), [&](int a, int b) {
      const SkeletonEdge &x = m_edges[static_cast<std::size_t>(a)], &y = m_edges[static_cast<std::size_t>(b)];
      return std::tie(x.v0, x.v1) < std::tie(y.v0, y.v1);
    });
    std::vector<SkeletonEdge> sorted;
    for (std::size_t i = 0; i < perm.size(); ++i) {
      renumber[static_cast<std::size_t>(perm[i])] = static_cast<int>(i);
      SkeletonEdge e = m_edges[static_cast<std::size_t>(perm[i])];
      std::sort(e.faces.begin(), e.faces.end());
      e.faces.erase(std::unique(e.faces.begin(), e.faces.end()), e.faces.end());
      std::vector<int>& objs = edge_objects[static_cast<std::size_t>(perm[i])];
      std::sort(objs.begin(), objs.end());
      e.touching = std::unique(objs.begin(), objs.end()) - objs.begin() > 1;
      sorted.push_back(std::move(e));
    }
    m_edges = std::move(sorted);
    for (SkeletonFace& face : m_faces)
      for (int& e : face.edges) e = renumber[static_cast<std::size_t>(e)];
  }
}

/// Each vertex's edges and faces.
void SkeletonScene::link_vertices() {
  const std::size_t nf = m_faces.size();
  for (std::size_t e = 0; e < m_edges.size(); ++e) {
    m_vertices[static_cast<std::size_t>(m_edges[e].v0)].edges.push_back(static_cast<int>(e));
    m_vertices[static_cast<std::size_t>(m_edges[e].v1)].edges.push_back(static_cast<int>(e));
  }
  for (std::size_t f = 0; f < nf; ++f)
    for (int v : m_faces[f].vertices) m_vertices[static_cast<std::size_t>(v)].faces.push_back(static_cast<int>(f));

}

// Fans: faces at a vertex joined through the edges at that vertex that have exactly two faces.
// At an edge of more faces (objects touching along it, their edges merged), an object's two faces
// there are joined: each object's sheet stays closed, and a line through the vertex can cross it
// (a chair's back standing on its seat, sharing the seat's front edge).

std::vector<int> SkeletonScene::same_object_faces(int e, int f) const {
  const Scene& scene = *m_scene;
  std::vector<int> out;
  for (int g : m_edges[static_cast<std::size_t>(e)].faces)
    if (scene.polygons[static_cast<std::size_t>(g)].object == scene.polygons[static_cast<std::size_t>(f)].object)
      out.push_back(g);
  return out;
}

std::vector<std::pair<int, int>> SkeletonScene::sheet_pairs(int e) const {
  const std::vector<int>& fs = m_edges[static_cast<std::size_t>(e)].faces;
  std::vector<std::pair<int, int>> out;
  if (fs.size() == 2) {
    out.emplace_back(fs[0], fs[1]);
  } else if (fs.size() > 2) {
    for (int f : fs) {
      std::vector<int> mine = same_object_faces(e, f);
      if (mine.size() == 2 && mine[0] == f) out.emplace_back(mine[0], mine[1]);
    }
  }
  return out;
}

bool SkeletonScene::closes_at(int e, int f) const {
  const std::vector<int>& fs = m_edges[static_cast<std::size_t>(e)].faces;
  return fs.size() == 2 || (fs.size() > 2 && same_object_faces(e, f).size() == 2);
}

void SkeletonScene::build_fans() {
  for (std::size_t v = 0; v < m_vertices.size(); ++v) build_fans_at(static_cast<int>(v));
}

/// The fans of vertex v: its faces grouped by the sheets joining them, each fan closed iff each
/// face's two sides at v close there.
void SkeletonScene::build_fans_at(int v) {
  const Scene& scene = *m_scene;
  SkeletonVertex& sv = m_vertices[static_cast<std::size_t>(v)];
  std::sort(sv.faces.begin(), sv.faces.end());
  sv.faces.erase(std::unique(sv.faces.begin(), sv.faces.end()), sv.faces.end());
  sv.faces_total = static_cast<int>(sv.faces.size());
  std::vector<int> objects;
  for (int f : sv.faces) objects.push_back(scene.polygons[static_cast<std::size_t>(f)].object);
  std::sort(objects.begin(), objects.end());
  sv.touching = std::unique(objects.begin(), objects.end()) - objects.begin() > 1;
  std::size_t k = sv.faces.size();
  std::vector<int> parent(k);
  std::iota(parent.begin(), parent.end(), 0);
  auto local = [&](int f) {
    return static_cast<int>(std::lower_bound(sv.faces.begin(), sv.faces.end(), f) - sv.faces.begin());
  };
  for (int e : sv.edges)
    for (const auto& [f, g] : sheet_pairs(e)) {
      int a = find_root(parent, local(f)), b = find_root(parent, local(g));
      if (a != b) parent[static_cast<std::size_t>(a)] = b;
    }
  std::map<int, VertexFan> fans;
  for (std::size_t i = 0; i < k; ++i) fans[find_root(parent, static_cast<int>(i))].faces.push_back(sv.faces[i]);
  const Point_3& p = scene.vertices[static_cast<std::size_t>(v)];
  for (auto& [root, fan] : fans) {
    fan.closed = true;
    std::vector<int> fan_edges;
    for (int f : fan.faces) {
      const SkeletonFace& face = m_faces[static_cast<std::size_t>(f)];
      std::size_t n = face.vertices.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (face.vertices[i] != v) continue;
        int before = face.edges[(i + n - 1) % n], after = face.edges[i];
        for (int e : {before, after}) {
          if (!closes_at(e, f)) fan.closed = false;
          fan_edges.push_back(e);
        }
      }
    }
    std::sort(fan_edges.begin(), fan_edges.end());
    fan_edges.erase(std::unique(fan_edges.begin(), fan_edges.end()), fan_edges.end());
    for (int e : fan_edges) {
      const SkeletonEdge& edge = m_edges[static_cast<std::size_t>(e)];
      int other = edge.v0 == v ? edge.v1 : edge.v0;
      fan.edge_directions.push_back(scene.vertices[static_cast<std::size_t>(other)] - p);
    }
    if (fan.closed) classify_closed_fan(fan);
    sv.fans.push_back(std::move(fan));
  }
}

/// A closed sheet is flat, a convex cone (each face keeps every edge direction on one side), or
/// neither.
void SkeletonScene::classify_closed_fan(VertexFan& fan) const {
  bool flat = true, convex = true;
  for (int f : fan.faces) {
    const Vector_3& nrm = m_faces[static_cast<std::size_t>(f)].normal;
    int side = 0;
    for (const Vector_3& u : fan.edge_directions) {
      int s = sgn(dot(nrm, u));
      if (s == 0) continue;
      flat = false;
      if (side == 0)
        side = s;
      else if (side != s)
        convex = false;
    }
    fan.inner_side.push_back(side);
  }
  fan.flat = flat;
  fan.convex = !flat && convex;
  if (!fan.convex) fan.inner_side.clear();
}

/// The double and interval copies of points and planes, and the vertices in each face's plane.
void SkeletonScene::cache_planes() {
  const Scene& scene = *m_scene;
  const std::size_t nv = scene.vertices.size(), nf = scene.polygons.size();
  // Vertices in each face's plane (coplanar configurations: a light in the ceiling)
  for (const Point_3& p : scene.vertices) {
    m_point_d.push_back(internal::to_double3(p));
    m_point_iv.push_back(to_interval(p));
  }
  for (const SkeletonFace& face : m_faces) {
    m_normal_d.push_back(internal::to_double3(face.normal));
    m_origin_d.push_back(internal::to_double3(face.origin));
    m_normal_iv.push_back(to_interval(face.normal));
    m_origin_iv.push_back(to_interval(face.origin));
  }
  m_in_plane.resize(nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t v = 0; v < nv; ++v)
      if (sgn(dot(m_faces[f].normal, scene.vertices[v] - m_faces[f].origin)) == 0)
        m_in_plane[f].push_back(static_cast<int>(v));

}

/// Vertices and edges touching another object's face.
void SkeletonScene::find_touching() {
  const Scene& scene = *m_scene;
  const std::size_t nf = scene.polygons.size();
  // Contacts with another object's face: a vertex or an edge lying on it (a block's corner or
  // bottom edge on a floor) touches it, though no edge is shared (DESIGN.md sec. 4: touching)
  for (std::size_t f = 0; f < nf; ++f) {
    int object = scene.polygons[f].object;
    auto foreign = [&](const std::vector<int>& faces) {
      return std::none_of(faces.begin(), faces.end(),
                          [&](int g) { return scene.polygons[static_cast<std::size_t>(g)].object == object; });
    };
    const std::vector<int>& in_plane = m_in_plane[f];
    for (int v : in_plane) {
      SkeletonVertex& sv = m_vertices[static_cast<std::size_t>(v)];
      if (sv.touching || sv.faces.empty() || !foreign(sv.faces)) continue;
      if (internal::locate_in_face(*this, m_faces[f], scene.vertices[static_cast<std::size_t>(v)]).kind !=
          internal::Location::Kind::outside)
        sv.touching = true;
    }
    for (SkeletonEdge& e : m_edges) {
      if (e.touching || !foreign(e.faces)) continue;
      if (!std::binary_search(in_plane.begin(), in_plane.end(), e.v0) ||
          !std::binary_search(in_plane.begin(), in_plane.end(), e.v1))
        continue;
      const Point_3 &a = scene.vertices[static_cast<std::size_t>(e.v0)], &b = scene.vertices[static_cast<std::size_t>(e.v1)];
      Rational half(1, 2);
      Point_3 mid = a + half * (b - a);
      if (internal::locate_in_face(*this, m_faces[f], mid).kind != internal::Location::Kind::outside) e.touching = true;
    }
  }

}

/// The BVH over the faces' boxes, the scene's centre, extent and line margin.
void SkeletonScene::build_bvh() {
  const Scene& scene = *m_scene;
  const std::size_t nf = scene.polygons.size();
  // BVH over face boxes
  LineBox all;
  all.lo.fill(std::numeric_limits<double>::infinity());
  all.hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < nf; ++f) {
    LineBox b;
    b.lo.fill(std::numeric_limits<double>::infinity());
    b.hi.fill(-std::numeric_limits<double>::infinity());
    for (int vi : m_faces[f].vertices) {
      const Point_3& q = scene.vertices[static_cast<std::size_t>(vi)];
      const Rational* c[3] = {&q.x, &q.y, &q.z};
      for (std::size_t k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], round_down(*c[k]));
        b.hi[k] = std::max(b.hi[k], round_up(*c[k]));
      }
    }
    Bvh::expand(all, b);
    m_bvh->boxes.push_back(b);
  }
  if (nf > 0) {
    double d2 = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      d2 += (all.hi[k] - all.lo[k]) * (all.hi[k] - all.lo[k]);
      m_centre[k] = 0.5 * (all.lo[k] + all.hi[k]);
    }
    m_extent = std::max(std::sqrt(d2), 1e-300);
    double max_abs = 0;
    for (std::size_t k = 0; k < 3; ++k) max_abs = std::max({max_abs, std::abs(all.lo[k]), std::abs(all.hi[k])});
    m_bvh->margin = 1e-7 * m_extent + 1e-12 * max_abs;
    m_bvh->order.resize(nf);
    std::iota(m_bvh->order.begin(), m_bvh->order.end(), 0);
    m_bvh->build(0, static_cast<int>(nf));
  }
}

SkeletonScene::~SkeletonScene() = default;
SkeletonScene::SkeletonScene(SkeletonScene&&) noexcept = default;
SkeletonScene& SkeletonScene::operator=(SkeletonScene&&) noexcept = default;

double SkeletonScene::line_margin() const { return m_bvh->margin; }

int SkeletonScene::edge_between(int a, int b) const {
  if (a > b) std::swap(a, b);
  auto it = std::lower_bound(m_edges.begin(), m_edges.end(), std::make_pair(a, b),
                             [](const SkeletonEdge& e, const std::pair<int, int>& k) {
                               return std::tie(e.v0, e.v1) < std::tie(k.first, k.second);
                             });
  if (it == m_edges.end() || it->v0 != a || it->v1 != b) return -1;
  return static_cast<int>(it - m_edges.begin());
}

std::vector<int> SkeletonScene::faces_near_line(const std::array<double, 3>& p, const std::array<double, 3>& d) const {
  std::vector<int> out;
  if (m_bvh->nodes.empty()) return out;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Bvh::Node& n = m_bvh->nodes[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (!m_bvh->meets(n.box, p, d)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        int f = m_bvh->order[static_cast<std::size_t>(i)];
        if (m_bvh->meets(m_bvh->boxes[static_cast<std::size_t>(f)], p, d)) out.push_back(f);
      }
      continue;
    }
    stack.push_back(n.left);
    stack.push_back(n.right);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void SkeletonScene::find_closed() {
  const Scene& scene = *m_scene;
  std::vector<int> faces(scene.objects.size(), 0);
  m_closed.assign(scene.objects.size(), true);
  for (std::size_t f = 0; f < m_faces.size(); ++f) {
    int object = scene.polygons[f].object;
    ++faces[static_cast<std::size_t>(object)];
    for (int e : m_faces[f].edges) {
      int mine = 0;
      for (int g : m_edges[static_cast<std::size_t>(e)].faces) mine += scene.polygons[static_cast<std::size_t>(g)].object == object;
      if (mine != 2) m_closed[static_cast<std::size_t>(object)] = false;
    }
  }
  for (std::size_t o = 0; o < faces.size(); ++o)
    if (faces[o] < 4) m_closed[o] = false;
}

void SkeletonScene::find_hollow() {
  // An object is a hollow shell when it is closed (closed_object),
  // convex and facing outward (every vertex of it on or behind every face plane), and a vertex of
  // another object lies strictly behind all its face planes (inside it): the scene is built inside
  // a closed box whose backs it sees. The skeleton faces such a shell inward, as a room: normals
  // negated, vertices reversed (counter-clockwise about the new normal), each side's edge kept.
  const Scene& scene = *m_scene;
  std::map<int, std::vector<int>> faces_of;
  for (std::size_t f = 0; f < m_faces.size(); ++f) faces_of[scene.polygons[f].object].push_back(static_cast<int>(f));
  m_hollow.clear();
  for (const auto& entry : faces_of) {
    int object = entry.first;
    const std::vector<int>& fs = entry.second; // a plain reference: lambdas below capture it (clang 14)
    if (!closed_object(object)) continue;
    std::set<int> own;
    for (int f : fs) {
      const SkeletonFace& face = m_faces[static_cast<std::size_t>(f)];
      own.insert(face.vertices.begin(), face.vertices.end());
    }
    auto behind = [&](const Point_3& p, bool strictly) {
      for (int f : fs) {
        const SkeletonFace& face = m_faces[static_cast<std::size_t>(f)];
        int side = sgn(dot(face.normal, p - face.origin));
        if (side > 0 || (strictly && side == 0)) return false;
      }
      return true;
    };
    bool outward = std::all_of(own.begin(), own.end(),
                               [&](int v) { return behind(scene.vertices[static_cast<std::size_t>(v)], false); });
    if (!outward) continue;
    bool holds = false;
    for (std::size_t f = 0; f < m_faces.size() && !holds; ++f) {
      if (scene.polygons[f].object == object) continue;
      for (int v : m_faces[f].vertices)
        if (!own.count(v) && behind(scene.vertices[static_cast<std::size_t>(v)], true)) holds = true;
    }
    if (!holds) continue;
    m_hollow.push_back(object);
    for (int f : fs) {
      SkeletonFace& face = m_faces[static_cast<std::size_t>(f)];
      std::size_t n = face.vertices.size();
      // Side i of the reversed face runs r[i] = v[n-1-i] -> v[n-2-i]: the old side n-2-i
      std::vector<int> edges(n);
      for (std::size_t i = 0; i < n; ++i) edges[i] = face.edges[(2 * n - 2 - i) % n];
      std::reverse(face.vertices.begin(), face.vertices.end());
      face.edges = std::move(edges);
      face.normal = -face.normal;
      face.reversed = true;
      face.origin = scene.vertices[static_cast<std::size_t>(face.vertices[0])];
    }
  }
}

bool SkeletonScene::is_valid(std::ostream* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why << "SkeletonScene: " << m << '\n';
    return false;
  };
  for (std::size_t e = 0; e < m_edges.size(); ++e) {
    if (m_edges[e].v0 >= m_edges[e].v1) return fail("edge " + std::to_string(e) + " not ordered");
    if (e > 0 && std::tie(m_edges[e - 1].v0, m_edges[e - 1].v1) >= std::tie(m_edges[e].v0, m_edges[e].v1))
      return fail("edges not sorted and unique");
    if (m_edges[e].faces.empty()) return fail("edge " + std::to_string(e) + " has no face");
  }
  for (std::size_t f = 0; f < m_faces.size(); ++f) {
    const SkeletonFace& face = m_faces[f];
    std::size_t n = face.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      int e = face.edges[i];
      if (e != edge_between(face.vertices[i], face.vertices[(i + 1) % n]))
        return fail("face side does not name its edge");
      const std::vector<int>& ef = m_edges[static_cast<std::size_t>(e)].faces;
      if (!std::binary_search(ef.begin(), ef.end(), static_cast<int>(f))) return fail("edge does not list its face");
    }
  }
  for (std::size_t v = 0; v < m_vertices.size(); ++v) {
    std::vector<int> all;
    for (const VertexFan& fan : m_vertices[v].fans) all.insert(all.end(), fan.faces.begin(), fan.faces.end());
    std::sort(all.begin(), all.end());
    if (all != m_vertices[v].faces) return fail("fans of vertex " + std::to_string(v) + " do not partition its faces");
  }
  return true;
}

} // namespace penumbra
