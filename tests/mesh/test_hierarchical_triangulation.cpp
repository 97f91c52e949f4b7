// Hierarchical triangulation (paper sec. 3.1): conformity, exact tiling, constraints as unions of
// leaf edges, matching across neighbours and levels, provenance and degeneracy tags.
#include "penumbra/mesh/hierarchical_triangulation.hpp"

#include "mesh/conformity.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

using namespace penumbra;
using namespace penumbra::mesh_checks;

namespace {

Point_2 pt(const Rational& x, const Rational& y) { return {x, y}; }
/// n/d in lowest terms (GMP's rational arithmetic requires it).
Rational frac(int n, int d) {
  Rational r(n, d);
  r.canonicalize();
  return r;
}

void require_conforming(const HierarchicalTriangulation& h) {
  std::string e = conformity_error(h);
  INFO(e);
  REQUIRE(e.empty());
}

#define RC_CONFORMING(h)                                                                                               \
  do {                                                                                                                 \
    std::string e_ = conformity_error(h);                                                                              \
    RC_ASSERT(e_ == std::string());                                                                                    \
  } while (false)

std::vector<Point_2> square(int s) { return {pt(0, 0), pt(s, 0), pt(s, s), pt(0, s)}; }
std::vector<Point_2> l_shape() { return {pt(0, 0), pt(4, 0), pt(4, 2), pt(2, 2), pt(2, 4), pt(0, 4)}; }

/// Leaves having v as a corner.
std::set<NodeId> leaves_at(const HierarchicalTriangulation& h, VertexId v) {
  std::set<NodeId> out;
  for (NodeId l : h.leaves())
    for (VertexId c : h.corners(l))
      if (c == v) out.insert(l);
  return out;
}

const Provenance grid{ProvenanceKind::grid, {}};
Provenance event(std::uint32_t g) { return {ProvenanceKind::event, {g}}; }

} // namespace

TEST_CASE("level 0 is the CDT of the polygon, boundary constrained", "[mesh]") {
  HierarchicalTriangulation sq(square(1));
  CHECK(sq.leaves().size() == 2);
  CHECK(sq.depth() == 0);
  CHECK(sq.polygon_area() == 1);
  require_conforming(sq);
  for (VertexId v : sq.polygon()) CHECK(sq.vertex(v).provenance.kind == ProvenanceKind::original);

  // Clockwise input is accepted; a non-convex polygon keeps only its inside faces
  std::vector<Point_2> cw = l_shape();
  std::reverse(cw.begin(), cw.end());
  HierarchicalTriangulation l(cw);
  CHECK(l.polygon_area() == 12);
  CHECK(l.leaves().size() == 4);
  require_conforming(l);

  CHECK_THROWS_AS(HierarchicalTriangulation({pt(0, 0), pt(1, 1)}), std::invalid_argument);
  CHECK_THROWS_AS(HierarchicalTriangulation({pt(0, 0), pt(1, 1), pt(1, 0), pt(0, 1)}), std::invalid_argument);
}

TEST_CASE("a point refines level 0 while it has only leaves", "[mesh]") {
  HierarchicalTriangulation h(square(2));
  VertexId c = h.insert_point(pt(1, 1), grid);
  CHECK(h.depth() == 0);
  CHECK(h.leaves().size() == 4);
  CHECK(h.vertex(c).provenance.kind == ProvenanceKind::grid);
  CHECK(h.insert_point(pt(1, 1), {ProvenanceKind::maximum, {}}) == c); // same point, same vertex
  CHECK(h.vertex(c).provenance.kind == ProvenanceKind::grid);
  require_conforming(h);
  CHECK_THROWS_AS(h.insert_point(pt(3, 1), grid), std::invalid_argument);
}

TEST_CASE("subdividing a leaf makes a new level sharing its vertices (Fig. 3, 5)", "[mesh]") {
  HierarchicalTriangulation h(square(2));
  NodeId leaf = h.leaves().front();
  auto corners = h.corners(leaf);
  Rational cx = (P(h, corners[0]).x + P(h, corners[1]).x + P(h, corners[2]).x) / 3;
  Rational cy = (P(h, corners[0]).y + P(h, corners[1]).y + P(h, corners[2]).y) / 3;
  VertexId v = h.insert_point(pt(cx, cy), {ProvenanceKind::maximum, {}}, leaf);
  CHECK(h.depth() == 1);
  CHECK_FALSE(h.is_leaf(leaf));
  CHECK(h.children(leaf).size() == 3);
  for (NodeId c : h.children(leaf)) {
    CHECK(h.level(c) == 1);
    CHECK(*h.parent(c) == leaf);
    int shared = 0;
    for (VertexId x : h.corners(c)) shared += std::count(corners.begin(), corners.end(), x);
    CHECK(shared == 2); // the parent's corners are the same vertices
  }
  CHECK(leaves_at(h, v).size() == 3);
  require_conforming(h);
  CHECK_THROWS_AS(h.insert_point(pt(100, 1), grid, h.leaves().front()), std::invalid_argument);
  CHECK_THROWS_AS(h.insert_point(pt(1, 1), grid, 100000), std::invalid_argument);
}

TEST_CASE("matching: a point on an edge shared across levels is in both sides (Fig. 4)", "[mesh]") {
  // Level 0 of the square [0,2]^2 has the diagonal; subdivide the triangle on one side only
  for (int side = 0; side < 2; ++side) {
    HierarchicalTriangulation h(square(2));
    std::vector<NodeId> l0 = h.leaves();
    REQUIRE(l0.size() == 2);
    NodeId deep = l0[static_cast<std::size_t>(side)];
    auto c = h.corners(deep);
    Rational cx = (P(h, c[0]).x + P(h, c[1]).x + P(h, c[2]).x) / 3;
    Rational cy = (P(h, c[0]).y + P(h, c[1]).y + P(h, c[2]).y) / 3;
    h.insert_point(pt(cx, cy), grid, deep);
    NodeId shallow = l0[static_cast<std::size_t>(1 - side)];
    // The diagonal's midpoint, inserted from the deep side, reaches the level-0 neighbour
    VertexId m = h.insert_point(pt(1, 1), grid);
    require_conforming(h);
    bool in_shallow_subtree = false, in_deep_subtree = false;
    for (NodeId l : leaves_at(h, m)) {
      NodeId top = l;
      while (*h.parent(top) != h.root()) top = *h.parent(top);
      in_shallow_subtree |= top == shallow;
      in_deep_subtree |= top == deep;
    }
    CHECK(in_shallow_subtree);
    CHECK(in_deep_subtree);
    CHECK(leaves_at(h, m).size() == 4);
  }
}

TEST_CASE("matching from either side gives the same vertex set", "[mesh]") {
  auto run = [](bool from_deep) {
    // Level 0 of [0,4]^2 is split by the diagonal x + y = 4; subdivide the lower side only
    HierarchicalTriangulation h(square(4));
    auto centroid = [&](NodeId l) {
      auto c = h.corners(l);
      return pt((P(h, c[0]).x + P(h, c[1]).x + P(h, c[2]).x) / 3, (P(h, c[0]).y + P(h, c[1]).y + P(h, c[2]).y) / 3);
    };
    auto lower = [&](NodeId l) {
      Point_2 g = centroid(l);
      return g.x + g.y < 4;
    };
    for (NodeId l : h.leaves())
      if (lower(l)) h.insert_point(centroid(l), grid, l);
    REQUIRE(h.depth() == 1);
    std::optional<NodeId> at;
    for (NodeId l : h.leaves()) {
      // a leaf with (2,2) on its boundary: a level-1 one below the diagonal, or the level-0 one above
      auto c = h.corners(l);
      bool touches = false;
      for (std::size_t i = 0; i < 3; ++i) touches |= on_closed_segment(P(h, c[i]), P(h, c[(i + 1) % 3]), pt(2, 2));
      if (touches && lower(l) == from_deep) at = l;
    }
    REQUIRE(at);
    CHECK(h.level(*at) == (from_deep ? 1 : 0));
    h.insert_point(pt(2, 2), grid, *at);
    require_conforming(h);
    std::set<std::pair<Rational, Rational>> pts;
    for (VertexId v = 0; v < h.vertex_count(); ++v) pts.insert({P(h, v).x, P(h, v).y});
    return pts;
  };
  CHECK(run(true) == run(false));
}

TEST_CASE("crossing and overlapping segments, segments through vertices", "[mesh][degenerate]") {
  HierarchicalTriangulation h(square(4));
  h.insert_segment(pt(0, 1), pt(4, 3), event(1));
  h.insert_segment(pt(1, 0), pt(3, 4), event(2));
  require_conforming(h);
  auto x = h.find_vertex(pt(2, 2));
  REQUIRE(x);
  CHECK(h.vertex(*x).provenance.kind == ProvenanceKind::event);
  CHECK(h.vertex(*x).has(Degeneracy::coincident_discontinuities));

  // A segment through the crossing vertex
  h.insert_segment(pt(0, 0), pt(4, 4), event(3));
  require_conforming(h);
  CHECK(h.vertex(*x).has(Degeneracy::coincident_discontinuities));

  // Overlapping the previous segment, ending inside it
  h.insert_segment(pt(1, 1), pt(3, 3), event(4));
  require_conforming(h);
  CHECK(h.vertex(*h.find_vertex(pt(1, 1))).has(Degeneracy::coincident_discontinuities));

  // A segment along the boundary and one ending on an edge
  h.insert_segment(pt(1, 0), pt(3, 0), event(5));
  h.insert_segment(pt(2, 3), pt(4, 2), event(6));
  require_conforming(h);

  // An isolated segment's own endpoints carry no tag
  HierarchicalTriangulation g(square(4));
  g.insert_segment(pt(1, 1), pt(3, 2), event(7));
  CHECK(g.vertex(*g.find_vertex(pt(1, 1))).tags.empty());
  CHECK(g.vertex(*g.find_vertex(pt(1, 1))).provenance == event(7));
}

TEST_CASE("a segment leaving the polygon is rejected", "[mesh][degenerate]") {
  HierarchicalTriangulation h(l_shape());
  CHECK_THROWS_AS(h.insert_segment(pt(3, 1), pt(1, 4), event(0)), std::invalid_argument); // across the notch
  CHECK_THROWS_AS(h.insert_segment(pt(1, 1), pt(5, 1), event(0)), std::invalid_argument);
  CHECK_THROWS_AS(h.insert_segment(pt(1, 1), pt(1, 1), event(0)), std::invalid_argument);
  try {
    h.insert_segment(pt(3, 1), pt(1, 4), event(0));
    FAIL("not refused");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("leaves the polygon") != std::string::npos);
  }
  CHECK(h.constraints().empty());
  // Along the reflex corner's edges and through it: inside
  h.insert_segment(pt(4, 2), pt(2, 2), event(1));
  h.insert_segment(pt(3, 1), pt(1, 3), event(2)); // through the reflex corner (2,2)
  require_conforming(h);
  CHECK(h.vertex(*h.find_vertex(pt(2, 2))).has(Degeneracy::coincident_discontinuities));
}

TEST_CASE("many collinear points, points on edges, slivers", "[mesh][degenerate]") {
  HierarchicalTriangulation h(square(1));
  for (int i = 1; i < 16; ++i) h.insert_point(pt(frac(i, 16), frac(i, 16)), grid); // on the diagonal
  for (int i = 1; i < 8; ++i) h.insert_point(pt(frac(i, 8), 0), grid);                      // on the boundary
  require_conforming(h);
  // Slivers: points a hair off an edge, at a deeper level
  NodeId l = h.leaves().front();
  auto c = h.corners(l);
  Point_2 m = pt((P(h, c[0]).x + P(h, c[1]).x) / 2, (P(h, c[0]).y + P(h, c[1]).y) / 2);
  Point_2 in = pt((P(h, c[0]).x + P(h, c[1]).x + P(h, c[2]).x) / 3, (P(h, c[0]).y + P(h, c[1]).y + P(h, c[2]).y) / 3);
  Rational eps(1, 1000000000);
  Point_2 sliver = pt(m.x + eps * (in.x - m.x), m.y + eps * (in.y - m.y));
  h.insert_point(sliver, grid, l);
  require_conforming(h);
  h.insert_point(m, grid);
  require_conforming(h);
  // A segment along the many-point diagonal: through 15 existing vertices
  h.insert_segment(pt(0, 0), pt(1, 1), event(9));
  require_conforming(h);
  CHECK(h.vertex(*h.find_vertex(pt(Rational(1, 2), Rational(1, 2)))).has(Degeneracy::coincident_discontinuities));
}

namespace {

struct Op {
  int kind;              // 0: point at leaves, 1: point at a random leaf (new level), 2: segment,
                         // 3: point at a random leaf's ancestor (w[0] % 3 + 1 levels up, at most
                         // the root), 4: segment in a random leaf, 5: segment at a random ancestor
  int leaf;              // which leaf, modulo the count
  std::array<int, 3> w;  // barycentric weights (kind 1)
  std::array<int, 4> xy; // lattice coordinates in half units (kinds 0 and 2)
};

void showValue(const Op& op, std::ostream& os) {
  os << "{kind " << op.kind << ", leaf " << op.leaf << ", w " << op.w[0] << ' ' << op.w[1] << ' ' << op.w[2]
     << ", xy/2 " << op.xy[0] << ' ' << op.xy[1] << ' ' << op.xy[2] << ' ' << op.xy[3] << '}';
}

rc::Gen<Op> gen_op(int half_units) {
  return rc::gen::build<Op>(
      rc::gen::set(&Op::kind, rc::gen::inRange(0, 6)), rc::gen::set(&Op::leaf, rc::gen::inRange(0, 1000)),
      rc::gen::set(&Op::w,
                   rc::gen::map(rc::gen::tuple(rc::gen::inRange(0, 4), rc::gen::inRange(0, 4), rc::gen::inRange(1, 4)),
                                [](auto t) {
                                  return std::array<int, 3>{std::get<0>(t), std::get<1>(t), std::get<2>(t)};
                                })),
      rc::gen::set(
          &Op::xy,
          rc::gen::map(rc::gen::tuple(rc::gen::inRange(0, half_units + 1), rc::gen::inRange(0, half_units + 1),
                                      rc::gen::inRange(0, half_units + 1), rc::gen::inRange(0, half_units + 1)),
                       [](auto t) {
                         return std::array<int, 4>{std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t)};
                       })));
}

void run_ops(HierarchicalTriangulation& h, const std::vector<Op>& ops) {
  for (const Op& op : ops) {
    std::vector<NodeId> leaves = h.leaves();
    Point_2 a = pt(half(op.xy[0]), half(op.xy[1]));
    Point_2 b = pt(half(op.xy[2]), half(op.xy[3]));
    try {
      if (op.kind == 0) {
        h.insert_point(a, grid);
      } else if (op.kind != 2) {
        NodeId leaf = leaves[static_cast<std::size_t>(op.leaf) % leaves.size()];
        auto c = h.corners(leaf);
        auto bary = [&](int w0, int w1, int w2) {
          int s = w0 + w1 + w2;
          Rational x = (w0 * P(h, c[0]).x + w1 * P(h, c[1]).x + w2 * P(h, c[2]).x) / s;
          Rational y = (w0 * P(h, c[0]).y + w1 * P(h, c[1]).y + w2 * P(h, c[2]).y) / s;
          return pt(x, y);
        };
        Point_2 p = bary(op.w[0], op.w[1], op.w[2]);
        // The points are in the leaf, so in each of its ancestors: any of them, the root
        // included, takes them
        NodeId l = leaf;
        if (op.kind == 3 || op.kind == 5)
          for (int up = 0; up <= op.w[0] % 3 && l != h.root(); ++up) l = *h.parent(l);
        if (op.kind == 5 && l != h.root()) {
          // A segment across the ancestor: it meets its subdivided children too
          c = h.corners(l);
          p = bary(op.w[0], op.w[1], op.w[2]);
        }
        if (op.kind == 4 || op.kind == 5) {
          Point_2 q = bary(op.w[2], op.w[0], op.w[1]);
          if (p != q) h.insert_segment(p, q, event(static_cast<std::uint32_t>(op.leaf)), l);
        } else {
          h.insert_point(p, {ProvenanceKind::maximum, {}}, l);
        }
      } else if (a != b) {
        h.insert_segment(a, b, event(static_cast<std::uint32_t>(op.leaf)));
      }
    } catch (const std::invalid_argument&) {
      // Only outside input may be refused: checked by the caller's polygon (convex here: never)
      RC_FAIL("insertion refused for input inside the polygon");
    }
    RC_CONFORMING(h);
  }
  // A vertex on two inserted segments is tagged
  for (VertexId v = 0; v < h.vertex_count(); ++v) {
    int on = 0;
    for (const MeshConstraint& k : h.constraints()) on += on_closed_segment(k.a, k.b, P(h, v));
    if (on >= 2) RC_ASSERT(h.vertex(v).has(Degeneracy::coincident_discontinuities));
  }
}

} // namespace

TEST_CASE("conformity after random point and segment insertions at random leaves", "[mesh][prop]") {
  rc::prop("square", [] {
    auto ops = *rc::gen::container<std::vector<Op>>(*rc::gen::inRange(1, 20), gen_op(8));
    HierarchicalTriangulation h(square(4));
    run_ops(h, ops);
    RC_ASSERT(h.is_valid());
    RC_TAG(h.depth());
  });
}

TEST_CASE("conformity in a non-convex polygon, exactly the segments leaving it are refused", "[mesh][prop]") {
  rc::prop("L shape", [] {
    auto ops = *rc::gen::container<std::vector<Op>>(*rc::gen::inRange(1, 10), gen_op(8));
    HierarchicalTriangulation h(l_shape());
    for (const Op& op : ops) {
      Point_2 a = pt(half(op.xy[0]), half(op.xy[1]));
      Point_2 b = pt(half(op.xy[2]), half(op.xy[3]));
      // Independent rule for the L shape [0,4]^2 minus (2,4]^2 (conformity.hpp)
      auto outside = [](const Point_2& p) { return p.x > 2 && p.y > 2; };
      if (op.kind == 2 && a != b) {
        bool leaves = leaves_l_shape(a, b, 2);
        bool refused = false;
        try {
          h.insert_segment(a, b, event(0));
        } catch (const std::invalid_argument&) {
          refused = true;
        }
        RC_ASSERT(refused == leaves);
      } else if (op.kind == 0 || op.kind == 2) {
        bool refused = false;
        try {
          h.insert_point(a, grid);
        } catch (const std::invalid_argument&) {
          refused = true;
        }
        RC_ASSERT(refused == outside(a));
      } else {
        run_ops(h, {op});
      }
      RC_CONFORMING(h);
    }
  });
}

// A segment along an existing leaf edge was not constrained in the refined CDT, so a later point
// insertion flipped the edge away and the segment was no longer a union of leaf edges.
TEST_CASE("regression: a segment along a leaf edge stays after a later refinement", "[mesh][degenerate]") {
  std::vector<Op> ops{
      {1, 0, {1, 0, 1}, {0, 0, 0, 0}}, {3, 1, {1, 1, 2}, {0, 0, 0, 0}}, {1, 6, {1, 0, 1}, {0, 0, 0, 0}},
      {0, 0, {0, 0, 1}, {0, 0, 0, 0}}, {0, 0, {0, 0, 1}, {0, 0, 0, 0}}, {2, 0, {0, 0, 1}, {3, 0, 0, 1}},
      {0, 0, {0, 0, 1}, {0, 0, 0, 0}}, {2, 0, {0, 0, 1}, {1, 2, 3, 0}}, {0, 0, {0, 0, 1}, {0, 0, 0, 0}},
      {0, 0, {0, 0, 1}, {0, 0, 0, 0}}, {0, 0, {0, 0, 1}, {0, 0, 0, 0}}, {0, 0, {0, 0, 1}, {3, 1, 0, 0}}};
  rc::prop("fixed sequence", [&] {
    HierarchicalTriangulation h(square(4));
    run_ops(h, ops);
  });
}

// A point inserted after two overlapping segments, on both, was not tagged.
TEST_CASE("regression: a point on two overlapping segments is tagged", "[mesh][degenerate]") {
  HierarchicalTriangulation h(square(4));
  h.insert_segment(pt(1, 1), pt(half(7), half(7)), event(1));
  h.insert_segment(pt(1, 1), pt(3, 3), event(2));
  VertexId v = h.insert_point(pt(half(3), half(3)), grid);
  CHECK(h.vertex(v).has(Degeneracy::coincident_discontinuities));
  VertexId w = h.insert_point(pt(half(7), half(6)), grid); // on neither
  CHECK(h.vertex(w).tags.empty());
  require_conforming(h);
}

namespace {

Point_2 centroid_of(const HierarchicalTriangulation& h, NodeId n) {
  auto c = h.corners(n);
  return pt((P(h, c[0]).x + P(h, c[1]).x + P(h, c[2]).x) / 3, (P(h, c[0]).y + P(h, c[1]).y + P(h, c[2]).y) / 3);
}

bool in_closed_triangle(const HierarchicalTriangulation& h, NodeId n, const Point_2& p) {
  auto c = h.corners(n);
  return sgn(cross(P(h, c[0]), P(h, c[1]), p)) >= 0 && sgn(cross(P(h, c[1]), P(h, c[2]), p)) >= 0 &&
         sgn(cross(P(h, c[2]), P(h, c[0]), p)) >= 0;
}

/// The child of n with an edge on segment ab.
NodeId child_along(const HierarchicalTriangulation& h, NodeId n, const Point_2& a, const Point_2& b) {
  for (NodeId c : h.children(n)) {
    auto k = h.corners(c);
    for (std::size_t i = 0; i < 3; ++i)
      if (on_closed_segment(a, b, P(h, k[i])) && on_closed_segment(a, b, P(h, k[(i + 1) % 3]))) return c;
  }
  FAIL("no child along the segment");
  return 0;
}

/// Vertices on segment ab among the corners of the given nodes, as points.
std::set<std::pair<Rational, Rational>> on_segment(const HierarchicalTriangulation& h, const std::vector<NodeId>& nodes,
                                                   const Point_2& a, const Point_2& b) {
  std::set<std::pair<Rational, Rational>> out;
  for (NodeId n : nodes)
    for (VertexId v : h.corners(n))
      if (on_closed_segment(a, b, P(h, v))) out.insert({P(h, v).x, P(h, v).y});
  return out;
}

/// The top-level ancestor (a level-0 node) of n.
NodeId top_of(const HierarchicalTriangulation& h, NodeId n) {
  while (*h.parent(n) != h.root()) n = *h.parent(n);
  return n;
}

} // namespace

TEST_CASE("insertion at a node with subdivided children goes to the levels below it", "[mesh]") {
  // [0,4]^2: level 0 is split by the diagonal x + y = 4. Subdivide the lower triangle L at its
  // centroid, then its child C along the diagonal at C's centroid: depth 2 below L.
  HierarchicalTriangulation h(square(4));
  NodeId lower = 0, upper = 0;
  for (NodeId l : h.leaves()) (centroid_of(h, l).x + centroid_of(h, l).y < 4 ? lower : upper) = l;
  h.insert_point(centroid_of(h, lower), grid, lower);
  NodeId c = child_along(h, lower, pt(4, 0), pt(0, 4));
  h.insert_point(centroid_of(h, c), grid, c);
  REQUIRE(h.depth() == 2);
  require_conforming(h);

  // A point inside C, inserted at the root: C has only leaf children, so C's CDT is refined (level 2)
  Point_2 in_c = pt(Rational(2), Rational(3, 2)); // inside C: x + y = 7/2 < 4, near the diagonal
  REQUIRE(in_closed_triangle(h, c, in_c));
  VertexId v = h.insert_point(in_c, grid, h.root());
  for (NodeId l : leaves_at(h, v)) {
    CHECK(h.level(l) == 2);
    CHECK(*h.parent(l) == c);
  }
  CHECK(h.is_alive(lower));
  CHECK(h.is_alive(c));
  CHECK_FALSE(h.is_leaf(c));

  // A point in a leaf sibling S of C, inserted at L: L has a subdivided child, so S is subdivided
  NodeId s = 0;
  for (NodeId x : h.children(lower))
    if (x != c) s = x;
  REQUIRE(h.is_leaf(s));
  Point_2 in_s = centroid_of(h, s);
  VertexId w = h.insert_point(in_s, grid, lower);
  CHECK_FALSE(h.is_leaf(s));
  for (NodeId l : leaves_at(h, w)) {
    CHECK(h.level(l) == 2);
    CHECK(*h.parent(l) == s);
  }

  // A point in the upper triangle, at the root: the root has a subdivided child, so the upper
  // leaf is subdivided (level 1)
  VertexId u = h.insert_point(pt(3, 3), grid, h.root());
  for (NodeId l : leaves_at(h, u)) CHECK(h.level(l) == 1);
  require_conforming(h);

  // A long segment at the root crosses every level; no subdivided node is lost
  h.insert_segment(pt(0, 1), pt(4, 3), event(1), h.root());
  require_conforming(h);
  h.insert_segment(pt(1, 0), pt(1, 4), event(2), h.root());
  require_conforming(h);
  CHECK(h.is_alive(lower));
  CHECK(h.is_alive(c));
  CHECK(h.is_alive(s));
  // Segments inserted at an inner node: clipped to its children, refined or subdivided below
  h.insert_segment(pt(Rational(1, 2), Rational(1, 2)), pt(3, Rational(1, 2)), event(3), lower);
  require_conforming(h);
  CHECK_THROWS_AS(h.insert_segment(pt(1, 1), pt(3, 3), event(4), lower), std::invalid_argument); // leaves L
  CHECK(h.is_alive(c));
}

TEST_CASE("matching: inserting on a shared edge from either side, same vertices at every level", "[mesh]") {
  const Point_2 a = pt(0, 4), b = pt(4, 0), m = pt(2, 2); // the diagonal, shared by both sides
  // Both sides subdivided once (level 1, leaf children only); insert m at one side's node
  auto run = [&](bool from_lower) {
    HierarchicalTriangulation h(square(4));
    NodeId lower = 0, upper = 0;
    for (NodeId l : h.leaves()) (centroid_of(h, l).x + centroid_of(h, l).y < 4 ? lower : upper) = l;
    h.insert_point(centroid_of(h, lower), grid, lower);
    h.insert_point(centroid_of(h, upper), grid, upper);
    h.insert_point(m, grid, from_lower ? lower : upper);
    require_conforming(h);
    // Each side has m on the diagonal at level 1, and only the diagonal's ends at level 0
    for (int level = 0; level <= h.depth(); ++level) {
      std::vector<NodeId> lo, up;
      for (NodeId n : h.nodes_at_level(level)) (top_of(h, n) == lower ? lo : up).push_back(n);
      std::set<std::pair<Rational, Rational>> expected{{0, 4}, {4, 0}};
      if (level >= 1) expected.insert({2, 2});
      CHECK(on_segment(h, lo, a, b) == expected);
      CHECK(on_segment(h, up, a, b) == expected);
    }
    // The diagonal's HEdge is split at m into the halves, used by the level-1 nodes of both sides
    auto e = h.find_hedge(*h.find_vertex(a), *h.find_vertex(b));
    REQUIRE(e);
    CHECK(h.split_points(*e) == std::vector<VertexId>{*h.find_vertex(m)});
    for (VertexId end : {*h.find_vertex(a), *h.find_vertex(b)}) {
      auto half_edge = h.find_hedge(end, *h.find_vertex(m));
      REQUIRE(half_edge);
      std::set<NodeId> tops;
      for (NodeId user : h.hedge(*half_edge).users) {
        CHECK(h.level(user) == 1);
        tops.insert(top_of(h, user));
      }
      CHECK(tops == std::set<NodeId>{lower, upper});
    }
    // Every level, as point triples
    std::vector<std::set<std::array<std::pair<Rational, Rational>, 3>>> levels;
    for (int level = 0; level <= h.depth(); ++level) {
      levels.emplace_back();
      for (NodeId n : h.nodes_at_level(level)) {
        std::array<std::pair<Rational, Rational>, 3> t;
        for (std::size_t i = 0; i < 3; ++i) t[i] = {P(h, h.corners(n)[i]).x, P(h, h.corners(n)[i]).y};
        std::sort(t.begin(), t.end());
        levels.back().insert(t);
      }
    }
    return levels;
  };
  CHECK(run(true) == run(false));

  // Sides at different depths: the lower side two levels deep along the diagonal, the upper one
  // level; insert q on the diagonal from either side
  const Point_2 q = pt(1, 3);
  auto deep_run = [&](bool from_lower) {
    HierarchicalTriangulation h(square(4));
    NodeId lower = 0, upper = 0;
    for (NodeId l : h.leaves()) (centroid_of(h, l).x + centroid_of(h, l).y < 4 ? lower : upper) = l;
    h.insert_point(centroid_of(h, lower), grid, lower);
    NodeId deep = child_along(h, lower, a, b);
    h.insert_point(centroid_of(h, deep), grid, deep);
    h.insert_point(centroid_of(h, upper), grid, upper);
    NodeId shallow = child_along(h, upper, a, b);
    REQUIRE(h.is_leaf(shallow));
    h.insert_point(q, grid, from_lower ? deep : shallow);
    require_conforming(h);
    // The leaves on either side hold the same vertices on the diagonal: its ends and q
    std::vector<NodeId> lo, up;
    for (NodeId l : h.leaves()) (top_of(h, l) == lower ? lo : up).push_back(l);
    std::set<std::pair<Rational, Rational>> expected{{0, 4}, {1, 3}, {4, 0}};
    CHECK(on_segment(h, lo, a, b) == expected);
    CHECK(on_segment(h, up, a, b) == expected);
    auto e = h.find_hedge(*h.find_vertex(a), *h.find_vertex(b));
    REQUIRE(e);
    CHECK(h.split_points(*e) == std::vector<VertexId>{*h.find_vertex(q)});
    std::set<std::pair<Rational, Rational>> pts;
    for (VertexId v = 0; v < h.vertex_count(); ++v) pts.insert({P(h, v).x, P(h, v).y});
    return pts;
  };
  CHECK(deep_run(true) == deep_run(false));
}

TEST_CASE("locate finds the leaves holding a point, through the levels", "[mesh]") {
  HierarchicalTriangulation h(l_shape());
  for (int i = 1; i < 8; ++i) h.insert_point(pt(half(i), 1), grid);
  NodeId l = h.leaves()[3];
  h.insert_point(centroid_of(h, l), {ProvenanceKind::maximum, {}}, l);
  h.insert_segment(pt(0, 3), pt(3, 0), event(1));
  require_conforming(h);
  for (int x = 0; x <= 8; ++x) {
    for (int y = 0; y <= 8; ++y) {
      Point_2 p = pt(half(x), half(y));
      std::vector<NodeId> brute;
      for (NodeId leaf : h.leaves())
        if (in_closed_triangle(h, leaf, p)) brute.push_back(leaf);
      CHECK(h.locate(p) == brute);
    }
  }
}
