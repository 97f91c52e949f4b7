// Fuzz target: CDT insertion in the hierarchical triangulation (penumbra/mesh, paper sec. 3.1).
// The bytes choose a polygon (a square, a triangle, an L shape with a reflex corner, a square with
// collinear vertices on its sides), then up to 24 operations on a half-unit lattice, where
// degeneracies (collinear points, points on edges, segments through vertices, overlapping and
// crossing segments) are common: a point or a segment at the root, a point at a random leaf (a new
// level), a point or a segment at a random leaf's ancestor (passed down through subdivided children).
// Checked independently of is_valid() as well as by it (the costly checks only at the end):
//   - refusals: exactly the points outside the polygon and the segments leaving it (decided here
//     from the polygon's shape alone) are refused, with std::invalid_argument;
//   - after every operation: refusals, tiling, matched leaf edges, unsplit leaf HEdges;
//   - tiling: the leaves' exact areas are positive and sum to the polygon's shoelace area;
//   - conformity: every directed leaf edge appears once, and is matched by its reverse or lies on
//     the polygon's boundary; no vertex lies inside a leaf edge; no leaf uses a split HEdge;
//   - constraints: each inserted segment is covered by the leaf edges lying on it;
// and at the end, push-pull with a linear function: dB is 0 and push gives it back exactly.
#include "fuzz_support.hpp"

#include "../tests/mesh/conformity.hpp"
#include "penumbra/mesh/push_pull.hpp"

#include <stdexcept>
#include <vector>

using namespace penumbra;
using namespace penumbra::mesh_checks;
using fuzz::Bytes;

namespace {

/// The polygons, on [0, 8]^2, and the open region each one lacks there (for refusals).
struct Shape {
  std::vector<Point_2> polygon;
  /// Is p outside the closed polygon?
  bool (*outside)(const Point_2&);
  /// Does the closed segment ab leave the closed polygon?
  bool (*leaves)(const Point_2&, const Point_2&);
};

bool outside_square(const Point_2&) { return false; } // every lattice point is in [0, 8]^2
bool leaves_square(const Point_2&, const Point_2&) { return false; }
// Triangle (0,0), (8,0), (0,8): x + y <= 8; convex, so a segment leaves iff an endpoint does
bool outside_triangle(const Point_2& p) { return p.x + p.y > 8; }
bool leaves_triangle(const Point_2& a, const Point_2& b) { return outside_triangle(a) || outside_triangle(b); }
// L shape: [0, 8]^2 minus the open quadrant x > 4, y > 4
bool outside_l(const Point_2& p) { return p.x > 4 && p.y > 4; }
bool leaves_l(const Point_2& a, const Point_2& b) { return leaves_l_shape(a, b, 4); }

Shape shape(int kind) {
  switch (kind % 4) {
  case 0:
    return {{{0, 0}, {8, 0}, {8, 8}, {0, 8}}, outside_square, leaves_square};
  case 1:
    return {{{0, 0}, {8, 0}, {0, 8}}, outside_triangle, leaves_triangle};
  case 2:
    return {{{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 8}, {0, 8}}, outside_l, leaves_l};
  default: // collinear vertices on the sides, clockwise
    return {{{0, 0}, {0, 3}, {0, 8}, {5, 8}, {8, 8}, {8, 2}, {8, 0}, {4, 0}}, outside_square, leaves_square};
  }
}

Point_2 lattice(Bytes& in) { return {half(in.u8() % 17), half(in.u8() % 17)}; }

/// The cheap checks after every operation, all of them (O(vertices * leaves)) at the end; and the
/// polygon's area from its own shoelace formula.
void check_structure(const HierarchicalTriangulation& h, const std::vector<Point_2>& poly, bool full) {
  std::string e = conformity_error(h, full);
  FUZZ_CHECK_MSG(e.empty(), e);
  Rational twice = 0;
  for (std::size_t i = 0; i < poly.size(); ++i)
    twice += poly[i].x * poly[(i + 1) % poly.size()].y - poly[i].y * poly[(i + 1) % poly.size()].x;
  FUZZ_CHECK_EQ(h.polygon_area(), Rational(abs(twice) / 2));
}

/// A point of the closed triangle of node n from three weight bytes (at least one positive).
Point_2 in_node(const HierarchicalTriangulation& h, NodeId n, Bytes& in) {
  const auto& c = h.corners(n);
  int w0 = in.u8() % 4, w1 = in.u8() % 4, w2 = in.u8() % 4;
  if (w0 + w1 + w2 == 0) w2 = 1;
  Rational s = w0 + w1 + w2;
  Rational x = (w0 * P(h, c[0]).x + w1 * P(h, c[1]).x + w2 * P(h, c[2]).x) / s;
  Rational y = (w0 * P(h, c[0]).y + w1 * P(h, c[1]).y + w2 * P(h, c[2]).y) / s;
  return {x, y};
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  Shape s = shape(in.u8());
  HierarchicalTriangulation h(s.polygon);
  check_structure(h, s.polygon, true);
  const Provenance grid{ProvenanceKind::grid, {}};
  for (int op = 0; op < 24 && !in.empty(); ++op) {
    std::uint8_t kind = in.u8() % 6;
    if (kind == 0) {
      // A lattice point at the root
      Point_2 p = lattice(in);
      bool refused = false;
      try {
        h.insert_point(p, grid);
      } catch (const std::invalid_argument&) {
        refused = true;
      }
      FUZZ_CHECK_EQ(refused, s.outside(p));
    } else if (kind == 1) {
      // A lattice segment at the root
      Point_2 a = lattice(in), b = lattice(in);
      if (a == b) continue;
      bool refused = false;
      try {
        h.insert_segment(a, b, {ProvenanceKind::event, {static_cast<std::uint32_t>(op)}});
      } catch (const std::invalid_argument&) {
        refused = true;
      }
      FUZZ_CHECK_EQ(refused, s.leaves(a, b));
    } else {
      // At a random leaf (kind 2) or one of its ancestors (kinds 3-5): nothing is refused
      // (the root included); the points are taken in the leaf, or in the ancestor's triangle
      std::vector<NodeId> leaves = h.leaves();
      NodeId leaf = leaves[in.u8() % leaves.size()], n = leaf;
      if (kind >= 3)
        for (int up = in.u8() % 4; up >= 0 && n != h.root(); --up) n = *h.parent(n);
      NodeId from = kind == 5 && n != h.root() ? n : leaf;
      Point_2 a = in_node(h, from, in);
      if (kind == 5) {
        Point_2 b = in_node(h, from, in);
        if (a != b) h.insert_segment(a, b, {ProvenanceKind::event, {static_cast<std::uint32_t>(op)}}, n);
      } else {
        h.insert_point(a, {ProvenanceKind::maximum, {}}, n);
      }
    }
    check_structure(h, s.polygon, false);
  }
  check_structure(h, s.polygon, true);

  // Push-pull: a linear function has no detail, and push rebuilds it at every vertex
  VertexField<Rational> b(h.vertex_count(), 1);
  for (VertexId v = 0; v < h.vertex_count(); ++v) b.at(v, 0) = 3 * P(h, v).x - 2 * P(h, v).y + 1;
  VertexField<Rational> d = delta_from_values(h, b);
  std::vector<NodeId> home = vertex_homes(h);
  for (VertexId v = 0; v < h.vertex_count(); ++v)
    if (home[v] != h.root()) FUZZ_CHECK_EQ(d.at(v, 0), Rational(0));
  FUZZ_CHECK(push(h, d).values == b.values);
  return 0;
}
