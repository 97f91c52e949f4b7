// Push-pull on the hierarchical triangulation (paper sec. 3.2.1): linear exactness with exact
// rationals, pull as means, constants at every level, any channel count.
#include "penumbra/mesh/push_pull.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>

using namespace penumbra;

namespace {

Rational lowest(int n, int d) {
  Rational q(n, d);
  q.canonicalize();
  return q;
}

/// A hierarchy of depth 3 over an L shape, with points and crossing segments at several levels.
HierarchicalTriangulation sample_hierarchy(int seed) {
  HierarchicalTriangulation h({{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}});
  h.insert_point({1, 1}, {ProvenanceKind::grid, {}});
  h.insert_segment({0, 1}, {4, lowest(3, 2)}, {ProvenanceKind::event, {1}});
  for (int round = 0; round < 3; ++round) {
    std::vector<NodeId> leaves = h.leaves();
    NodeId l = leaves[static_cast<std::size_t>(seed * 7 + round * 13) % leaves.size()];
    auto c = h.corners(l);
    Point_2 a = h.vertex(c[0]).position; // copies: insertion grows the vertex table
    Point_2 b = h.vertex(c[1]).position;
    Point_2 d = h.vertex(c[2]).position;
    Rational x = (a.x + b.x + d.x) / 3, y = (a.y + b.y + d.y) / 3;
    h.insert_point({x, y}, {ProvenanceKind::maximum, {}}, l);
    Rational mx = (a.x + b.x) / 2, my = (a.y + b.y) / 2;
    h.insert_point({mx, my}, {ProvenanceKind::grid, {}}); // on an edge: matched into the neighbour
  }
  return h;
}

/// f_k(x, y) = k + (k + 1) x - (2k - 1) y / 3, a different linear function per channel.
Rational linear(std::size_t k, const Point_2& p) {
  Rational kk = static_cast<long>(k);
  Rational r = kk + (kk + 1) * p.x - (2 * kk - 1) * p.y / 3;
  return r;
}

Point_2 centroid(const HierarchicalTriangulation& h, NodeId n) {
  auto c = h.corners(n);
  Rational x = (h.vertex(c[0]).position.x + h.vertex(c[1]).position.x + h.vertex(c[2]).position.x) / 3;
  Rational y = (h.vertex(c[0]).position.y + h.vertex(c[1]).position.y + h.vertex(c[2]).position.y) / 3;
  return {x, y};
}

} // namespace

TEST_CASE("push reproduces a linear function exactly at every vertex of every level", "[mesh][pushpull]") {
  for (int seed = 0; seed < 6; ++seed) {
    HierarchicalTriangulation h = sample_hierarchy(seed);
    REQUIRE(h.depth() >= 1);
    REQUIRE(h.is_valid());
    const std::size_t channels = 3;
    VertexField<Rational> b(h.vertex_count(), channels);
    for (VertexId v = 0; v < h.vertex_count(); ++v)
      for (std::size_t k = 0; k < channels; ++k) b.at(v, k) = linear(k, h.vertex(v).position);
    VertexField<Rational> d = delta_from_values(h, b);
    std::vector<NodeId> home = vertex_homes(h);
    for (VertexId v = 0; v < h.vertex_count(); ++v)
      for (std::size_t k = 0; k < channels; ++k)
        if (home[v] != h.root()) CHECK(d.at(v, k) == 0); // a linear function has no detail
    VertexField<Rational> pushed = push(h, d);
    CHECK(pushed.values == b.values);

    // Pull: a leaf holds the mean of its corners; every node the value at its centroid
    auto pulled = pull(h, b);
    for (NodeId n = 1; n < pulled.size(); ++n) {
      if (!h.is_alive(n)) continue;
      for (std::size_t k = 0; k < channels; ++k) {
        const auto& c = h.corners(n);
        if (h.is_leaf(n)) {
          Rational mean = (b.at(c[0], k) + b.at(c[1], k) + b.at(c[2], k)) / 3;
          CHECK(pulled[n][k] == mean);
        }
        CHECK(pulled[n][k] == linear(k, centroid(h, n)));
      }
    }
  }
}

TEST_CASE("a constant is held at every level, one channel or five", "[mesh][pushpull]") {
  HierarchicalTriangulation h = sample_hierarchy(2);
  for (std::size_t channels : {std::size_t(1), std::size_t(5)}) {
    VertexField<Rational> b(h.vertex_count(), channels);
    for (Rational& x : b.values) x = lowest(7, 3);
    VertexField<Rational> pushed = push(h, delta_from_values(h, b));
    CHECK(pushed.values == b.values);
    auto pulled = pull(h, b);
    for (NodeId n = 0; n < pulled.size(); ++n)
      if (h.is_alive(n))
        for (const Rational& x : pulled[n]) CHECK(x == lowest(7, 3));
  }
}

TEST_CASE("push inverts the dB construction for any values (Real)", "[mesh][pushpull][prop]") {
  rc::prop("round trip", [] {
    int seed = *rc::gen::inRange(0, 50);
    HierarchicalTriangulation h = sample_hierarchy(seed);
    const std::size_t channels = *rc::gen::inRange<std::size_t>(1, 5);
    VertexField<Real> b(h.vertex_count(), channels);
    for (Real& x : b.values) x = *rc::gen::inRange(0, 1000) / 100.0;
    VertexField<Real> pushed = push(h, delta_from_values(h, b));
    for (std::size_t i = 0; i < b.values.size(); ++i) RC_ASSERT(std::abs(pushed.values[i] - b.values[i]) < 1e-9);
  });
  HierarchicalTriangulation h = sample_hierarchy(0);
  CHECK_THROWS_AS(push(h, VertexField<Real>(h.vertex_count() + 1, 3)), std::invalid_argument);
}
