// Vertex homes and exact weights for push-pull (paper sec. 3.2.1); no CGAL here.
#include "penumbra/mesh/push_pull.hpp"

#include <algorithm>
#include <limits>

namespace penumbra {

namespace {

Rational cross(const Point_2& o, const Point_2& a, const Point_2& b) {
  Rational r = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  return r;
}

} // namespace

std::vector<NodeId> vertex_homes(const HierarchicalTriangulation& h) {
  constexpr NodeId none = std::numeric_limits<NodeId>::max();
  std::vector<NodeId> home(h.vertex_count(), none);
  for (VertexId v : h.polygon()) home[v] = h.root();
  // Subdivided nodes level by level, the root first (breadth-first)
  std::vector<NodeId> frontier{h.root()};
  while (!frontier.empty()) {
    std::vector<NodeId> next;
    for (NodeId n : frontier) {
      for (NodeId c : h.children(n)) {
        for (VertexId v : h.corners(c))
          if (home[v] == none) home[v] = n;
        if (!h.is_leaf(c)) next.push_back(c);
      }
    }
    std::sort(next.begin(), next.end());
    frontier = std::move(next);
  }
  return home;
}

std::array<Rational, 3> barycentric(const HierarchicalTriangulation& h, NodeId n, const Point_2& p) {
  const auto& c = h.corners(n);
  const Point_2& a = h.vertex(c[0]).position;
  const Point_2& b = h.vertex(c[1]).position;
  const Point_2& d = h.vertex(c[2]).position;
  Rational total = cross(a, b, d);
  Rational w0 = cross(p, b, d) / total;
  Rational w1 = cross(a, p, d) / total;
  Rational w2 = 1 - w0 - w1;
  return {w0, w1, w2};
}

Rational node_area(const HierarchicalTriangulation& h, NodeId n) {
  if (n == h.root()) return h.polygon_area();
  const auto& c = h.corners(n);
  Rational a = cross(h.vertex(c[0]).position, h.vertex(c[1]).position, h.vertex(c[2]).position) / 2;
  return a;
}

} // namespace penumbra
