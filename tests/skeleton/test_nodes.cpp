// Nodes of the Visibility Skeleton (paper sec. 2, [DDP97]): hand-counted node sets of small
// configurations, invariance under exact motions, exact incidence of every node's line with its
// generators, and an independent check that every free segment is free.
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/skeleton/arcs.hpp"
#include "penumbra/skeleton/check.hpp"
#include "penumbra/skeleton/internal/line_trace.hpp"
#include "penumbra/skeleton/node_finder.hpp"
#include "penumbra/skeleton/internal/tangency.hpp"

#include "support/build_kind.hpp"
#include "support/generators.hpp"
#include "support/obj_transform.hpp"
#include "support/run.hpp"
#include "support/scene_files.hpp"
#include "support/scene_text.hpp"
#include "support/skeleton_summary.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

// Two parallel triangles, T1 in z = 0 and T2 in z = 2, the lower one emitting.
//
// Hand count. Every polygon is a thin triangle, so every vertex is an open fan and every edge a
// boundary edge: tangency holds for any line off the triangle's plane.
// - VV, across the planes: 3 x 3 = 9 lines, each meeting plane z = 0 only at its T1 vertex and
//   z = 2 only at its T2 vertex, so nothing else is met: 9 nodes, extremities null, no tags.
// - VV, in a triangle's plane: the 3 edge lines of each triangle (a triangle has no diagonal): 6,
//   each in the plane of the face it runs along (coplanar_generators) and tangent at its vertices
//   only as a limit (grazing). The other plane is parallel, so nothing blocks them.
// - VEE: a line through a vertex meeting two edges of the other triangle meets two coplanar
//   adjacent edges, so it passes through their common vertex (a VV line) ; meeting an edge of its
//   own triangle puts it in that plane, where the other triangle's edges, parallel to it, are not
//   met. 0.
// - E4: no two edges of a triangle avoid sharing a vertex, so no quadruple of pairwise disjoint
//   edges exists. 0.
// - FvE, FEE: no edge pierces either plane (the planes are parallel). FF: parallel planes. 0.
const char* two_triangles = "mtllib std.mtl\no t1\nusemtl light\nv 0 0 0\nv 4 0 0\nv 0 4 0\nf 1 2 3\n"
                            "o t2\nusemtl white\nv 1 1 2\nv 3 5 2\nv -1 3 2\nf 4 6 5\n";

// A triangle T (z = 3) over a square S (z = 0).
//
// Hand count. Thin polygons again.
// - VV across: 3 x 4 = 12 (each line meets each plane once, at its vertex).
// - VV in S's plane: 4 edges and 2 diagonals; in T's plane: 3 edges. 9 lines, all
//   coplanar_generators and grazing (a diagonal runs over S, in its plane, which never blocks).
// - VEE: a T vertex with two S edges: adjacent ones give a VV line; opposite ones are parallel, so
//   the plane through the vertex and one contains the other's direction and the only candidate
//   is parallel to both (at infinity). An S vertex with two T edges: adjacent, VV. With one edge of
//   its own polygon the line lies in that plane and misses the other's edges. 0.
// - E4: at most two pairwise disjoint edges in S (opposite sides), one in T: no quadruple. 0.
// - Face nodes: parallel planes, nothing pierces either. 0.
// Total 21 VV, 9 of them tagged coplanar_generators and grazing.
const char* triangle_over_square = "mtllib std.mtl\no s\nusemtl white\nv 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf 1 2 3 4\n"
                                   "o t\nusemtl light\nv 1 1 3\nv 3 1 3\nv 2 3 3\nf 5 7 6\n";

// A closed cube [2,4] x [3,5] x [0,2] (six faces, outward) resting on the floor [0,8]^2 (z = 0).
//
// Hand count. Floor corners C1 (0,0), C2 (8,0), C3 (8,8), C4 (0,8); cube bottom vertices b (z = 0)
// lie inside the floor polygon, top vertices t at z = 2.
// - VV in the floor plane: the 8 points C and b have no three collinear (checked slope by slope),
//   so C(8,2) = 28 lines. In-plane faces (floor, cube bottom) never block, the cube's side faces
//   meet the plane only along the bottom edges, whose sheet (bottom face in the plane, side face
//   off it) is grazed, not crossed: all 28 are nodes, coplanar_generators and grazing.
// - VV top-top: 4 top edges and 2 top diagonals, in the top face's plane, tangent at the convex
//   corners as limits: 6, coplanar_generators and grazing.
// - VV top-bottom (4 vertical edges, 8 side diagonals, 4 body diagonals): every such line passes
//   through a bottom vertex b, which lies inside the floor polygon, and leaves the floor's plane
//   there: the free segment ends at the generator b (the line lands on the floor, from above, in
//   front of it). Vertical edges and side diagonals run in side planes and are free above b: 12
//   nodes, lower extremity the floor at b, coplanar_generators (the side planes), grazing (vertices
//   in those planes); a vertical edge line is in two side planes. Body diagonals enter the cube
//   between their generators (behind its faces at b): not nodes. 12.
// - VV floor corner - top vertex: the line C-t is tangent at t iff the ray from t towards C does
//   not point into the cube, i.e. unless both its x and y components point inwards at t. From C1
//   that excludes only t = (4,5,2); from C2 (2,5,2); from C3 (2,3,2); from C4 (4,3,2): 4 x 3 = 12.
//   The cube is convex, so each of these meets it only at t: free, no tags.
// - VEE, E4: a line tangent to the convex cube that meets two of its edges at interior points lies
//   in a face plane, and one meeting two floor edges lies in the floor plane or passes through a
//   floor corner; every candidate is a face-plane or VV line. 0 and 0.
// - FvE: edges piercing a plane strictly inside: for the side face x = 2, the floor edges y = 0 and
//   y = 8 at (2,0,0) and (2,8,0); likewise two for each side face; none for the floor, the bottom
//   and the top (vertical cube edges end on those planes). Lines from a piercing point to the side
//   face's two bottom vertices lie in the floor plane and hold both: the VV bottom edge line. To its
//   two top vertices: 2 x 2 = 4 per side face, 16 in all, each tangent at its top vertex as a limit
//   (grazing); the ones running over the face graze it and the vertical edge they cross.
// - FEE: the two piercing points of a side face span its bottom edge line: VV. 0.
// - FF: intersections of non-parallel face planes meeting both faces are cube edge lines. Top and
//   bottom edges hold two vertices on their free segment: VV. A vertical edge line ends at b on the
//   floor, so b is on its free segment as a generator at the extremity: VV (above). 0.
// Total 58 VV + 16 FvE = 74; coplanar_generators 46 (the 34 in-plane lines, the 12 top-bottom),
// grazing 62 (the 28 + 6 in-plane, the 12 top-bottom, the 16 FvE).
std::string cube_on_floor() {
  return "mtllib std.mtl\no floor\nusemtl white\nv 0 0 0\nv 8 0 0\nv 8 8 0\nv 0 8 0\nf 1 2 3 4\n"
         "o cube\nusemtl light\n"
         "v 2 3 0\nv 4 3 0\nv 4 5 0\nv 2 5 0\nv 2 3 2\nv 4 3 2\nv 4 5 2\nv 2 5 2\n"
         "f 5 8 7 6\nf 9 10 11 12\nf 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\nf 8 5 9 12\n";
}

struct Built {
  Scene scene;
  Adjacency adjacency;
  std::unique_ptr<SkeletonScene> skeleton;
  SkeletonNodes nodes;
};

/// The reference finder: every face tested for every line, without the BVH or its filter.
NodeFinderOptions all_faces_options() {
  NodeFinderOptions o;
  o.use_bvh = false;
  return o;
}

std::unique_ptr<Built> build(const std::string& obj, const NodeFinderOptions& options = {},
                             const MtlResolver& mtl = standard_mtl()) {
  auto b = std::make_unique<Built>();
  LoadResult loaded = load_obj_text(obj, "test.obj", mtl);
  for (const Diagnostic& d : loaded.diagnostics) UNSCOPED_INFO(format(d));
  REQUIRE(loaded.scene.has_value());
  b->scene = std::move(*loaded.scene);
  b->adjacency = Adjacency::build(b->scene);
  b->skeleton = std::make_unique<SkeletonScene>(b->scene, b->adjacency);
  b->nodes = SkeletonNodes::find(*b->skeleton, options);
  return b;
}

std::string describe(const NodeCounts& c) {
  std::ostringstream os;
  for (NodeType t : all_node_types) os << to_string(t) << ' ' << c[t] << ' ';
  for (Degeneracy d : DegeneracyCounts::all())
    if (c.by_tag[d]) os << to_string(d) << ' ' << c.by_tag[d] << ' ';
  return os.str();
}

QuadraticPoint_3 at(const Node& n, const QuadraticNumber& t) { return n.point + t * n.direction; }

/// Independent check of one node: its line passes through its generators exactly, and no polygon
/// is crossed at an interior point of its free segment (convex polygons: strictly left of every
/// side, about the normal); the extremities are hit where they are said to be.
void check_node(const Built& b, const Node& n) {
  const SkeletonScene& s = *b.skeleton;
  INFO("node " << to_string(n.type));
  for (std::size_t i = 0; i < n.vertices.size(); ++i) {
    QuadraticPoint_3 p = lift(s.point(n.vertices[i]));
    REQUIRE(cross(p - n.point, n.direction).is_zero());
    REQUIRE(at(n, n.vertex_t[i]) == p);
  }
  for (std::size_t i = 0; i < n.edges.size(); ++i) {
    const SkeletonEdge& e = s.edges()[static_cast<std::size_t>(n.edges[i])];
    QuadraticPoint_3 a = lift(s.point(e.v0)), x = at(n, n.edge_t[i]);
    QuadraticVector_3 ab = lift(s.point(e.v1) - s.point(e.v0));
    REQUIRE(cross(x - a, ab).is_zero());
    REQUIRE((compare(dot(x - a, ab), QuadraticNumber(0)) > 0));
    REQUIRE((compare(dot(x - a, ab), dot(ab, ab)) < 0));
  }
  for (int f : n.faces) {
    const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
    REQUIRE(sign_of(dot(lift(face.normal), n.direction)) == Sign::zero);
    REQUIRE(sign_of(dot(lift(face.normal), n.point - lift(face.origin))) == Sign::zero);
  }
  REQUIRE(n.vertices.size() * 2 + n.edges.size() + n.faces.size() * 2 >= 4);
  // Free: brute force over all polygons
  for (std::size_t f = 0; f < s.faces().size(); ++f) {
    const SkeletonFace& face = s.faces()[f];
    QuadraticVector_3 nrm = lift(face.normal);
    QuadraticNumber s1 = dot(nrm, n.direction);
    if (sign_of(s1) == Sign::zero) continue; // parallel or in the plane: never blocks
    QuadraticNumber t = -dot(nrm, n.point - lift(face.origin)) / s1;
    QuadraticPoint_3 x = at(n, t);
    bool strictly_inside = true, closed_inside = true;
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      QuadraticPoint_3 a = lift(s.point(face.vertices[i])),
                       c = lift(s.point(face.vertices[(i + 1) % face.vertices.size()]));
      Sign side = sign_of(dot(cross(c - a, x - a), nrm));
      strictly_inside = strictly_inside && side == Sign::positive;
      closed_inside = closed_inside && side != Sign::negative;
    }
    bool in_open = (!n.lo.t || compare(t, *n.lo.t) > 0) && (!n.hi.t || compare(t, *n.hi.t) < 0);
    INFO("polygon " << f);
    REQUIRE(!(in_open && strictly_inside));
    // (Left of every side is the interior only for convex faces: extremities checked on those)
    bool convex = true;
    for (std::size_t i = 0; i < face.vertices.size(); ++i) {
      std::size_t m = face.vertices.size();
      const Point_3 &p0 = s.point(face.vertices[i]), &p1 = s.point(face.vertices[(i + 1) % m]),
                    &p2 = s.point(face.vertices[(i + 2) % m]);
      convex = convex && sgn(dot(cross(p1 - p0, p2 - p1), face.normal)) >= 0;
    }
    if (convex && static_cast<int>(f) == n.lo.polygon && n.lo.t && *n.lo.t == t) REQUIRE(closed_inside);
    if (convex && static_cast<int>(f) == n.hi.polygon && n.hi.t && *n.hi.t == t) REQUIRE(closed_inside);
  }
  REQUIRE((n.lo.polygon < 0) == !n.lo.t.has_value());
  REQUIRE((n.hi.polygon < 0) == !n.hi.t.has_value());
}

void check_all(const Built& b) {
  std::ostringstream why;
  REQUIRE(b.skeleton->is_valid(&why));
  REQUIRE(b.nodes.is_valid(&why));
  INFO(why.str());
  // (Under ASan every third node: the brute-force check dominates there)
  const std::size_t stride = sanitized_build ? 3 : 1;
  for (std::size_t i = 0; i < b.nodes.nodes().size(); i += stride) check_node(b, b.nodes.nodes()[i]);
}

std::string cornell_text() { return slurp(source_path("scenes/cornell_box.obj")); }

const MtlResolver& scenes_mtl() {
  static const MtlResolver r = [](const std::string& name) -> std::optional<std::string> {
    return slurp(source_path("scenes/" + name));
  };
  return r;
}

const MtlResolver& degenerate_mtl() {
  static const MtlResolver r = [](const std::string& name) -> std::optional<std::string> {
    return slurp(source_path("degenerate_scenes/" + name));
  };
  return r;
}

/// The same arcs (supports, end nodes, traced lines, extremities, tags) in the same order.
void require_same_arcs(const SkeletonArcs& a, const SkeletonArcs& b) {
  REQUIRE(a.arcs().size() == b.arcs().size());
  for (std::size_t i = 0; i < a.arcs().size(); ++i) {
    const Arc &x = a.arcs()[i], &y = b.arcs()[i];
    CHECK(x.support == y.support);
    CHECK(x.nodes == y.nodes);
    CHECK(x.point == y.point);
    CHECK(x.direction == y.direction);
    CHECK(x.extremities == y.extremities);
    CHECK(x.tags == y.tags);
  }
}

/// The same nodes (types, generators, extremities) in the same order.
void require_same_nodes(const SkeletonNodes& a, const SkeletonNodes& b) {
  REQUIRE(a.nodes().size() == b.nodes().size());
  for (std::size_t i = 0; i < a.nodes().size(); ++i) {
    const Node &x = a.nodes()[i], &y = b.nodes()[i];
    REQUIRE(x.type == y.type);
    REQUIRE(x.vertices == y.vertices);
    REQUIRE(x.edges == y.edges);
    REQUIRE(x.faces == y.faces);
    REQUIRE(x.lo.polygon == y.lo.polygon);
    REQUIRE(x.hi.polygon == y.hi.polygon);
  }
}

/// The hand count of a scene: nodes by type (VV, VEE, E4, FvE, FEE, FF) and two tag counts.
void expect_counts(const Built& b, const std::array<std::uint64_t, node_type_count>& by_type, std::uint64_t coplanar,
                   std::uint64_t grazing) {
  const NodeCounts& c = b.nodes.counts();
  INFO(describe(c));
  CHECK(c.by_type == by_type);
  CHECK(c.by_tag[Degeneracy::coplanar_generators] == coplanar);
  CHECK(c.by_tag[Degeneracy::grazing] == grazing);
  CHECK(c.e4_infinite_families == 0);
  check_all(b);
}

} // namespace

namespace {

// Arcs (skeleton/arcs.hpp): hand counts, the strict checker where every contact is tangent, lines
// sampled inside every pencil arc, invariance of the counts.

SkeletonArcs arcs_of(const Built& b) { return SkeletonArcs::build(*b.skeleton, b.nodes); }

/// The strict checker (catalogue and extremity rules as violations): nothing to report.
void require_strict(const Built& b, const SkeletonArcs& arcs) {
  std::vector<std::string> v = check_arcs(*b.skeleton, b.nodes, arcs);
  std::ostringstream all;
  for (const std::string& s : v) all << s << '\n';
  INFO(all.str());
  REQUIRE(v.empty());
}

/// Lines strictly inside each pencil arc (EV, Fv, FE), between its end nodes' directions and the
/// traced one, traced exactly without the BVH: the support's generators are contacts on a free
/// segment, and the extremities are the arc's. A node missing inside an arc shows here. Returns the
/// first disagreement, described.
/// Lines strictly inside an EEE arc: at rationals between the end nodes' (quadratic) parameters on
/// the first edge and the arc's own line, the line through that point and the other two edges.
std::optional<std::string> regulus_mismatch(const Built& b, const Arc& a, std::size_t i, int per_arc) {
  const SkeletonScene& s = *b.skeleton;
  std::array<Point_3, 3> p;
  std::array<Vector_3, 3> u;
  for (std::size_t k = 0; k < 3; ++k) {
    const SkeletonEdge& e = s.edges()[static_cast<std::size_t>(a.support.edges[k])];
    p[k] = s.point(e.v0);
    u[k] = s.point(e.v1) - p[k];
  }
  auto param = [&](const auto& point, const auto& d) { // where the line meets the first edge
    auto du = cross(lift(u[0]), d);
    return QuadraticNumber(dot(cross(point - lift(p[0]), d), du) / dot(du, du));
  };
  QuadraticNumber mid = param(lift(a.point), lift(a.direction));
  std::array<QuadraticNumber, 2> end;
  for (std::size_t k = 0; k < 2; ++k) {
    const Node& n = b.nodes.nodes()[static_cast<std::size_t>(a.nodes[k])];
    end[k] = param(n.point, n.direction);
  }
  if (compare(end[0], end[1]) > 0) std::swap(end[0], end[1]);
  std::string what = "arc " + std::to_string(i) + " " + to_string(a.support);
  if (!(compare(end[0], mid) < 0 && compare(mid, end[1]) < 0)) return what + ": its line is not between its end nodes";
  for (int k = 0; k < per_arc; ++k) {
    // Alternately below and above the arc's line, halving towards the end nodes each round
    QuadraticNumber lo = k % 2 ? mid : end[0], hi = k % 2 ? end[1] : mid;
    Rational t = rational_between(lo, hi);
    for (int r = 0; r < k / 2; ++r) {
      (k % 2 ? lo : hi) = QuadraticNumber(t);
      t = rational_between(lo, hi);
    }
    Point_3 x = p[0] + t * u[0];
    Vector_3 d = cross(cross(p[1] - x, u[1]), cross(p[2] - x, u[2]));
    if (d.is_zero() || cross(d, u[1]).is_zero() || cross(d, u[2]).is_zero()) continue;
    std::array<Rational, 3> ts{Rational(0), Rational(0), Rational(0)};
    for (std::size_t e = 1; e < 3; ++e) {
      Vector_3 du = cross(d, u[e]);
      ts[e] = dot(cross(p[e] - x, u[e]), du) / dot(du, du);
    }
    TraceResult<Rational> r = trace_line(s, TraceLine<Rational>{x, d}, *std::min_element(ts.begin(), ts.end()),
                                         *std::max_element(ts.begin(), ts.end()), {}, {}, false);
    std::string at = what + ", sample " + std::to_string(k) + ": ";
    if (r.blocked) return at + "blocked";
    for (int e : a.support.edges)
      if (!std::binary_search(r.edges.begin(), r.edges.end(), e)) return at + "misses edge " + std::to_string(e);
    std::array<int, 2> ext{std::min(r.extremity_lo, r.extremity_hi), std::max(r.extremity_lo, r.extremity_hi)};
    if (ext != a.extremities)
      return at + "extremities " + std::to_string(ext[0]) + ", " + std::to_string(ext[1]) + " instead of " +
             std::to_string(a.extremities[0]) + ", " + std::to_string(a.extremities[1]);
  }
  return std::nullopt;
}

/// Lines strictly inside every arc (pencils: EV, Fv, FE; reguli: EEE) have its generators as
/// tangent contacts and its extremities: a node missing inside an arc shows here.
std::optional<std::string> pencil_mismatch(const Built& b, const SkeletonArcs& arcs, int per_arc) {
  const SkeletonScene& s = *b.skeleton;
  for (std::size_t i = 0; i < arcs.arcs().size(); ++i) {
    const Arc& a = arcs.arcs()[i];
    if (a.support.type == ArcType::EEE) {
      if (std::optional<std::string> m = regulus_mismatch(b, a, i, per_arc)) return m;
      continue;
    }
    Vector_3 nrm;
    if (a.support.type == ArcType::EV) {
      const SkeletonEdge& e = s.edges()[static_cast<std::size_t>(a.support.edges[0])];
      nrm = cross(s.point(e.v0) - a.point, s.point(e.v1) - a.point);
    } else {
      nrm = s.faces()[static_cast<std::size_t>(a.support.plane)].normal;
    }
    auto turn = [&](const Vector_3& x, const Vector_3& y) { return sgn(dot(nrm, cross(x, y))); };
    std::array<Vector_3, 2> end;
    for (std::size_t k = 0; k < 2; ++k) {
      const QuadraticVector_3& q = b.nodes.nodes()[static_cast<std::size_t>(a.nodes[k])].direction;
      end[k] = Vector_3{q.x.rational_part(), q.y.rational_part(), q.z.rational_part()};
    }
    if (turn(end[0], a.direction) < 0) end[0] = Rational(-1) * end[0];
    if (turn(a.direction, end[1]) < 0) end[1] = Rational(-1) * end[1];
    std::string what = "arc " + std::to_string(i) + " " + to_string(a.support);
    if (turn(end[0], a.direction) <= 0 || turn(a.direction, end[1]) <= 0) return what + ": end nodes not on both sides";
    for (int k = 0; k < per_arc; ++k) {
      int x = 1 + k % 5, y = 1 + (3 * k) % 7;
      Vector_3 d = k % 2 == 0 ? Rational(x) * end[0] + Rational(y) * a.direction
                              : Rational(x) * a.direction + Rational(y) * end[1];
      Rational hi(0);
      if (a.support.type == ArcType::EV) {
        const SkeletonEdge& e = s.edges()[static_cast<std::size_t>(a.support.edges[0])];
        Vector_3 u = s.point(e.v1) - s.point(e.v0), du = cross(d, u);
        hi = dot(cross(s.point(e.v0) - a.point, u), du) / dot(du, du);
      }
      TraceResult<Rational> r = trace_line(*b.skeleton, TraceLine<Rational>{a.point, d}, Rational(0), hi, {}, {}, false);
      std::string at = what + ", sample " + std::to_string(k) + " (direction " + to_string(Point_3{0, 0, 0} + d) + "): ";
      if (r.blocked) return at + "blocked";
      if (a.support.vertex >= 0 && !std::binary_search(r.vertices.begin(), r.vertices.end(), a.support.vertex))
        return at + "misses the vertex";
      if (a.support.edges[0] >= 0 && !std::binary_search(r.edges.begin(), r.edges.end(), a.support.edges[0]))
        return at + "misses the edge";
      std::array<int, 2> ext{std::min(r.extremity_lo, r.extremity_hi), std::max(r.extremity_lo, r.extremity_hi)};
      if (ext != a.extremities)
        return at + "extremities " + std::to_string(ext[0]) + ", " + std::to_string(ext[1]) + " instead of " +
               std::to_string(a.extremities[0]) + ", " + std::to_string(a.extremities[1]);
    }
  }
  return std::nullopt;
}

void sample_pencil_arcs(const Built& b, const SkeletonArcs& arcs, int per_arc) {
  std::optional<std::string> m = pencil_mismatch(b, arcs, per_arc);
  INFO(m.value_or(""));
  REQUIRE(!m);
}

/// The whole scene's arcs: the strict checker finds no violation and no gap, and lines sampled inside
/// every pencil arc agree with it.
void require_clean_arcs(const Built& b) {
  SkeletonArcs arcs = arcs_of(b);
  std::vector<std::string> gaps;
  std::vector<std::string> violations = check_arcs(*b.skeleton, b.nodes, arcs, &gaps);
  INFO(violations.size() << " violations; " << gaps.size() << " gaps");
  CHECK(violations.empty());
  CHECK(gaps.empty());
  sample_pencil_arcs(b, arcs, sanitized_build ? 1 : 4);
}

std::string describe(const ArcCounts& c) {
  std::ostringstream os;
  for (ArcType t : all_arc_types) os << to_string(t) << ' ' << c[t] << ' ';
  for (Degeneracy d : DegeneracyCounts::all())
    if (c.by_tag[d] > 0) os << to_string(d) << ' ' << c.by_tag[d] << ' ';
  return os.str();
}

void require_same_arc_counts(const ArcCounts& a, const ArcCounts& b) {
  INFO(describe(a) << "\nvs\n" << describe(b));
  REQUIRE(a.by_type == b.by_type);
  for (Degeneracy d : DegeneracyCounts::all()) REQUIRE(a.by_tag[d] == b.by_tag[d]);
}

/// Triangles in separate slabs of z (apart, so every contact is tangent), on a small lattice.
rc::Gen<std::string> separated_triangles(int count) {
  return rc::gen::exec([count] {
    std::ostringstream obj;
    obj << "mtllib std.mtl\n";
    for (int i = 0; i < count; ++i) {
      auto tri = *rc::gen::suchThat(rc::gen::tuple(lattice_point(3), lattice_point(3), lattice_point(3)),
                                    [](const std::tuple<Point_3, Point_3, Point_3>& t) {
                                      return !collinear(std::get<0>(t), std::get<1>(t), std::get<2>(t));
                                    });
      obj << "o t" << i << "\nusemtl " << (i == 0 ? "light" : "white") << "\n";
      for (const Point_3& p : {std::get<0>(tri), std::get<1>(tri), std::get<2>(tri)}) {
        double z = 2 * i + (to_real(p.z) + 3) / 8; // in [2i, 2i + 3/4], printed exactly
        obj << "v " << to_string(p.x) << ' ' << to_string(p.y) << ' ' << z << "\n";
      }
      obj << "f -3 -2 -1\n";
    }
    return obj.str();
  });
}

} // namespace

TEST_CASE("two parallel triangles: 15 VV nodes, nothing else", "[skeleton][nodes]") {
  auto b = build(two_triangles);
  expect_counts(*b, {15, 0, 0, 0, 0, 0}, 6, 6);
  for (const Node& n : b->nodes.nodes()) {
    CHECK(n.lo.polygon == -1);
    CHECK(n.hi.polygon == -1);
  }
}

TEST_CASE("triangle over a square: 21 VV nodes", "[skeleton][nodes]") {
  expect_counts(*build(triangle_over_square), {21, 0, 0, 0, 0, 0}, 9, 9);
}

TEST_CASE("cube on a floor: 58 VV, 16 FvE", "[skeleton][nodes][degenerate]") {
  auto b = build(cube_on_floor());
  expect_counts(*b, {58, 0, 0, 16, 0, 0}, 46, 62);
  // The 12 top-bottom lines land on the floor at their bottom vertex (scene vertices 4-7; tops 8-11)
  std::size_t landing = 0;
  for (const Node& n : b->nodes.nodes()) {
    bool top_bottom = n.vertices.size() == 2 && n.vertices[0] >= 4 && n.vertices[0] < 8 && n.vertices[1] >= 8;
    INFO("vertices " << n.vertices[0]);
    CHECK(top_bottom == (n.lo.at_generator || n.hi.at_generator));
    if (!top_bottom) continue;
    ++landing;
    const NodeExtremity& end = n.lo.at_generator ? n.lo : n.hi;
    const NodeExtremity& open = n.lo.at_generator ? n.hi : n.lo;
    CHECK(end.polygon == 0);
    REQUIRE(end.t.has_value());
    CHECK(*end.t == n.vertex_t[0]); // at the bottom vertex
    CHECK(open.polygon == -1);
  }
  CHECK(landing == 12);
  CHECK(b->nodes.counts().at_generator == 12);
}

TEST_CASE("tangency at a cube corner and along a boundary edge", "[skeleton][tangency]") {
  auto b = build(cube_on_floor());
  const SkeletonScene& s = *b->skeleton;
  // Vertex (2,3,2) is scene vertex 8: lines into the cube cross, lines outside touch, lines along
  // its edges or in its faces' planes graze
  REQUIRE(s.point(8) == Point_3{2, 3, 2});
  CHECK(vertex_tangency(s, 8, Vector_3{1, 1, -1}) == Tangency::crossing);
  CHECK(vertex_tangency(s, 8, Vector_3{-1, -1, 1}) == Tangency::crossing); // the opposite ray enters
  CHECK(vertex_tangency(s, 8, Vector_3{1, 1, 1}) == Tangency::tangent);    // over the corner
  CHECK(vertex_tangency(s, 8, Vector_3{1, -1, 1}) == Tangency::tangent);
  CHECK(vertex_tangency(s, 8, Vector_3{1, 0, 0}) == Tangency::grazing);
  CHECK(vertex_tangency(s, 8, Vector_3{1, 1, 0}) == Tangency::grazing);
  // A floor corner is an open fan: never crossed
  REQUIRE(s.point(0) == Point_3{0, 0, 0});
  CHECK(vertex_tangency(s, 0, Vector_3{1, 1, 1}) == Tangency::tangent);
  CHECK(vertex_tangency(s, 0, Vector_3{1, 1, 0}) == Tangency::grazing);
  // The cube's top edge from (2,3,2) to (4,3,2): silhouette iff the plane through the line and the
  // edge leaves both faces (top z = 2, side y = 3) on one side
  int top = s.edge_between(8, 9);
  REQUIRE(top >= 0);
  CHECK(edge_tangency(s, top, Vector_3{0, 1, 1}) == Tangency::tangent);   // over the edge, outside
  CHECK(edge_tangency(s, top, Vector_3{0, 1, -1}) == Tangency::crossing); // into the cube
  CHECK(edge_tangency(s, top, Vector_3{0, 1, 0}) == Tangency::grazing);   // in the top plane
  // The floor's edges are boundary edges of a thin polygon
  int floor_edge = s.edge_between(0, 1);
  REQUIRE(floor_edge >= 0);
  CHECK(edge_tangency(s, floor_edge, Vector_3{0, 1, 1}) == Tangency::tangent);
  CHECK(edge_tangency(s, floor_edge, Vector_3{0, -1, 1}) == Tangency::tangent);
}

/// An axis-aligned box [lo, hi] facing outward, as OBJ text (negative indices).
std::string box_obj(const std::string& name, const std::string& material, std::array<int, 3> lo, std::array<int, 3> hi,
                    bool inward = false) {
  std::ostringstream o;
  o << "o " << name << "\nusemtl " << material << "\n";
  auto v = [&](int x, int y, int z) { o << "v " << (x ? hi[0] : lo[0]) << ' ' << (y ? hi[1] : lo[1]) << ' ' << (z ? hi[2] : lo[2]) << "\n"; };
  // Counter-clockwise seen from outside: x-, x+, y-, y+, z-, z+
  const int faces[6][4][3] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
                              {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
                              {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
  for (const auto& f : faces) {
    for (const auto& c : f) v(c[0], c[1], c[2]);
    o << (inward ? "f -1 -2 -3 -4\n" : "f -4 -3 -2 -1\n");
  }
  return o.str();
}

TEST_CASE("a chair's back on its seat, sharing the seat's front edge: each object's sheet is closed", "[skeleton][tangency]") {
  // Seat [0,4] x [0,2] x [0,4]; back [0,4] x [2,6] x [3,4] standing on it, flush with the front
  // z = 4. The front edge y = 2, z = 4 has four faces (two per box), so the corner (0,2,4) is a
  // corner of both boxes: the seat's cone x >= 0, y <= 2, z <= 4 and the back's x >= 0, y >= 2,
  // z <= 4. Lines into either cone cross there; a line coming from outside both lands there.
  // (Found on the furnished room, whose chair is built this way: with the four-face edge left
  // unpaired, both sheets were open and lines through the corner ran on through the back.)
  std::string obj = "mtllib std.mtl\n" + box_obj("seat", "light", {0, 0, 0}, {4, 2, 4}) + box_obj("back", "white", {0, 2, 3}, {4, 6, 4});
  auto b = build(obj);
  const SkeletonScene& s = *b->skeleton;
  int v = -1, w = -1;
  for (std::size_t i = 0; i < s.vertices().size(); ++i) {
    if (s.point(static_cast<int>(i)) == Point_3{0, 2, 4} && !s.vertices()[i].faces.empty()) v = static_cast<int>(i);
    if (s.point(static_cast<int>(i)) == Point_3{4, 2, 4} && !s.vertices()[i].faces.empty()) w = static_cast<int>(i);
  }
  REQUIRE(v >= 0);
  REQUIRE(w >= 0);
  const SkeletonVertex& sv = s.vertices()[static_cast<std::size_t>(v)];
  CHECK(sv.faces.size() == 6);
  REQUIRE(sv.fans.size() == 2);
  for (const VertexFan& fan : sv.fans) {
    CHECK(fan.faces.size() == 3);
    CHECK(fan.closed);
    CHECK(fan.convex);
  }
  CHECK(vertex_tangency(s, v, Vector_3{1, 1, -1}) == Tangency::crossing);  // into the back
  CHECK(vertex_tangency(s, v, Vector_3{1, -1, -1}) == Tangency::crossing); // into the seat
  CHECK(vertex_tangency(s, v, Vector_3{1, 1, 1}) == Tangency::tangent);    // in front of both
  CHECK(vertex_tangency(s, v, Vector_3{1, 0, -1}) == Tangency::grazing);   // between them, y = 2
  // Landing: the ray towards the span must run outside both corners. From below the seat's top
  // plane but in front of its side x = 0, a line meets the corner and enters the back
  CHECK(lands_from(s, v, true, Vector_3{-1, -1, 1}));
  CHECK(!lands_from(s, v, true, Vector_3{1, 1, -1}));  // the span inside the back
  CHECK(!lands_from(s, v, true, Vector_3{1, -1, -1})); // the span inside the seat
  // The front edge: one wedge per box
  int e = s.edge_between(v, w);
  REQUIRE(e >= 0);
  CHECK(s.edges()[static_cast<std::size_t>(e)].faces.size() == 4);
  CHECK(edge_tangency(s, e, Vector_3{0, -1, 1}) == Tangency::crossing); // the opposite ray enters the back
  CHECK(lands_from(s, e, false, Vector_3{0, -1, 1}));
  CHECK(lands_from(s, e, false, Vector_3{0, 1, 1}));
  CHECK(!lands_from(s, e, false, Vector_3{0, 1, -1}));  // inside the back
  CHECK(!lands_from(s, e, false, Vector_3{0, -1, -1})); // inside the seat
  // Traced: from (-1, 1, 5) through the corner the free segment ends at it, a generator there
  TraceLine<Rational> line{Point_3{-1, 1, 5}, Vector_3{1, 1, -1}};
  TraceResult<Rational> r = trace_line(s, line, Rational(0), Rational(1), {}, {}, false);
  CHECK(!r.blocked);
  REQUIRE(r.hi.has_value());
  CHECK(*r.hi == Rational(1));
  CHECK(r.hi_at_generator);
  CHECK(std::binary_search(r.vertices.begin(), r.vertices.end(), v));
  // The whole scene: the checker passes and lines sampled inside every pencil arc agree with it
  require_clean_arcs(*b);
}

TEST_CASE("two closed rooms side by side: lines between them, outside both, are complete", "[skeleton][arcs]") {
  // Rooms [0,2]^3 and [3,5] x [0,2] x [0,2] facing inward. Lines through a corner of each, in the
  // gap between them, touch both from outside. Sliding one end along a room edge at its corner that
  // such a line crosses into the room: the line lands on the edge from in front of both its faces,
  // but runs into the room and out through its third face at once, so that swath has no arc (the
  // catalogue rule at a room's corner). Both rooms see nothing of each other.
  std::string obj = "mtllib std.mtl\n" + box_obj("a", "light", {0, 0, 0}, {2, 2, 2}, true) +
                    box_obj("b", "white", {3, 0, 0}, {5, 2, 2}, true);
  auto b = build(obj);
  const SkeletonScene& s = *b->skeleton;
  for (std::size_t f = 0; f < 6; ++f) // inward: the other corners in front of every face
    CHECK(sgn(dot(s.faces()[f].normal, Point_3{1, 1, 1} - s.faces()[f].origin)) > 0);
  SkeletonArcs arcs = arcs_of(*b);
  std::vector<std::string> gaps;
  std::vector<std::string> violations = check_arcs(s, b->nodes, arcs, &gaps);
  std::ostringstream all;
  for (const std::string& x : violations) all << x << '\n';
  for (const std::string& x : gaps) all << "gap: " << x << '\n';
  INFO(all.str());
  CHECK(violations.empty());
  CHECK(gaps.empty());
  // No arc links a polygon of one room with one of the other
  for (int p = 0; p < 6; ++p)
    for (const auto& [q, list] : arcs.polygon_links(p)) CHECK(q < 6);
  // Lines from a's corner (2, 0, 2) to b's corner (3, 2, 0) run outside both: a node, free to infinity
  bool found = false;
  for (const Node& n : b->nodes.nodes()) {
    if (n.type != NodeType::VV || n.vertices.size() != 2) continue;
    if (s.point(n.vertices[0]) == Point_3{2, 0, 2} && s.point(n.vertices[1]) == Point_3{3, 2, 0}) {
      found = true;
      CHECK(n.lo.polygon == -1);
      CHECK(n.hi.polygon == -1);
    }
  }
  CHECK(found);
  sample_pencil_arcs(*b, arcs, sanitized_build ? 1 : 4);
}

TEST_CASE("a scene inside an outward closed box: the skeleton faces the box inward, as a room", "[skeleton][nodes]") {
  // Outer box [0,4]^3 facing outward (from inside one sees its backs), a box [1,3]^3 inside it. The
  // line through the inner corner (3,3,1) and the outer corner (4,4,0), direction (1,1,-1), leaves
  // the inner box's cone x <= 3, y <= 3, z >= 1 (in front of its faces x+, y+, z-) and meets the outer
  // corner from inside, where it crosses the outer box's sheet: its free segment ends at both
  // corners, a VV node landing at both. (Before the outer box was faced inward a line never landed
  // behind a face, so this line was no node, and the extremity of lines sliding across the outer
  // box's edges changed inside arcs: box_in_box and box_in_box_resting sampled wrong.)
  auto count_hollow = [](const std::string& obj) { return build(obj)->skeleton->hollow_objects().size(); };
  CHECK(count_hollow("mtllib std.mtl\n" + box_obj("alone", "light", {0, 0, 0}, {4, 4, 4})) == 0); // nothing inside
  CHECK(count_hollow("mtllib std.mtl\n" + box_obj("room", "white", {0, 0, 0}, {4, 4, 4}, true) +
                     box_obj("inner", "light", {1, 1, 1}, {3, 3, 3})) == 0); // a room already faces inward
  CHECK(count_hollow("mtllib std.mtl\n" + box_obj("a", "white", {0, 0, 0}, {1, 1, 1}) +
                     box_obj("b", "light", {2, 0, 0}, {3, 1, 1})) == 0); // side by side, neither inside
  std::string obj = "mtllib std.mtl\n" + box_obj("outer", "white", {0, 0, 0}, {4, 4, 4}) +
                    box_obj("inner", "light", {1, 1, 1}, {3, 3, 3});
  auto b = build(obj);
  const SkeletonScene& s = *b->skeleton;
  REQUIRE(s.hollow_objects() == std::vector<int>{0});
  for (std::size_t f = 0; f < s.faces().size(); ++f) {
    const Polygon& poly = s.scene().polygons[f];
    const SkeletonFace& face = s.faces()[f];
    bool outer = poly.object == 0;
    CHECK(face.reversed == outer);
    CHECK(face.normal == (outer ? -poly.normal : poly.normal));
    std::vector<int> order = poly.vertices;
    if (outer) std::reverse(order.begin(), order.end());
    CHECK(face.vertices == order);
    if (outer) // the centre is in front of every wall, as in a room
      CHECK(sgn(dot(face.normal, Point_3{2, 2, 2} - face.origin)) > 0);
  }
  REQUIRE(s.is_valid());
  int v = -1, w = -1;
  for (std::size_t i = 0; i < s.vertices().size(); ++i) {
    if (s.vertices()[i].faces.empty()) continue;
    if (s.point(static_cast<int>(i)) == Point_3{3, 3, 1}) v = static_cast<int>(i);
    if (s.point(static_cast<int>(i)) == Point_3{4, 4, 0}) w = static_cast<int>(i);
  }
  REQUIRE(v >= 0);
  REQUIRE(w >= 0);
  CHECK(lands_from(s, w, true, Vector_3{-1, -1, 1})); // the span runs from the corner into the box
  bool found = false;
  for (const Node& n : b->nodes.nodes()) {
    if (n.type != NodeType::VV || n.vertices != std::vector<int>{std::min(v, w), std::max(v, w)}) continue;
    found = true;
    CHECK(n.lo.at_generator);
    CHECK(n.hi.at_generator);
    std::set<int> ends{n.lo.polygon, n.hi.polygon};
    CHECK(std::count_if(ends.begin(), ends.end(), [&](int q) { return q >= 0 && s.scene().polygons[static_cast<std::size_t>(q)].object == 0; }) == 1);
    CHECK(std::count_if(ends.begin(), ends.end(), [&](int q) { return q >= 0 && s.scene().polygons[static_cast<std::size_t>(q)].object == 1; }) == 1);
  }
  CHECK(found);
  require_clean_arcs(*b);
}

TEST_CASE("two furnished rooms: the enclosure pruning changes no node", "[skeleton][nodes]") {
  // Rooms [0,4]^3 and [5,9] x [0,4] x [0,4] facing inward, each with a box standing on its floor
  // and one floating; the light floats in the first. Pruning candidates between one room's inside
  // and the other must drop only lines that are blocked anyway: the same nodes as without it.
  std::string obj = "mtllib std.mtl\n" + box_obj("room_a", "white", {0, 0, 0}, {4, 4, 4}, true) +
                    box_obj("stand_a", "white", {1, 0, 1}, {2, 1, 3}) + box_obj("light", "light", {2, 2, 2}, {3, 3, 3}) +
                    box_obj("room_b", "white", {5, 0, 0}, {9, 4, 4}, true) +
                    box_obj("stand_b", "white", {6, 0, 2}, {8, 2, 3}) + box_obj("float_b", "white", {7, 2, 1}, {8, 3, 2});
  NodeFinderOptions reference;
  reference.enclosures = false;
  reference.e4 = !sanitized_build;
  NodeFinderOptions pruned = reference;
  pruned.enclosures = true;
  auto a = build(obj, reference);
  auto b = build(obj, pruned);
  INFO(describe(a->nodes.counts()));
  require_same_nodes(a->nodes, b->nodes);
  CHECK(a->nodes.counts()[NodeType::VV] > 0);
  INFO("lines traced " << a->nodes.counts().lines_traced << " without, " << b->nodes.counts().lines_traced << " with");
  CHECK(b->nodes.counts().lines_traced < a->nodes.counts().lines_traced); // it does drop candidates
}

TEST_CASE("an FF node through a vertex where its line lands: the exact re-trace accepts it", "[skeleton][nodes][degenerate]") {
  // A wheel x = 1.4 standing on the ground y = 0, and a roof whose plane meets the wheel's plane in
  // the line through the wheel's ground vertex (1.4, 0, 1.5) with direction (0, 2, -3): the line
  // rises from the ground at that vertex, through the wheel's face, to the roof. The node's free
  // segment starts at its vertex generator, so a re-trace of that point alone is blocked by the
  // ground: the checker must trace the span that joins the faces' extents, as the finder did.
  const std::string obj = "mtllib std.mtl\no ground\nusemtl white\nv -30 0 30\nv 30 0 30\nv 30 0 -30\nv -30 0 -30\nf 1 2 3 4\n"
                          "o wheel\nusemtl white\nv 1.4 0 1.5\nv 1.4 0.6 1.5\nv 1.4 0.6 1.3\nv 1.4 0 1.3\nf 5 6 7 8\n"
                          "o roof\nusemtl light\nv 3 5 -6\nv -4 5 -6\nv -4 3 -3\nv 3 3 -3\nf 9 10 11 12\n";
  auto b = build(obj);
  std::size_t through_vertex = 0;
  for (const Node& n : b->nodes.nodes()) {
    if (n.type != NodeType::FF || n.vertices != std::vector<int>{4}) continue;
    ++through_vertex;
    CHECK(n.faces == std::vector<int>{1, 2});
    CHECK((n.lo.at_generator || n.hi.at_generator)); // lands on the ground at the vertex
  }
  CHECK(through_vertex == 1);
  CHECK(check_nodes(b->nodes).empty());
  CHECK(check_nodes_exact(*b->skeleton, b->nodes).empty());
}

TEST_CASE("inexact predicates: every node the exact re-trace accepts is an exact node", "[skeleton][nodes][inexact]") {
  // Both modes build the same candidate lines exactly; only the traces differ. So a node of the
  // inexact finder whose line, traced again exactly, has the node's generators and extremities is
  // one the exact finder found too: what inexact predicates lose or invent shows up as violations
  // of check_nodes_exact or as nodes missing from the inexact set, never as wrong nodes that pass.
  // (Under ASan the two small scenes only: the Cornell box's two finders and re-traces take minutes)
  std::vector<std::pair<std::string, MtlResolver>> scenes{{cube_on_floor(), standard_mtl()}};
  for (const char* name : {"boxes_touching_vertex.obj", "tetra_on_floor.obj"})
    scenes.emplace_back(slurp(source_path(std::string("degenerate_scenes/") + name)), degenerate_mtl());
  scenes.emplace_back(cornell_text(), scenes_mtl());
  for (std::size_t k = 0; k < (sanitized_build ? 2 : scenes.size()); ++k) {
    INFO("scene " << k);
    auto b = build(scenes[k].first, {}, scenes[k].second);
    NodeFinderOptions inexact;
    inexact.predicates = Predicates::inexact;
    SkeletonNodes in = SkeletonNodes::find(*b->skeleton, inexact);
    CHECK(check_nodes(in).empty()); // structurally sound either way
    std::vector<std::string> bad = check_nodes_exact(*b->skeleton, in);
    std::set<std::size_t> flagged;
    for (const std::string& v : bad) flagged.insert(static_cast<std::size_t>(std::stoul(v.substr(5))));
    using Key = std::tuple<NodeType, std::vector<int>, std::vector<int>, std::vector<int>>;
    std::set<Key> exact;
    for (const Node& n : b->nodes.nodes()) exact.insert(Key{n.type, n.vertices, n.edges, n.faces});
    std::size_t accepted = 0;
    for (std::size_t i = 0; i < in.nodes().size(); ++i) {
      if (flagged.count(i)) continue;
      const Node& n = in.nodes()[i];
      INFO("inexact node " << i << " " << to_string(n.type));
      CHECK(exact.count(Key{n.type, n.vertices, n.edges, n.faces}) == 1);
      ++accepted;
    }
    CHECK(accepted > 0);
    // The exact nodes pass the same re-trace
    CHECK(check_nodes_exact(*b->skeleton, b->nodes).empty());
  }
}

TEST_CASE("node and arc counts are invariant under exact motions", "[skeleton][nodes][prop]") {
  const std::pair<const char*, std::string> scenes[] = {{"two triangles: same node and arc counts by type and tag", two_triangles},
                                                        {"triangle over a square: same counts", triangle_over_square},
                                                        {"cube on a floor: same counts", cube_on_floor()}};
  for (const auto& [name, text] : scenes) {
    auto base = build(text);
    SkeletonArcs base_arcs = SkeletonArcs::build(*base->skeleton, base->nodes);
    // One property per scene, each under its own name (a Catch section runs once per name)
    rc::prop(name, [&, &text = text] {
      ExactTransform t = *exact_transform();
      auto moved = build(transform_obj_text(text, t));
      const NodeCounts &a = base->nodes.counts(), &c = moved->nodes.counts();
      RC_ASSERT(a.by_type == c.by_type);
      for (Degeneracy d : DegeneracyCounts::all()) RC_ASSERT(a.by_tag[d] == c.by_tag[d]);
      RC_ASSERT(a.e4_infinite_families == c.e4_infinite_families);
      require_same_arc_counts(base_arcs.counts(), SkeletonArcs::build(*moved->skeleton, moved->nodes).counts());
    });
  }
}

TEST_CASE("the BVH proposes every face the exact trace needs", "[skeleton][nodes]") {
  for (const std::string& text : {std::string(triangle_over_square), cube_on_floor()}) {
    auto with = build(text), without = build(text, all_faces_options());
    require_same_nodes(with->nodes, without->nodes);
  }
}

TEST_CASE("Cornell box nodes: exact incidence, free segments, invariance of node and arc counts", "[skeleton][nodes][cornell]") {
  auto b = build(cornell_text(), {}, scenes_mtl());
  check_all(*b);
  const NodeCounts& c = b->nodes.counts();
  INFO(describe(c));
  CHECK(c[NodeType::VV] > 0);
  if (sanitized_build) return; // the moved copy's nodes take minutes under ASan; the GCC build runs it
  // A rotation with a scale by 1/2 and a shift: same counts by type and tag. (Not a mirror: the
  // red wall is not planar and is split at its vertex 1, which a mirror's reversed winding moves,
  // so a mirrored Cornell box is a different scene.)
  ExactTransform t;
  t.perm = {2, 0, 1};
  t.sign = {-1, -1, 1};
  t.scale_log2 = -1;
  t.shift = {7, -3, 11};
  auto moved = build(transform_obj_text(cornell_text(), t), {}, scenes_mtl());
  CHECK(moved->nodes.counts().by_type == c.by_type);
  for (Degeneracy d : DegeneracyCounts::all()) CHECK(moved->nodes.counts().by_tag[d] == c.by_tag[d]);
  require_same_arc_counts(SkeletonArcs::build(*b->skeleton, b->nodes).counts(),
                          SkeletonArcs::build(*moved->skeleton, moved->nodes).counts());
}

TEST_CASE("penumbra skeleton --json counts nodes, --check passes", "[skeleton][cli]") {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "penumbra_skeleton_cli";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "std.mtl") << "newmtl white\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0.5 0.5 0.5\nKe 1 1 1\n";
    std::ofstream(dir / "cube.obj") << cube_on_floor();
  }
  std::string scene = (dir / "cube.obj").string();
  RunResult r = run_cli("skeleton " + shell_quote(scene) + " --json");
  REQUIRE(r.status == 0);
  CHECK(r.out.find("\"VV\": 58") != std::string::npos);
  CHECK(r.out.find("\"FvE\": 16") != std::string::npos);
  CHECK(r.out.find("\"FF\": 0") != std::string::npos);
  CHECK(r.out.find("\"total\": 74") != std::string::npos);
  CHECK(r.out.find("\"bytes\"") != std::string::npos);
  CHECK(r.out.find("\"seconds\"") != std::string::npos);
  // Bytes per node and per arc: the totals divided by the counts, to the nearest byte
  nlohmann::json j = nlohmann::json::parse(r.out);
  const double nodes = j["nodes"]["total"], arcs = j["arcs"]["total"];
  CHECK(std::abs(j["bytes_per_node"].get<double>() - j["node_bytes"].get<double>() / nodes) <= 0.5);
  CHECK(std::abs(j["bytes_per_arc"].get<double>() - j["arcs"]["bytes"].get<double>() / arcs) <= 0.5);
  CHECK(j["bytes_per_node"].get<double>() > 0);
  RunResult check = run_cli("skeleton " + shell_quote(scene) + " --check");
  CHECK(check.status == 0);
  CHECK(check.out.find("check    0 violations") != std::string::npos);
}

// Four thin triangles whose long edges g_i all meet the lines T1 = {y = 0, z = 0} and
// T2 = {x = 0, z = 4}: g_i runs through A_i = (a_i, 0, 0) and B_i = (0, b_i, 4), extended by
// B_i - A_i beyond both (so A_i and B_i are interior points). Four lines in general position have
// exactly two transversals, and T1, T2 are transversals of these four by construction. Each meets
// the plane of triangle i only at A_i (resp. B_i), on its edge, so both are free, tangent to thin
// boundary edges, and reach infinity at both ends: exactly two E4 nodes on {g_1..g_4}.
TEST_CASE("E4: the two transversals of four edges built to meet two lines", "[skeleton][nodes][e4]") {
  const int a[4] = {1, 2, 3, -2}, bb[4] = {1, 3, -1, 2};
  std::ostringstream obj;
  obj << "mtllib std.mtl\n";
  std::vector<std::pair<Point_3, Point_3>> generators;
  for (int i = 0; i < 4; ++i) {
    Point_3 A{a[i], 0, 0}, B{0, bb[i], 4};
    Vector_3 g = B - A;
    Point_3 P = A + Rational(-1) * g, Q = B + g, R = A + Rational(1, 2) * g + Vector_3{0, 0, 1};
    generators.emplace_back(P, Q);
    obj << "o g" << i << "\nusemtl " << (i == 0 ? "light" : "white") << "\n";
    for (const Point_3& p : {P, Q, R})
      obj << "v " << to_string(p.x) << ' ' << to_string(p.y) << ' ' << to_string(p.z) << "\n";
    obj << "f -3 -2 -1\n";
  }
  auto b = build(obj.str());
  check_all(*b);
  const SkeletonScene& s = *b->skeleton;
  std::vector<int> want;
  for (const auto& [P, Q] : generators) {
    int vp = -1, vq = -1;
    for (std::size_t v = 0; v < s.vertices().size(); ++v) {
      if (s.point(static_cast<int>(v)) == P) vp = static_cast<int>(v);
      if (s.point(static_cast<int>(v)) == Q) vq = static_cast<int>(v);
    }
    want.push_back(s.edge_between(vp, vq));
  }
  std::sort(want.begin(), want.end());
  std::vector<const Node*> found;
  for (const Node& n : b->nodes.nodes())
    if (n.edges == want) found.push_back(&n);
  REQUIRE(found.size() == 2);
  auto on = [](const Node& n, const Point_3& p) { return cross(lift(p) - n.point, n.direction).is_zero(); };
  bool t1 = false, t2 = false;
  for (const Node* n : found) {
    CHECK(n->type == NodeType::E4);
    CHECK(n->vertices.empty());
    CHECK(n->lo.polygon == -1);
    CHECK(n->hi.polygon == -1);
    t1 = t1 || (on(*n, {0, 0, 0}) && on(*n, {1, 0, 0}));
    t2 = t2 || (on(*n, {0, 0, 4}) && on(*n, {0, 1, 4}));
  }
  CHECK(t1);
  CHECK(t2);
}

TEST_CASE("random lattice triangles: exact incidence, free segments, invariance", "[skeleton][nodes][prop]") {
  rc::prop("nodes check independently and do not depend on the frame", [] {
    std::ostringstream obj;
    obj << "mtllib std.mtl\n";
    for (int i = 0; i < (sanitized_build ? 2 : 3); ++i) {
      auto tri = *rc::gen::suchThat(rc::gen::tuple(lattice_point(3), lattice_point(3), lattice_point(3)),
                                    [](const std::tuple<Point_3, Point_3, Point_3>& t) {
                                      return !collinear(std::get<0>(t), std::get<1>(t), std::get<2>(t));
                                    });
      obj << "o t" << i << "\nusemtl " << (i == 0 ? "light" : "white") << "\n";
      for (const Point_3& p : {std::get<0>(tri), std::get<1>(tri), std::get<2>(tri)})
        obj << "v " << to_string(p.x) << ' ' << to_string(p.y) << ' ' << to_string(p.z) << "\n";
      obj << "f -3 -2 -1\n";
    }
    LoadResult loaded = load_obj_text(obj.str(), "test.obj", standard_mtl());
    RC_PRE(loaded.scene.has_value());
    auto b = build(obj.str());
    for (const Node& n : b->nodes.nodes()) check_node(*b, n);
    RC_ASSERT(b->nodes.is_valid());
    ExactTransform t = *exact_transform();
    auto moved = build(transform_obj_text(obj.str(), t));
    RC_ASSERT(moved->nodes.counts().by_type == b->nodes.counts().by_type);
    for (Degeneracy d : DegeneracyCounts::all())
      RC_ASSERT(moved->nodes.counts().by_tag[d] == b->nodes.counts().by_tag[d]);
  });
}

TEST_CASE("every scene file: nodes check independently, the BVH changes nothing", "[skeleton][nodes][corpus]") {
  std::vector<std::filesystem::path> files = corpus_obj_files();
  // Under ASan this takes many minutes: there it covers every fourth scene of at most 30 polygons,
  // with the no-BVH re-run (every face tested for every candidate line) on every eighth; the
  // optimised builds cover all of them.
  const std::size_t stride = sanitized_build ? 4 : 1, reference_stride = sanitized_build ? 8 : 1;
  for (std::size_t i = 0; i < files.size(); i += stride) {
    const std::filesystem::path& file = files[i];
    LoadResult loaded = load_obj_file(file);
    if (!loaded.scene) continue; // the corpus's bad-input scenes
    if (sanitized_build && loaded.scene->polygons.size() > 30) continue;
    INFO(file.filename().string());
    Built b;
    b.scene = std::move(*loaded.scene);
    b.adjacency = Adjacency::build(b.scene);
    b.skeleton = std::make_unique<SkeletonScene>(b.scene, b.adjacency);
    b.nodes = SkeletonNodes::find(*b.skeleton);
    check_all(b);
    if (i % reference_stride == 0)
      require_same_nodes(b.nodes, SkeletonNodes::find(*b.skeleton, all_faces_options()));
  }
}

TEST_CASE("the node finder's and the arcs' threads: the same nodes and arcs, in the same order, whatever their count",
          "[skeleton][nodes][threads]") {
  // Each loop's steps run on the threads and are merged in the order of their outer index, so the
  // nodes, their exact lines and parameters and the counters are those of one thread.
  std::vector<std::string> names{"degenerate_scenes/box_in_box.obj", "degenerate_scenes/tiled_floor_2x2.obj",
                                 "degenerate_scenes/boxes_touching_edge.obj", "scenes/cornell_box.obj"};
  if (sanitized_build) names.pop_back();
  for (const std::string& name : names) {
    INFO(name);
    LoadResult loaded = load_obj_file(source_path(name));
    REQUIRE(loaded.scene);
    Adjacency adjacency = Adjacency::build(*loaded.scene);
    SkeletonScene s(*loaded.scene, adjacency);
    NodeFinderOptions one;
    one.threads = 1;
    SkeletonNodes reference = SkeletonNodes::find(s, one);
    for (unsigned threads : {2u, 4u}) {
      NodeFinderOptions many;
      many.threads = threads;
      SkeletonNodes nodes = SkeletonNodes::find(s, many);
      require_same_nodes(reference, nodes);
      for (std::size_t i = 0; i < nodes.nodes().size(); ++i) {
        CHECK(nodes.nodes()[i].point == reference.nodes()[i].point);
        CHECK(nodes.nodes()[i].direction == reference.nodes()[i].direction);
        CHECK(nodes.nodes()[i].edge_t == reference.nodes()[i].edge_t);
      }
      CHECK(nodes.counts().lines_traced == reference.counts().lines_traced);
      CHECK(nodes.counts().filter_exact == reference.counts().filter_exact);
    }
    // The global arcs on threads: each support traced into its own list, joined in support order
    SkeletonArcs arcs = SkeletonArcs::build(s, reference, Predicates::exact, 1);
    for (unsigned threads : {2u, 4u}) {
      SkeletonArcs many = SkeletonArcs::build(s, reference, Predicates::exact, threads);
      require_same_arc_counts(arcs.counts(), many.counts());
      CHECK(many.counts().lines_traced == arcs.counts().lines_traced);
      CHECK(many.counts().supports == arcs.counts().supports);
      CHECK(many.counts().coincident_nodes == arcs.counts().coincident_nodes);
      require_same_arcs(arcs, many);
    }
  }
}

// degenerate_scenes/five_edges_one_transversal.obj: the line y = z = 1/2 meets one edge of each of
// five quads in the planes x = 0.1 .. 0.5, all thin (tangent) and nothing else: by the fewest-events
// rule it is one node with the five edges, tagged many_edges, not C(5,4) = 5 E4 nodes.
TEST_CASE("E5: five edges on one line are one node tagged many_edges", "[skeleton][nodes][degenerate]") {
  LoadResult loaded = load_obj_file(source_path("degenerate_scenes/five_edges_one_transversal.obj"));
  REQUIRE(loaded.scene);
  Scene scene = std::move(*loaded.scene);
  Adjacency adjacency = Adjacency::build(scene);
  SkeletonScene s(scene, adjacency);
  SkeletonNodes nodes = SkeletonNodes::find(s);
  const Point_3 a{0, Rational(1, 2), Rational(1, 2)}, b{1, Rational(1, 2), Rational(1, 2)};
  std::vector<const Node*> on_line;
  for (const Node& n : nodes.nodes())
    if (cross(lift(a) - n.point, n.direction).is_zero() && cross(lift(b) - n.point, n.direction).is_zero())
      on_line.push_back(&n);
  REQUIRE(on_line.size() == 1);
  const Node& n = *on_line[0];
  CHECK(n.type == NodeType::E4);
  CHECK(n.edges.size() == 5);
  CHECK(n.vertices.empty());
  CHECK(std::find(n.tags.begin(), n.tags.end(), Degeneracy::many_edges) != n.tags.end());
}

TEST_CASE("two parallel triangles: 18 EV arcs across, 12 Fv arcs in the planes", "[skeleton][arcs]") {
  // Hand count. Each of the 9 VV lines across (vertex a of T1, b of T2) relaxes to EV(b, e) for the
  // two edges e of T1 at a, and EV(a, e') for the two of T2 at b: 9 + 9 fans EV(b, e), each holding
  // exactly its two VV nodes (through e's end points), so one arc each, null both ways (nothing else
  // is met). In each triangle's plane, the pencil through a vertex v holds the two edge lines at v:
  // two arcs (inside the triangle's angle and outside it), grazing at v: 6 x 2 = 12. EV fans in a
  // triangle's own plane are Fv lines (not parameterised twice); no edge pierces a plane: no FE; no
  // three pairwise skew edges with a common transversal node: no EEE.
  auto b = build(two_triangles);
  SkeletonArcs arcs = arcs_of(*b);
  const ArcCounts& c = arcs.counts();
  INFO(describe(c));
  CHECK(c[ArcType::EV] == 18);
  CHECK(c[ArcType::Fv] == 12);
  CHECK(c[ArcType::EEE] == 0);
  CHECK(c[ArcType::FE] == 0);
  CHECK(c.by_tag[Degeneracy::grazing] == 12);
  CHECK(arcs.null_arcs().size() == 30);
  for (std::size_t n = 0; n < b->nodes.nodes().size(); ++n)
    if (b->nodes.nodes()[n].tags.empty()) CHECK(arcs.arcs_of_node(static_cast<int>(n)).size() == 4);
  require_strict(*b, arcs);
  sample_pencil_arcs(*b, arcs, 6);
}

TEST_CASE("triangle over a square: the strict checker passes, sampled lines agree", "[skeleton][arcs]") {
  auto b = build(triangle_over_square);
  SkeletonArcs arcs = arcs_of(*b);
  INFO(describe(arcs.counts()));
  // Across: 12 VV lines, each relaxing to two fans per end; every fan EV(v, e) holds exactly the
  // VV lines through v and e's end points: one arc per fan, 4 x 3 (T vertex, S edge) + 3 x 4.
  CHECK(arcs.counts()[ArcType::EV] == 24);
  require_strict(*b, arcs);
  sample_pencil_arcs(*b, arcs, 6);
}

TEST_CASE("arcs: per-pair and per-vertex trees are symmetric on the Cornell box", "[skeleton][arcs][cornell]") {
  auto b = build(cornell_text(), {}, scenes_mtl());
  SkeletonArcs arcs = arcs_of(*b);
  std::vector<std::string> gaps;
  std::vector<std::string> v = check_arcs(*b->skeleton, b->nodes, arcs, &gaps);
  std::ostringstream all;
  for (const std::string& s : v) all << s << '\n';
  INFO(all.str());
  CHECK(v.empty());
  // Every stored pair is listed from both sides, with the same arcs
  for (std::size_t p = 0; p < b->skeleton->faces().size(); ++p)
    for (const auto& [q, list] : arcs.polygon_links(static_cast<int>(p)))
      if (q >= 0) CHECK(arcs.polygon_links(q).at(static_cast<int>(p)) == list);
  CHECK(gaps.empty());
  // Lines inside every pencil arc, landing ones included, have its generators and extremities
  sample_pencil_arcs(*b, arcs, sanitized_build ? 1 : 4);
}

TEST_CASE("arcs of every scene file: lines sampled inside each arc agree with it", "[skeleton][arcs][corpus]") {
  // (The furnished room's chair back shares the seat's front edge; before fans were paired by
  // object at that edge of four faces, lines ran through the chair. Before closed boxes around the
  // scene were faced inward, lines landing on their backs were no nodes: box_in_box, and
  // box_in_box_resting, disagreed here.)
  std::size_t sampled = 0;
  std::vector<std::filesystem::path> files = corpus_obj_files();
  // The skeleton of each scene also equals the committed baseline (skeleton_summary.hpp): speed work
  // must leave it as it is. PENUMBRA_WRITE_SKELETON_BASELINE=1 rewrites it (optimised build only).
  const std::filesystem::path baseline_file = source_path("tests/data/skeleton_baseline.json");
  const bool write_baseline = std::getenv("PENUMBRA_WRITE_SKELETON_BASELINE") != nullptr && !sanitized_build;
  nlohmann::ordered_json baseline = write_baseline ? nlohmann::ordered_json::object()
                                                   : nlohmann::ordered_json::parse(slurp(baseline_file));
  for (std::size_t i = 0; i < files.size(); i += sanitized_build ? 4 : 1) {
    const std::filesystem::path& obj = files[i];
    if (sanitized_build && obj.filename() == "furnished_room.obj") continue; // minutes under ASan
    MtlResolver mtl = [dir = obj.parent_path()](const std::string& name) -> std::optional<std::string> {
      return slurp(dir / name);
    };
    LoadResult loaded = load_obj_text(slurp(obj), obj.string(), mtl);
    if (!loaded.scene) continue; // scenes that must fail to load
    auto b = build(slurp(obj), {}, mtl);
    SkeletonArcs arcs = arcs_of(*b);
    nlohmann::ordered_json summary = skeleton_summary(*b->skeleton, b->nodes, arcs);
    const std::string name = obj.filename().string();
    if (write_baseline) {
      baseline[name] = summary;
    } else {
      REQUIRE(baseline.contains(name));
      INFO(name << ": baseline " << baseline[name].dump() << "\nnow " << summary.dump());
      CHECK(summary == baseline[name]);
    }
    std::optional<std::string> m = pencil_mismatch(*b, arcs, sanitized_build ? 1 : 4);
    INFO(obj.filename().string() << ": " << m.value_or(""));
    CHECK(!m);
    ++sampled;
  }
  CHECK(sampled >= (sanitized_build ? 8 : 40));
  if (write_baseline) std::ofstream(baseline_file) << baseline.dump(1) << '\n';
}

TEST_CASE("random separated triangles: strict arc checker, sampled lines, invariance", "[skeleton][arcs][prop]") {
  rc::prop("arcs of thin triangles apart are complete and frame-independent", [] {
    std::string obj = *separated_triangles(sanitized_build ? 2 : 3);
    auto b = build(obj);
    SkeletonArcs arcs = arcs_of(*b);
    require_strict(*b, arcs);
    sample_pencil_arcs(*b, arcs, 2);
    ExactTransform t = *exact_transform();
    auto moved = build(transform_obj_text(obj, t));
    require_same_arc_counts(arcs.counts(), arcs_of(*moved).counts());
  });
}

TEST_CASE("arcs built lazily for one pair, or prepared on threads, are the global arcs of that pair", "[skeleton][arcs]") {
  std::vector<std::string> texts{two_triangles, triangle_over_square, cube_on_floor(), cornell_text()};
  for (const char* name : {"box_in_box_resting.obj", "boxes_touching_vertex.obj", "tetra_on_floor.obj"})
    texts.push_back(slurp(source_path(std::string("degenerate_scenes/") + name)));
  using Key = std::tuple<ArcSupport, std::array<int, 2>, std::array<int, 2>>;
  auto key = [](const Arc& a) { return std::make_tuple(a.support, a.nodes, a.extremities); };
  auto sorted_keys = [&](const std::vector<Arc>& arcs) {
    std::vector<Key> out;
    for (const Arc& a : arcs) out.push_back(key(a));
    std::sort(out.begin(), out.end());
    return out;
  };
  for (std::size_t k = 0; k < (sanitized_build ? 3 : texts.size()); ++k) {
    INFO("scene " << k);
    const MtlResolver& mtl = k == 3 ? scenes_mtl() : k > 3 ? degenerate_mtl() : standard_mtl();
    auto b = build(texts[k], {}, mtl);
    SkeletonArcs global = arcs_of(*b);
    LazyArcs lazy(*b->skeleton, b->nodes);
    CHECK(lazy.supports_traced() == 0);
    std::size_t pairs = 0, arcs = 0;
    int polygons = static_cast<int>(b->skeleton->faces().size());
    // Prepared on two threads for every other polygon (and the null one), the rest traced on request
    LazyArcs prepared(*b->skeleton, b->nodes);
    std::vector<int> half{-1};
    for (int f = 0; f < polygons; f += 2) half.push_back(f);
    prepared.prepare(half, 2);
    CHECK(prepared.supports_traced() > 0);
    for (int f : half) CHECK(sorted_keys(prepared.ending_on(f)) == sorted_keys(LazyArcs(*b->skeleton, b->nodes).ending_on(f)));
    // Every pair, null ones too: the lazy trees hold the global arcs, and every arc is in one pair
    for (int p = -1; p < polygons; ++p)
      for (int q = p; q < polygons; ++q) {
        std::vector<Key> want;
        const std::vector<int>* ids = nullptr;
        if (p < 0 && q < 0) {
          ids = &global.null_arcs();
        } else {
          auto it = global.polygon_links(q).find(p);
          if (it != global.polygon_links(q).end()) ids = &it->second;
        }
        if (ids)
          for (int a : *ids) want.push_back(key(global.arcs()[static_cast<std::size_t>(a)]));
        std::sort(want.begin(), want.end());
        INFO("pair " << p << ", " << q);
        REQUIRE(sorted_keys(lazy.between(p, q)) == want);
        REQUIRE(sorted_keys(lazy.between(q, p)) == want); // again, from the cache, either order
        REQUIRE(sorted_keys(prepared.between(p, q)) == want);
        pairs += !want.empty();
        arcs += want.size();
      }
    CHECK(arcs == global.arcs().size());
    if (k >= 2) CHECK(pairs > 1);
    // Each support traced once, however many pairs asked: no more than the global build examined
    std::uint64_t examined = 0;
    for (std::uint64_t n : global.counts().supports) examined += n;
    CHECK(lazy.supports_traced() <= examined);
    CHECK(lazy.arcs_traced() == global.arcs().size());
    CHECK(prepared.arcs_traced() == global.arcs().size());
    // The one-shot form, on one pair
    int p = polygons - 1, q = 0;
    std::vector<Key> want;
    auto it = global.polygon_links(p).find(q);
    if (it != global.polygon_links(p).end())
      for (int a : it->second) want.push_back(key(global.arcs()[static_cast<std::size_t>(a)]));
    std::sort(want.begin(), want.end());
    CHECK(sorted_keys(SkeletonArcs::between(*b->skeleton, b->nodes, p, q)) == want);
  }
}

