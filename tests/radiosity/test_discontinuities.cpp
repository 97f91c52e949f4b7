// The vdhr solver's discontinuity meshing (paper sec. 6.2-6.3): the segments it inserts against
// shadow boundaries derived by hand, and the visibility oracle's pieces against exact geometry.
#include "penumbra/exact/predicates.hpp"
#include "penumbra/radiosity/internal/event_oracle.hpp"
#include "penumbra/radiosity/vdhr.hpp"
#include "penumbra/scene/load.hpp"
#include "penumbra/skeleton/skeleton.hpp"
#include "penumbra/view/visible_region.hpp"

#include <catch2/catch.hpp>

#include "support/build_kind.hpp"
#include "support/scene_text.hpp"

#include <algorithm>
#include <map>
#include <optional>

using namespace penumbra;

namespace {

/// Floor [-6,7]^2 at z = 0 (polygon 0; off-centre, so that no line of its regular subdivision,
/// x = -6 + 13 k / 2^n, falls on a shadow boundary), a square blocker [-1,1]^2 at z = 1 facing down
/// (polygon 1), the light [-1,1]^2 at z = 2 facing down (polygon 2).
///
/// A sight line from a light point L through a blocker point B meets the floor at 2B - L (the
/// blocker is half way). So the floor sees none of the light where x - 2B = -L has a solution for
/// every L, i.e. on the umbra [-1,1]^2 (= 2[-1,1]^2 minus [-1,1]^2, a Minkowski difference), and
/// all of it outside the penumbra's outer edge, the square [-3,3]^2 (= 2[-1,1]^2 + [-1,1]^2).
/// Every EV event lies on a line x = ±1, x = ±3, y = ±1 or y = ±3 with the other coordinate in
/// [-3, 3]: a light vertex L and a blocker edge at x = c give x = 2c - L_x; a blocker vertex and a
/// light edge give the same lines. Light and blocker edges are parallel, so EV events of two light
/// vertices on one blocker edge overlap: the coincident discontinuities.
Scene light_blocker_floor() {
  return test::load_ok("mtllib std.mtl\no floor\nusemtl white\nv -6 -6 0\nv 7 -6 0\nv 7 7 0\nv -6 7 0\nf -4 -3 -2 -1\n"
                       "o blocker\nusemtl white\nv -1 -1 1\nv -1 1 1\nv 1 1 1\nv 1 -1 1\nf -4 -3 -2 -1\n"
                       "o light\nusemtl light\nv -1 -1 2\nv -1 1 2\nv 1 1 2\nv 1 -1 2\nf -4 -3 -2 -1\n");
}

/// A boundary segment on the floor: the line `axis` = c (0: x, 1: y), the other coordinate in [lo, hi].
struct Boundary {
  int axis = 0;
  Rational c, lo, hi;
};

Rational coordinate(const Point_3& p, int axis) { return axis == 0 ? p.x : p.y; }

/// Whether segment ab lies on the boundary's line within its span (exact).
bool on(const Boundary& b, const Point_3& p, const Point_3& q) {
  auto within = [&](const Point_3& x) {
    const Rational t = coordinate(x, 1 - b.axis);
    return coordinate(x, b.axis) == b.c && t >= b.lo && t <= b.hi;
  };
  return within(p) && within(q);
}

/// The 8 lines every event lies on, over [-3, 3].
std::vector<Boundary> event_lines() {
  std::vector<Boundary> out;
  for (int axis : {0, 1})
    for (int c : {-3, -1, 1, 3}) out.push_back({axis, c, -3, 3});
  return out;
}

/// The umbra's edge (the square [-1,1]^2) and the light boundary (the square [-3,3]^2).
std::vector<Boundary> shadow_edges() {
  std::vector<Boundary> out;
  for (int axis : {0, 1})
    for (int s : {-1, 1}) {
      out.push_back({axis, s, -1, 1});
      out.push_back({axis, 3 * s, -3, 3});
    }
  return out;
}

bool is_contact(const Provenance& p) {
  return p.generators.size() == 1 && internal::generator_kind(p.generators[0]) == internal::GeneratorCode::polygon;
}

/// The constraint pieces on boundary b, as sorted parameter intervals along it.
std::vector<std::pair<Rational, Rational>> pieces_on(const Boundary& b, const VdhrResult& r) {
  std::vector<std::pair<Rational, Rational>> out;
  for (const VdhrConstraint& k : r.constraints) {
    if (k.polygon != 0 || k.provenance.kind != ProvenanceKind::event || is_contact(k.provenance)) continue;
    if (coordinate(k.a, b.axis) != b.c || coordinate(k.b, b.axis) != b.c) continue;
    Rational s = coordinate(k.a, 1 - b.axis), t = coordinate(k.b, 1 - b.axis);
    if (s > t) std::swap(s, t);
    out.emplace_back(s, t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The floor's leaf edges on boundary b's line, as sorted parameter intervals along it.
std::vector<std::pair<Rational, Rational>> leaf_edges_on(const Boundary& b, const VdhrResult& r) {
  std::vector<std::pair<Rational, Rational>> out;
  for (const VdhrLeaf& leaf : r.leaves) {
    if (leaf.polygon != 0) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const Point_3& p = r.vertices[leaf.corners[k]].position;
      const Point_3& q = r.vertices[leaf.corners[(k + 1) % 3]].position;
      if (coordinate(p, b.axis) != b.c || coordinate(q, b.axis) != b.c) continue;
      out.emplace_back(std::min(coordinate(p, 1 - b.axis), coordinate(q, 1 - b.axis)),
                       std::max(coordinate(p, 1 - b.axis), coordinate(q, 1 - b.axis)));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace

TEST_CASE(
    "vdhr discontinuities: under a square light and a square blocker, the inserted segments lie exactly on the "
    "umbra and penumbra boundaries derived by hand, each once, the leaves' edges follow them and no leaf straddles one",
    "[radiosity][vdhr][discontinuities]") {
  Scene scene = light_blocker_floor();
  VdhrOptions o;
  o.eps = 0.02;
  o.min_area = 1e-6;
  o.max_iterations = 30;
  VdhrResult r = solve_vdhr(scene, o);
  INFO("discontinuity segments " << r.stats.discontinuity_segments);
  REQUIRE(r.stats.discontinuity_segments > 0);
  CHECK(r.stats.discontinuity_segments_skipped == 0);
  CHECK(r.stats.event_pairs_failed == 0);

  // 1. Every discontinuity on the floor lies on one of the event lines
  int on_floor = 0;
  for (const VdhrConstraint& k : r.constraints) {
    if (k.polygon != 0 || k.provenance.kind != ProvenanceKind::event || is_contact(k.provenance)) continue;
    ++on_floor;
    std::vector<Boundary> lines = event_lines();
    INFO("segment " << to_string(k.a) << " - " << to_string(k.b));
    CHECK(std::any_of(lines.begin(), lines.end(), [&](const Boundary& b) { return on(b, k.a, k.b); }));
  }
  CHECK(on_floor > 0);

  // 2. The umbra's edge and the light boundary are unions of leaf edges (the mesh follows them;
  //    a stretch may be an edge that cuts elsewhere put there, not a constraint of its own), and
  //    no two discontinuities on a line overlap: the coincident EV events went in once
  for (const Boundary& b : shadow_edges()) {
    INFO("boundary axis " << b.axis << " = " << b.c << " over [" << b.lo << ", " << b.hi << "]");
    std::vector<std::pair<Rational, Rational>> pieces = pieces_on(b, r);
    for (std::size_t k = 1; k < pieces.size(); ++k) CHECK(pieces[k].first >= pieces[k - 1].second);
    std::vector<std::pair<Rational, Rational>> edges = leaf_edges_on(b, r);
    Rational reached = b.lo;
    for (const auto& [s, t] : edges) {
      if (t <= reached || s >= b.hi) continue;
      CHECK(s <= reached); // no gap
      reached = t;
    }
    CHECK(reached >= b.hi);
  }
  CHECK(r.stats.coincident_discontinuity_segments > 0);

  // 3. No leaf of the floor has corners strictly on both sides of a boundary where it crosses it
  for (const VdhrLeaf& leaf : r.leaves) {
    if (leaf.polygon != 0) continue;
    std::array<Point_3, 3> c;
    for (std::size_t k = 0; k < 3; ++k) c[k] = r.vertices[leaf.corners[k]].position;
    for (const Boundary& b : shadow_edges()) {
      bool below = false, above = false;
      for (const Point_3& p : c) {
        below = below || coordinate(p, b.axis) < b.c;
        above = above || coordinate(p, b.axis) > b.c;
      }
      if (!below || !above) continue;
      // Where the leaf's edges cross the line: the leaf meets it over [lo, hi]
      std::optional<Rational> lo, hi;
      for (std::size_t k = 0; k < 3; ++k) {
        const Point_3 &p = c[k], &q = c[(k + 1) % 3];
        const Rational dp = coordinate(p, b.axis) - b.c, dq = coordinate(q, b.axis) - b.c;
        if (sgn(dp) * sgn(dq) > 0 || dp == dq) continue;
        const Rational t = dp / (dp - dq);
        const Rational u = coordinate(p, 1 - b.axis) + t * (coordinate(q, 1 - b.axis) - coordinate(p, 1 - b.axis));
        lo = lo ? std::min(*lo, u) : u;
        hi = hi ? std::max(*hi, u) : u;
      }
      INFO("leaf " << to_string(c[0]) << ", " << to_string(c[1]) << ", " << to_string(c[2]) << " across axis " << b.axis
                   << " = " << b.c);
      CHECK_FALSE((lo && hi && *lo<b.hi&& * hi> b.lo));
    }
  }

  // 4. The edges the images draw as discontinuities (render_discontinuities.png) are leaf edges on
  //    the event lines, in the leaves' order
  REQUIRE(r.mesh.triangle_edges.size() == r.leaves.size());
  int drawn = 0;
  for (std::size_t t = 0; t < r.leaves.size(); ++t) {
    if (r.leaves[t].polygon != 0) continue;
    for (std::size_t e = 0; e < 3; ++e) {
      if (r.mesh.triangle_edges[t][e] != SolutionMesh::EdgeKind::discontinuity) continue;
      const Point_3& a = r.vertices[r.leaves[t].corners[e]].position;
      const Point_3& b = r.vertices[r.leaves[t].corners[(e + 1) % 3]].position;
      std::vector<Boundary> lines = event_lines();
      CHECK(std::any_of(lines.begin(), lines.end(), [&](const Boundary& l) { return on(l, a, b); }));
      ++drawn;
    }
  }
  CHECK(drawn > 0);
}

TEST_CASE("vdhr discontinuities: --no-discontinuities inserts none and the oracle still reads the events",
          "[radiosity][vdhr][discontinuities]") {
  Scene scene = light_blocker_floor();
  VdhrOptions o;
  o.eps = 0.02;
  o.min_area = 1e-3;
  o.max_iterations = 4;
  o.discontinuities = false;
  VdhrResult r = solve_vdhr(scene, o);
  CHECK(r.stats.discontinuity_segments == 0);
  CHECK(r.stats.event_pairs > 0);
  for (const VdhrConstraint& k : r.constraints) CHECK(is_contact(k.provenance));
}

TEST_CASE("event oracle: the pieces of a path inside a triangle are exact", "[radiosity][discontinuities]") {
  internal::OracleEvent e;
  e.path = {{-1, 0}, {1, 0}, {1, 2}};
  const std::array<Point_2, 3> tri{Point_2{0, -1}, Point_2{2, -1}, Point_2{0, 1}};
  // The first segment enters the triangle at x = 0 and leaves through the hypotenuse x + y = 1 at
  // (1, 0), where the second begins and runs outside
  std::vector<std::array<Point_2, 2>> pieces = internal::pieces_inside(e, tri);
  REQUIRE(pieces.size() == 1);
  CHECK(pieces[0][0] == Point_2{0, 0});
  CHECK(pieces[0][1] == Point_2{1, 0});
  CHECK(internal::meets_interior(e, tri));
  // Along an edge only: no interior point
  internal::OracleEvent edge;
  edge.path = {{0, -2}, {0, 3}};
  CHECK_FALSE(internal::meets_interior(edge, tri));
  CHECK(internal::pieces_inside(edge, tri).empty());
  // Through a corner only
  internal::OracleEvent corner;
  corner.path = {{-1, 2}, {1, 0}};
  CHECK_FALSE(internal::meets_interior(corner, {Point_2{1, 0}, Point_2{2, 0}, Point_2{1, 1}}));
}

TEST_CASE("event oracle: the shadow factor follows the paper's estimates", "[radiosity][discontinuities]") {
  // A unit-square source at height 2 over an end point at the origin, a blocker vertex at height 1
  // with diameter D(b) = 0.1: l1 = 1, l2 = 2, D_proj = 0.2, occlusion 0.04; the penumbra D(s) l1 / l2 =
  // sqrt(2) / 2 is narrower than a receiver of diameter 1: factor 0.04
  internal::OracleEvent e;
  e.ends = {Vec3{0, 0, 0}, Vec3{0, 0, 0}};
  e.blocker_parts = {{Vec3{0, 0, 1}, Vec3{0, 0, 1}}};
  e.blocker_diameter = 0.1;
  std::vector<Vec3> source{{-0.5, -0.5, 2}, {0.5, -0.5, 2}, {0.5, 0.5, 2}, {-0.5, 0.5, 2}};
  CHECK(internal::shadow_factor(e, source, 1.0, 1.0) == Approx(0.04));
  // A receiver narrower than the penumbra sees D(r) / D_pen of it
  CHECK(internal::shadow_factor(e, source, 1.0, 0.5) == Approx(0.04 * 0.5 / (std::sqrt(2.0) / 2)));
  // A blocker touching the end point hides the whole source, sharply
  e.blocker_parts = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}}};
  CHECK(internal::shadow_factor(e, source, 1.0, 1.0) == 1.0);
}

TEST_CASE("event oracle: a pair's events are the same whichever finder found them, in whatever order",
          "[radiosity][discontinuities][threads]") {
  // The event finder keeps the arcs it traced for later pairs, and what it holds changes the
  // order it reports a pair's events in and the direction of their paths; the oracle puts them
  // in a canonical order, so that the ranking's ties, and the mesh, do not depend on which pairs
  // came before (prefetch spreads the pairs over a finder per thread)
  Scene s = load_scene_file(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell_box.obj").scene.value();
  ExactViewer viewer(s);
  Skeleton skeleton(s);
  std::vector<std::pair<int, bool>> frames;
  for (const Polygon& p : s.polygons) {
    int axis = dominant_axis(p.normal);
    frames.emplace_back(axis, sgn(axis == 0 ? p.normal.x : axis == 1 ? p.normal.y : p.normal.z) < 0);
  }
  // The pairs into the floor and the two blocks' tops, in two orders
  std::vector<std::pair<int, int>> pairs;
  const int np = static_cast<int>(s.polygons.size());
  for (int r = 0; r < np; ++r) {
    if (sgn(s.polygons[static_cast<std::size_t>(r)].normal.y) <= 0) continue; // facing up: floor, block tops
    for (int src = 0; src < np; ++src)
      if (src != r && (!test::sanitized_build || src % 3 == 0)) pairs.emplace_back(src, r);
  }
  REQUIRE(pairs.size() > 20);
  internal::EventOracle forward(s, skeleton, viewer, frames), backward(s, skeleton, viewer, frames),
      threaded(s, skeleton, viewer, frames);
  threaded.prefetch(pairs, 2);
  int compared = 0, events = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [src, r] = pairs[k];
    const auto [bsrc, br] = pairs[pairs.size() - 1 - k];
    backward.events(bsrc, br);
    const std::vector<internal::OracleEvent>& a = forward.events(src, r);
    const std::vector<internal::OracleEvent>& c = threaded.events(src, r);
    REQUIRE(a.size() == c.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      CHECK(a[i].path == c[i].path);
      CHECK(a[i].provenance == c[i].provenance);
      CHECK(a[i].blocker_polygons == c[i].blocker_polygons);
      CHECK(a[i].index == i);
      CHECK(!(compare_xy(a[i].path.front(), a[i].path.back()) > 0));
    }
    ++compared;
    events += static_cast<int>(a.size());
  }
  for (const auto& [src, r] : pairs) {
    const std::vector<internal::OracleEvent>& a = forward.events(src, r);
    const std::vector<internal::OracleEvent>& b = backward.events(src, r);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK((a[i].path == b[i].path && a[i].provenance == b[i].provenance));
  }
  CHECK(compared == static_cast<int>(pairs.size()));
  CHECK(events > 50);
}
