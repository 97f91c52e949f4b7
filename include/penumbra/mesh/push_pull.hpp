#pragma once
// Lazy-wavelet push-pull on a hierarchical triangulation (paper sec. 3.2.1, Fig. 6, Fig. 12).
//
// Values live at vertices, `channels` numbers per vertex (RGB or any count). A vertex introduced in
// the CDT of a subdivided triangle N (its home) stores dB, the difference between its value and
// the linear (barycentric) interpolation of N's corners; vertices of the polygon's own CDT (level
// 0) store their value itself. Push rebuilds B = interpolation + dB top-down; pull gives each leaf
// the mean of its corners and each subdivided node the area-weighted mean of its children.
// T is Rational (exact, for tests) or Real; weights are exact and become Real through to_real.

#include "penumbra/mesh/hierarchical_triangulation.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace penumbra {

/// `channels` values per vertex, vertex-major: values[v * channels + c].
template <class T>
struct VertexField {
  std::size_t channels = 1;
  std::vector<T> values;

  VertexField() = default;
  VertexField(std::size_t vertex_count, std::size_t channel_count)
      : channels(channel_count), values(vertex_count * channel_count, T(0)) {}
  T& at(VertexId v, std::size_t c) { return values[v * channels + c]; }
  const T& at(VertexId v, std::size_t c) const { return values[v * channels + c]; }
};

/// The node in whose CDT each vertex first appears, visiting subdivided nodes by increasing level
/// (the root first): the root for vertices of the polygon and of level 0.
/// Cost: O(nodes).
std::vector<NodeId> vertex_homes(const HierarchicalTriangulation& h);

/// Barycentric coordinates of p in triangle node n (exact; p in n's closed triangle).
std::array<Rational, 3> barycentric(const HierarchicalTriangulation& h, NodeId n, const Point_2& p);

/// Exact area of triangle node n; the polygon's area for the root.
Rational node_area(const HierarchicalTriangulation& h, NodeId n);

namespace detail {
template <class T>
T weight(const Rational& w) {
  if constexpr (std::is_same_v<T, Rational>)
    return w;
  else
    return static_cast<T>(to_real(w));
}
/// Channel k of field f interpolated linearly over the corners c with barycentric weights w.
template <class T>
T interpolate(const VertexField<T>& f, const std::array<VertexId, 3>& c, const std::array<Rational, 3>& w,
              std::size_t k) {
  return weight<T>(w[0]) * f.at(c[0], k) + weight<T>(w[1]) * f.at(c[1], k) + weight<T>(w[2]) * f.at(c[2], k);
}
inline void check_field(const HierarchicalTriangulation& h, std::size_t size, std::size_t channels) {
  if (channels == 0 || size != h.vertex_count() * channels)
    throw std::invalid_argument("push-pull: the field does not hold `channels` values for every vertex");
}
} // namespace detail

/// dB of every vertex from its value B (the inverse of push).
template <class T>
VertexField<T> delta_from_values(const HierarchicalTriangulation& h, const VertexField<T>& b) {
  detail::check_field(h, b.values.size(), b.channels);
  std::vector<NodeId> home = vertex_homes(h);
  VertexField<T> d = b;
  for (VertexId v = 0; v < h.vertex_count(); ++v) {
    if (home[v] == h.root()) continue;
    std::array<Rational, 3> w = barycentric(h, home[v], h.vertex(v).position);
    const auto& c = h.corners(home[v]);
    for (std::size_t k = 0; k < b.channels; ++k) d.at(v, k) = b.at(v, k) - detail::interpolate(b, c, w, k);
  }
  return d;
}

/// Push (Fig. 12): B at every vertex from dB, top-down, B = interpolation(home, v) + dB.
template <class T>
VertexField<T> push(const HierarchicalTriangulation& h, const VertexField<T>& delta) {
  detail::check_field(h, delta.values.size(), delta.channels);
  std::vector<NodeId> home = vertex_homes(h);
  // Vertices in home order: a home's corners have shallower homes, so they come first
  std::vector<VertexId> order(h.vertex_count());
  for (VertexId v = 0; v < order.size(); ++v) order[v] = v;
  std::vector<int> depth(h.vertex_count());
  for (VertexId v = 0; v < order.size(); ++v) depth[v] = h.level(home[v]);
  std::stable_sort(order.begin(), order.end(), [&](VertexId a, VertexId b) { return depth[a] < depth[b]; });
  VertexField<T> b = delta;
  for (VertexId v : order) {
    if (home[v] == h.root()) continue;
    std::array<Rational, 3> w = barycentric(h, home[v], h.vertex(v).position);
    const auto& c = h.corners(home[v]);
    for (std::size_t k = 0; k < b.channels; ++k) b.at(v, k) = detail::interpolate(b, c, w, k) + delta.at(v, k);
  }
  return b;
}

/// Pull (Fig. 12): a value per live node, `channels` each (dead nodes: empty): a leaf gets the
/// mean of its corners, a subdivided node (and the root) the area-weighted mean of its children.
template <class T>
std::vector<std::vector<T>> pull(const HierarchicalTriangulation& h, const VertexField<T>& b) {
  detail::check_field(h, b.values.size(), b.channels);
  std::vector<std::vector<T>> out;
  // Post-order from the root, iteratively
  std::vector<NodeId> stack{h.root()}, post;
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    post.push_back(n);
    for (NodeId c : h.children(n)) stack.push_back(c);
  }
  NodeId max_id = 0;
  for (NodeId n : post) max_id = std::max(max_id, n);
  out.resize(static_cast<std::size_t>(max_id) + 1);
  for (auto it = post.rbegin(); it != post.rend(); ++it) {
    NodeId n = *it;
    std::vector<T> value(b.channels, T(0));
    if (h.is_leaf(n)) {
      const auto& c = h.corners(n);
      for (std::size_t k = 0; k < b.channels; ++k) value[k] = (b.at(c[0], k) + b.at(c[1], k) + b.at(c[2], k)) / T(3);
    } else {
      Rational total = node_area(h, n);
      for (NodeId c : h.children(n)) {
        T w = detail::weight<T>(Rational(node_area(h, c) / total));
        for (std::size_t k = 0; k < b.channels; ++k) value[k] += w * out[c][k];
      }
    }
    out[n] = std::move(value);
  }
  return out;
}

} // namespace penumbra
