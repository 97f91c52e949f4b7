// The paper's solver against what mathematics and independent methods say: the first bounce at
// the original vertices equals the exact method's form factors times the emitted radiosity; the
// same solution on any number of threads; every vertex on its polygon with a valid provenance;
// energy balance and reciprocity; effects skipped where nothing reflects.
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/radiosity/vdhr.hpp"
#include "penumbra/radiosity/internal/event_oracle.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/furnished_room.hpp"
#include "penumbra/scene/obj_loader.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/adjacency.hpp"

#include <catch2/catch.hpp>

#include "support/build_kind.hpp"
#include "support/furnace.hpp"
#include "support/scene_text.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

using namespace penumbra;

namespace {

/// Coarse settings that converge in seconds (the sanitizer build: fewer iterations).
/// A contact's provenance: one generator, a polygon.
bool is_contact(const Provenance& p) {
  return p.generators.size() == 1 && internal::generator_kind(p.generators[0]) == internal::GeneratorCode::polygon;
}

/// For a vertex on an EV event (one vertex and one edge among its generators, no plane): whether
/// it lies exactly in the plane through the vertex and the edge. nullopt for other events.
std::optional<bool> on_ev_plane(const Scene& scene, const SkeletonScene& sk, const VdhrVertex& v) {
  std::vector<int> vertices;
  std::vector<std::pair<int, int>> edges;
  for (std::uint32_t code : v.provenance.generators) {
    const auto index = static_cast<int>(internal::generator_index(code));
    switch (internal::generator_kind(code)) {
    case internal::GeneratorCode::vertex: vertices.push_back(index); break;
    case internal::GeneratorCode::edge:
      edges.emplace_back(sk.edges()[static_cast<std::size_t>(index)].v0, sk.edges()[static_cast<std::size_t>(index)].v1);
      break;
    default: return std::nullopt;
    }
  }
  if (vertices.size() != 1 || edges.size() != 1) return std::nullopt;
  const auto& pts = scene.vertices;
  return orientation(v.position, pts[static_cast<std::size_t>(vertices[0])], pts[static_cast<std::size_t>(edges[0].first)],
                     pts[static_cast<std::size_t>(edges[0].second)]) == Sign::zero;
}

VdhrOptions quick() {
  VdhrOptions o;
  o.min_area = 1e-2;
  o.eps = 0.05;
  o.max_iterations = test::sanitized_build ? 2 : 6;
  return o;
}

} // namespace

TEST_CASE("vdhr: the first bounce at the Cornell box's level-0 vertices (corners, contact ends) is ρ Σ_s F(v, s) π Ke(s) of the exact method",
          "[radiosity][vdhr][cornell]") {
  Scene scene = cornell_box();
  VdhrOptions o;
  o.coarse_passes = 1;
  o.max_iterations = 0;
  VdhrResult r = solve_vdhr(scene, o);
  FormFactorQueries q(scene);
  std::vector<int> emitters = scene.emitters();
  REQUIRE_FALSE(emitters.empty());
  std::set<int> emitter_numbers;
  for (int e : emitters) emitter_numbers.insert(scene.polygons[static_cast<std::size_t>(e)].number);
  int checked = 0, lit = 0;
  int contacts = 0;
  for (const VdhrVertex& v : r.vertices) {
    // The level-0 vertices: the polygons' corners, and the ends of the contacts made constraints
    // (the blocks' feet on the floor, the light's corners in the ceiling)
    if (v.provenance.kind == ProvenanceKind::event) ++contacts;
    else CHECK(v.provenance.kind == ProvenanceKind::original);
    const Polygon& poly = scene.polygons[static_cast<std::size_t>(v.polygon)];
    const Material& m = scene.materials[static_cast<std::size_t>(poly.material)];
    std::array<double, 3> expected{0, 0, 0};
    for (int number : emitter_numbers) {
      if (number == poly.number) continue;
      PointFormFactor f = q.evaluate(number, ReceiverPoint{v.position, poly.normal}, FormFactorMethod{});
      int part = q.parts_of(number).front();
      const Material& em = scene.materials[static_cast<std::size_t>(scene.polygons[static_cast<std::size_t>(part)].material)];
      for (std::size_t c = 0; c < 3; ++c) expected[c] += m.kd[c] * f.value.value * std::numbers::pi * em.ke[c];
    }
    for (std::size_t c = 0; c < 3; ++c) {
      double bounce = v.radiosity[c] - std::numbers::pi * m.ke[c];
      INFO("polygon " << poly.number << " vertex " << to_string(v.position) << " channel " << c << ": " << bounce << " vs "
                      << expected[c]);
      CHECK(std::abs(bounce - expected[c]) <= 1e-12 * std::max(1.0, expected[c]));
    }
    lit += expected[0] > 0;
    ++checked;
  }
  CHECK(checked >= 40);
  CHECK(lit >= 10); // the floor, walls and blocks see the light from most original vertices
  CHECK(contacts == 12); // 4 + 4 block corners on the floor, 4 light corners in the ceiling
}

TEST_CASE("vdhr: white furnace, radiance Ke/(1-ρ) = 2 at every vertex, corners and edges included, to 1e-9",
          "[radiosity][vdhr][furnace]") {
  for (bool inner : {false, true}) {
    INFO((inner ? "with the rotated inner box" : "empty box"));
    VdhrOptions o = quick();
    o.min_area = test::sanitized_build ? 1e-2 : 2e-3;
    o.eps = 2e-4; // far below what can be seen here, so that the box is refined and edges get vertices
    o.tolerance = 1e-12;
    o.max_iterations = 100;
    VdhrResult r = solve_vdhr(test::furnace(inner), o);
    INFO(r.stats.stop_reason);
    CHECK(r.stats.converged);
    double worst = 0, worst_sum = 0;
    int boundary = 0;
    for (const VdhrVertex& v : r.vertices) {
      for (double b : v.radiosity) worst = std::max(worst, std::abs(b / std::numbers::pi - 2));
      worst_sum = std::max(worst_sum, std::abs(v.form_factor_sum - 1));
      boundary += v.provenance.kind == ProvenanceKind::original;
    }
    INFO(r.vertices.size() << " vertices, worst |L - 2| " << worst << ", worst |ΣF - 1| " << worst_sum);
    CHECK(r.vertices.size() > static_cast<std::size_t>(boundary)); // refined beyond the corners
    CHECK(worst < 1e-9);
    CHECK(worst_sum < 1e-12);
    // A closed scene: nothing escapes
    CHECK(r.energy.escaped_w < 1e-9 * r.energy.emitted_w);
  }
}

TEST_CASE("vdhr: the same solution on one thread and on two", "[radiosity][vdhr][cornell]") {
  Scene scene = cornell_box();
  VdhrOptions o = quick();
  o.max_iterations = 2;
  o.threads = 1;
  VdhrResult one = solve_vdhr(scene, o);
  o.threads = 2;
  VdhrResult two = solve_vdhr(scene, o);
  REQUIRE(one.vertices.size() == two.vertices.size());
  CHECK(one.vertices.size() > 66); // refined beyond the original vertices
  for (std::size_t i = 0; i < one.vertices.size(); ++i) {
    CHECK(one.vertices[i].position == two.vertices[i].position);
    CHECK(one.vertices[i].radiosity == two.vertices[i].radiosity);
  }
  CHECK(one.stats.views == two.stats.views);
  CHECK(one.stats.polygon_polygon_links == two.stats.polygon_polygon_links);
}

TEST_CASE("vdhr: every vertex lies on its polygon, and says what created it", "[radiosity][vdhr][cornell]") {
  Scene scene = cornell_box();
  VdhrResult r = solve_vdhr(scene, quick());
  int grid = 0, contacts = 0, maxima = 0, events = 0;
  const Adjacency adjacency = Adjacency::build(scene);
  const SkeletonScene sk(scene, adjacency);
  for (const VdhrVertex& v : r.vertices) {
    const Polygon& poly = scene.polygons[static_cast<std::size_t>(v.polygon)];
    std::vector<Point_3> pts = scene.points_of(poly);
    INFO("polygon " << poly.number << " vertex " << to_string(v.position));
    CHECK(sgn(dot(poly.normal, v.position - pts[0])) == 0); // exactly on the plane
    bool corner = std::find(pts.begin(), pts.end(), v.position) != pts.end();
    if (v.provenance.kind == ProvenanceKind::original) CHECK(corner);
    else if (v.provenance.kind == ProvenanceKind::event && is_contact(v.provenance)) {
      // On a contact made a constraint: the generator is a polygon that holds the vertex too
      REQUIRE(v.provenance.generators.size() == 1);
      const std::uint32_t code = v.provenance.generators[0];
      bool held = false;
      for (int other : polygons_containing(scene, v.position))
        held = held || (other != v.polygon && scene.polygons[static_cast<std::size_t>(other)].number ==
                                                  static_cast<int>(internal::generator_index(code)));
      CHECK(held);
      ++contacts;
    } else if (v.provenance.kind == ProvenanceKind::event) {
      // On a discontinuity: an EV event's vertex lies exactly in the plane of its vertex and edge
      CHECK_FALSE(corner);
      if (std::optional<bool> on = on_ev_plane(scene, sk, v)) CHECK(*on);
      ++events;
    } else if (v.provenance.kind == ProvenanceKind::maximum) {
      // A light maximum: strictly inside, naming a polygon that this one exchanges light with
      REQUIRE(v.provenance.generators.size() == 1);
      bool source = false;
      for (const Polygon& p : scene.polygons)
        source = source || (p.number == static_cast<int>(v.provenance.generators[0]) && p.number != poly.number);
      CHECK(source);
      CHECK_FALSE(corner);
      ++maxima;
    } else {
      CHECK(v.provenance.kind == ProvenanceKind::grid);
      CHECK_FALSE(corner);
      ++grid;
    }
    for (double b : v.radiosity) CHECK(std::isfinite(b));
  }
  CHECK(grid > 0);
  CHECK(contacts >= 12);
  CHECK(maxima == static_cast<int>(r.stats.maxima));
  CHECK(maxima > 0); // the light's peak on the floor at least
  CHECK((events == 0 || r.stats.discontinuity_segments > 0));
  CHECK(r.mesh.triangles.size() == r.stats.leaves);
}

TEST_CASE("vdhr: energy balance at convergence on the Cornell box", "[radiosity][vdhr][cornell]") {
  if (test::sanitized_build) return; // converging takes the optimised build's speed
  Scene scene = cornell_box();
  VdhrOptions o = quick();
  o.max_iterations = 40;
  VdhrResult r = solve_vdhr(scene, o);
  INFO(r.stats.stop_reason);
  CHECK(r.stats.converged);
  double balance = r.energy.balance_w() / r.energy.emitted_w;
  INFO("emitted " << r.energy.emitted_w << " absorbed " << r.energy.absorbed_w << " escaped " << r.energy.escaped_w);
  CHECK(std::abs(balance) < 0.02);
  CHECK(r.energy.escaped_w > 0); // the box is open at the front
  // Reciprocity of the polygon-level transfers, A_a F_ab = A_b F_ba, up to the linear
  // interpolation of the vertices' exact point form factors over the leaves: worst near contacts
  // (the floor and a block's face: F grows like log towards their common edge), so the test
  // bounds the total imbalance and states the worst pair
  double imbalance = 0, total = 0, worst = 0;
  for (const auto& [key, ab] : r.area_form_factors) {
    auto it = r.area_form_factors.find({key.second, key.first});
    double ba = it == r.area_form_factors.end() ? 0 : it->second;
    imbalance += std::abs(ab - ba) / 2;
    total += ab;
    worst = std::max(worst, std::abs(ab - ba) / std::max(ab, ba));
  }
  INFO("total imbalance " << imbalance / total << " of Σ A F, worst pair " << worst);
  CHECK(imbalance < 0.15 * total);
}

TEST_CASE("vdhr: where nothing reflects, one gather of emission and no refinement", "[radiosity][vdhr][effects]") {
  std::string obj = "mtllib m.mtl\nusemtl light\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 4 3 2\n"
                    "usemtl black\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 5 6 7 8\n";
  MtlResolver mtl = [](const std::string& n) -> std::optional<std::string> {
    if (n != "m.mtl") return std::nullopt;
    return std::string("newmtl light\nKd 0 0 0\nKe 1 1 1\nnewmtl black\nKd 0 0 0\n");
  };
  LoadResult lr = load_obj_text(obj, "black.obj", mtl);
  REQUIRE(lr.scene);
  VdhrResult r = solve_vdhr(*lr.scene, VdhrOptions{});
  CHECK(r.stats.iterations == 0);
  CHECK(r.stats.views == 0);
  CHECK(r.stats.pairs_black_receiver == 2);
  for (const VdhrVertex& v : r.vertices) CHECK(v.radiosity[0] == (v.polygon == 0 ? std::numbers::pi : 0.0));
  bool said = false;
  for (const EffectDecision& e : r.effects) said = said || (e.name == "interreflection" && !e.simulated);
  CHECK(said);
}

TEST_CASE("vdhr: a pair the skeleton's pair query rules out gets no link, and loses no light", "[radiosity][vdhr]") {
  // test::floor_under_slab(): the floor and the light face each other, but every segment between
  // them crosses the slab, so the floor receives nothing, with or without a link.
  Scene scene = test::load_ok(test::floor_under_slab());
  VdhrResult r = solve_vdhr(scene, quick());
  CHECK(r.stats.pairs_hidden == 1);
  CHECK(r.stats.skeleton_nodes > 0);
  for (const VdhrVertex& v : r.vertices)
    if (v.polygon == 0) CHECK(v.radiosity == Rgb{0, 0, 0});
  std::set<std::pair<int, int>> exchanging;
  for (const auto& [pair, aff] : r.area_form_factors) exchanging.insert(pair);
  CHECK_FALSE(exchanging.count({0, 1}));
  CHECK(exchanging.count({3, 1})); // the slab's top receives from the light
  bool reported = false;
  for (const EffectDecision& e : r.effects)
    if (e.name == "transfers between polygons no line joins") reported = !e.simulated && e.count == 1;
  CHECK(reported);
}

TEST_CASE("vdhr: absurd options are refused", "[radiosity][vdhr]") {
  Scene scene = cornell_box();
  auto refused = [&](auto change) {
    VdhrOptions o;
    change(o);
    CHECK_THROWS_AS(solve_vdhr(scene, o), std::invalid_argument);
  };
  refused([](VdhrOptions& o) { o.eps = 0; });
  refused([](VdhrOptions& o) { o.eps = std::nan(""); });
  refused([](VdhrOptions& o) { o.min_area = 1; });
  refused([](VdhrOptions& o) { o.tolerance = -1; });
  refused([](VdhrOptions& o) { o.max_iterations = -1; });
  refused([](VdhrOptions& o) { o.coarse_passes = 0; });
  refused([](VdhrOptions& o) { o.threads = 0; });
}

TEST_CASE("vdhr --ff rays:N: shadow rays stand in for the exact views, close to them, the same on any thread count",
          "[radiosity][vdhr][rays]") {
  // A light over a floor with a blocker between, nothing touching: away from contacts, where the
  // one-sided limits concentrate the kernel where uniform samples do not go, rays estimate well
  Scene scene = test::load_ok(test::light_over_blocker() +
                              "o floor\nusemtl white\nv -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\nf -4 -3 -2 -1\n");
  const int floor = 2;
  VdhrOptions o = quick();
  o.max_iterations = 2;
  VdhrResult exact = solve_vdhr(scene, o);
  o.ff_rays = 4096;
  o.threads = 1;
  VdhrResult one = solve_vdhr(scene, o);
  o.threads = 2;
  VdhrResult two = solve_vdhr(scene, o);
  CHECK(one.stats.views_by_rays > 0);
  CHECK(one.stats.rays > 0);
  CHECK(exact.stats.views_by_rays == 0);
  REQUIRE(one.vertices.size() == two.vertices.size());
  for (std::size_t i = 0; i < one.vertices.size(); ++i) CHECK(one.vertices[i].radiosity == two.vertices[i].radiosity);
  // The floor's vertices both solutions have, compared
  std::map<std::string, double> by_position;
  for (const VdhrVertex& v : exact.vertices)
    if (v.polygon == floor) by_position[to_string(v.position)] = v.radiosity[0];
  int compared = 0, differ = 0;
  double worst = 0;
  for (const VdhrVertex& v : one.vertices) {
    auto it = by_position.find(to_string(v.position));
    if (v.polygon != floor || it == by_position.end() || !(it->second > 0.05)) continue; // lit points
    ++compared;
    differ += it->second != v.radiosity[0];
    worst = std::max(worst, std::abs(v.radiosity[0] - it->second) / it->second);
  }
  INFO("compared " << compared << ", worst relative difference " << worst);
  CHECK(compared >= 9);
  CHECK(differ > 0);    // the estimates are not the exact values
  CHECK(worst < 0.03);  // 4096 stratified rays per element
}

TEST_CASE("vdhr: the furnished room's contacts become mesh constraints, the rest is reported", "[radiosity][vdhr][furnished]") {
  // Furniture standing on the floor and against the walls: each contact segment inside a polygon
  // is a constraint; a witness that does not lie inside its polygon is skipped and counted, never
  // an error
  if (test::sanitized_build) return; // 7 s optimised; the sanitizers' tenfold would cost CI minutes
  Scene scene = furnished_room();
  VdhrOptions o;
  o.max_iterations = 0;
  o.coarse_passes = 1;
  VdhrResult r = solve_vdhr(scene, o);
  CHECK(r.stats.contact_segments > 50);
  int events = 0;
  for (const VdhrVertex& v : r.vertices) {
    const Polygon& poly = scene.polygons[static_cast<std::size_t>(v.polygon)];
    CHECK(sgn(dot(poly.normal, v.position - scene.points_of(poly)[0])) == 0);
    if (v.provenance.kind == ProvenanceKind::event) ++events;
    for (double b : v.radiosity) CHECK(std::isfinite(b));
  }
  CHECK(events > 0);
  bool reported = false;
  for (const auto& e : r.effects) reported = reported || (e.name == "radiosity jumps where polygons touch" && e.simulated);
  CHECK(reported);
}

TEST_CASE("vdhr --precision mpfr:BITS: the exact views' form factors in MPFR give the double solution to 1e-12",
          "[radiosity][vdhr][cornell][mpfr]") {
  Scene scene = cornell_box();
  VdhrOptions o;
  o.max_iterations = test::sanitized_build ? 0 : 1;
  VdhrResult in_double = solve_vdhr(scene, o);
  o.mpfr_bits = 128;
  VdhrResult in_mpfr = solve_vdhr(scene, o);
  CHECK(in_mpfr.stats.views_mpfr > 0);
  CHECK(in_double.stats.views_mpfr == 0);
  CHECK(in_mpfr.stats.mpfr_max_difference < 1e-12); // the double contour is that close on these views
  REQUIRE(in_mpfr.vertices.size() == in_double.vertices.size());
  for (std::size_t i = 0; i < in_mpfr.vertices.size(); ++i)
    for (std::size_t c = 0; c < 3; ++c)
      CHECK(std::abs(in_mpfr.vertices[i].radiosity[c] - in_double.vertices[i].radiosity[c]) <=
            1e-12 * std::max(1.0, in_double.vertices[i].radiosity[c]));
}

TEST_CASE("vdhr --predicates inexact: views in double on the same mesh give the exact solution to the boundary step",
          "[radiosity][vdhr][cornell][inexact]") {
  // Coarse lighting only, so both solves gather at the same vertices. Interior vertices see the
  // same region in double (tests/view/test_double_view.cpp: to 1e-14); boundary vertices look
  // from 2^-20 of the scene's size inside their polygon instead of taking the limit, which moves
  // a form factor by about that fraction of the source's subtended size: 1e-4 of the brightest
  // vertex bounds both.
  Scene scene = cornell_box();
  VdhrOptions o;
  o.max_iterations = 0;
  VdhrResult exact = solve_vdhr(scene, o);
  o.inexact = true;
  VdhrResult inexact = solve_vdhr(scene, o);
  CHECK(inexact.stats.views_inexact > 0);
  CHECK(exact.stats.views_inexact == 0);
  CHECK(inexact.stats.views_inexact_failed <= inexact.stats.views_inexact);
  REQUIRE(inexact.vertices.size() == exact.vertices.size());
  double brightest = 0;
  for (const VdhrVertex& v : exact.vertices) brightest = std::max({brightest, v.radiosity[0], v.radiosity[1], v.radiosity[2]});
  for (std::size_t i = 0; i < exact.vertices.size(); ++i) {
    REQUIRE(inexact.vertices[i].position == exact.vertices[i].position);
    INFO("vertex " << i << " polygon " << exact.vertices[i].polygon << " at " << to_real(exact.vertices[i].position.x) << ", "
                   << to_real(exact.vertices[i].position.y) << ", " << to_real(exact.vertices[i].position.z) << " provenance "
                   << static_cast<int>(exact.vertices[i].provenance.kind) << " B " << exact.vertices[i].radiosity[1] << " ff sum " << exact.vertices[i].form_factor_sum << " vs " << inexact.vertices[i].form_factor_sum);
    for (std::size_t c = 0; c < 3; ++c)
      CHECK(std::abs(inexact.vertices[i].radiosity[c] - exact.vertices[i].radiosity[c]) <= 1e-4 * brightest);
  }
  bool reported = false;
  for (const EffectDecision& e : inexact.effects) reported = reported || (e.name == "views in floating point" && e.simulated);
  CHECK(reported);
}

namespace {

/// The vertices vdhr inserted at light maxima.
std::vector<VdhrVertex> maxima_of(const VdhrResult& r) {
  std::vector<VdhrVertex> out;
  for (const VdhrVertex& v : r.vertices)
    if (v.provenance.kind == ProvenanceKind::maximum) out.push_back(v);
  return out;
}

/// A floor [-4,4]^2 at z = 0 facing up (polygon 0) under a light (polygon 1, number 1) given by
/// its four vertex lines.
Scene floor_under(const std::string& light_vertices) {
  return test::load_ok("mtllib std.mtl\no floor\nusemtl white\nv -4 -4 0\nv 4 -4 0\nv 4 4 0\nv -4 4 0\nf -4 -3 -2 -1\n"
                       "o light\nusemtl light\n" + light_vertices + "f -4 -3 -2 -1\n");
}

} // namespace

TEST_CASE("vdhr light maxima: below a square light, at its foot by symmetry, none with --no-maxima",
          "[radiosity][vdhr][maxima]") {
  // The light [-1,1]^2 at z = 2 facing down: the floor's unoccluded form factor is symmetric under
  // x -> -x and y -> -y and peaks at the origin, which no vertex of the floor's mesh samples
  Scene scene = floor_under("v -1 -1 2\nv -1 1 2\nv 1 1 2\nv 1 -1 2\n");
  VdhrOptions o = quick();
  o.max_iterations = 1;
  VdhrResult r = solve_vdhr(scene, o);
  std::vector<VdhrVertex> m = maxima_of(r);
  REQUIRE(m.size() == 1);
  CHECK(r.stats.maxima == 1);
  CHECK(m[0].polygon == 0);
  CHECK(m[0].provenance.generators == std::vector<std::uint32_t>{1}); // the light's number
  CHECK(std::abs(to_real(m[0].position.x)) < 1e-4);
  CHECK(std::abs(to_real(m[0].position.y)) < 1e-4);
  CHECK(m[0].position.z == 0);
  o.maxima = false;
  VdhrResult without = solve_vdhr(scene, o);
  CHECK(maxima_of(without).empty());
  CHECK(without.stats.maxima == 0);
}

TEST_CASE("vdhr light maxima: under a tilted light, a local maximum of the exact unoccluded form factor",
          "[radiosity][vdhr][maxima]") {
  // The light tilted about the y axis (z from 1.5 to 2.5 across x in [-1, 1]), facing down and
  // toward +x: no symmetry says where the floor's form factor peaks, so check the inserted point
  // against its neighbours with the exact contour formula (an independent evaluation)
  Scene scene = floor_under("v -1 -1 1.5\nv -1 1 1.5\nv 1 1 2.5\nv 1 -1 2.5\n");
  REQUIRE(scene.polygons[1].normal.z < 0);
  VdhrOptions o = quick();
  o.max_iterations = 1;
  std::vector<VdhrVertex> m = maxima_of(solve_vdhr(scene, o));
  REQUIRE(m.size() == 1);
  const Region3 light = whole_polygon(scene, scene.polygons[1]);
  const Vector_3 up{0, 0, 1};
  auto f = [&](const Point_3& p) { return contour_form_factor(light, p, up).value; };
  const Real at = f(m[0].position);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      if (dx == 0 && dy == 0) continue;
      Rational sx(dx, 100), sy(dy, 100);
      sx.canonicalize();
      sy.canonicalize();
      Point_3 q{m[0].position.x + sx, m[0].position.y + sy, 0};
      INFO(dx << ", " << dy);
      CHECK(f(q) <= at);
    }
}
