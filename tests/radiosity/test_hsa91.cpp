// The hsa91 baseline against what mathematics says: the white furnace (radiance Ke/(1-ρ) in a
// closed box whatever blocks inside), energy balance, reciprocity, and effects decided exactly.
#include "penumbra/radiosity/hsa91.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include "support/box_scenes.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

Scene furnace(bool blocker) {
  std::string obj = "mtllib f.mtl\n" + box("room", axis_box(0, 1), true);
  if (blocker) obj += box("block", rotated_box(), false);
  MtlResolver mtl = [](const std::string& n) -> std::optional<std::string> {
    if (n != "f.mtl") return std::nullopt;
    return std::string("newmtl grey\nKd 0.5 0.5 0.5\nKe 1 1 1\n");
  };
  LoadResult r = load_obj_text(obj, "furnace.obj", mtl);
  for (const Diagnostic& d : r.diagnostics) UNSCOPED_INFO(format(d));
  REQUIRE(r.scene);
  return std::move(*r.scene);
}

double max_deviation(const SolutionMesh& m, double expected) {
  double worst = 0;
  for (const Rgb& r : m.radiance)
    for (double c : r) worst = std::max(worst, std::abs(c - expected) / expected);
  return worst;
}

} // namespace

TEST_CASE("white furnace: radiance Ke/(1-ρ) = 2 everywhere in a closed box", "[radiosity][hsa91]") {
  SECTION("empty box: no shaft can be blocked, so no ray is cast") {
    Hsa91Options o;
    o.min_area = 1e-3;
    o.eps = 0.005;
    Hsa91Result r = solve_hsa91(furnace(false), o);
    INFO("max deviation " << max_deviation(r.mesh, 2));
    CHECK(r.stats.rays == 0);
    CHECK(r.stats.pairs_maybe_occluded == 0);
    CHECK(r.stats.pairs_unoccluded == 15); // 6 walls, every pair but a wall with itself faces
    CHECK(max_deviation(r.mesh, 2) < 0.05);
  }
  SECTION("with a rotated inner box: the deviation measures form factor and visibility error, and falls with refinement") {
    Scene s = furnace(true);
    std::vector<double> deviations;
    for (double min_area : {3e-2, 3e-3, 3e-4}) {
      Hsa91Options o;
      o.min_area = min_area;
      o.eps = 0.005;
      o.rays_per_link = 16;
      Hsa91Result r = solve_hsa91(s, o);
      double dev = max_deviation(r.mesh, 2);
      INFO("min_area " << min_area << ": " << r.stats.leaves << " leaves, max deviation " << dev);
      CHECK(r.stats.rays > 0);
      deviations.push_back(dev);
    }
    // Ray noise keeps the finest two close; the trend from coarse to fine must be a clear fall
    CHECK(deviations.back() < 0.5 * deviations.front());
    CHECK(deviations.back() < 0.05);
  }
}

TEST_CASE("energy balance and reciprocity on the Cornell box", "[radiosity][hsa91][cornell]") {
  Scene s = cornell_box();
  Hsa91Options o;
  o.min_area = 3e-4;
  o.eps = 0.005;
  Hsa91Result r = solve_hsa91(s, o);
  INFO("emitted " << r.energy.emitted_w << " absorbed " << r.energy.absorbed_w << " escaped " << r.energy.escaped_w);
  // Emitted = π Ke A for the light: Ke mean (17+12+4)/3 = 11, A = 130 × 105 = 13650 (mm²)
  CHECK(r.energy.emitted_w == Approx(std::numbers::pi * 11 * 13650).epsilon(1e-9));
  CHECK(r.energy.escaped_w > 0); // the box is open at the front
  CHECK(std::abs(r.energy.balance_w()) < 0.05 * r.energy.emitted_w);
  // Reciprocity of the polygon-level transfers, to the estimate's noise
  int checked = 0;
  for (const auto& [pair, aff] : r.area_form_factors) {
    auto it = r.area_form_factors.find({pair.second, pair.first});
    if (it == r.area_form_factors.end() || aff < 1e3) continue;
    INFO("polygons " << pair.first << ", " << pair.second << ": " << aff << " vs " << it->second);
    CHECK(aff == Approx(it->second).epsilon(0.15));
    ++checked;
  }
  CHECK(checked > 20);
}

TEST_CASE("effects: pairs facing away and unoccluded shafts are decided exactly", "[radiosity][shaft]") {
  Scene s = cornell_box();
  // Floor (0) and ceiling (2) face each other; the blocks stand between them
  CHECK(can_exchange(s, 0, 2));
  ShaftCuller shafts(s);
  CHECK_FALSE(shafts.potential_blockers(0, 2).empty());
  // The light and the ceiling are coplanar: no exchange
  CHECK_FALSE(can_exchange(s, 1, 2));
  // A wall sharing an edge with the floor touches the floor-back wall shaft only on its boundary
  std::vector<Point_3> a{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, b{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Point_3> side{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}}, inside{{Rational(1, 2), Rational(1, 10), Rational(9, 10)},
                                                                     {Rational(1, 2), Rational(9, 10), Rational(9, 10)},
                                                                     {Rational(1, 2), Rational(1, 10), Rational(1, 2)}};
  CHECK_FALSE(meets_hull_interior(a, b, side));
  CHECK(meets_hull_interior(a, b, inside));
}

TEST_CASE("absurd options are refused", "[radiosity][hsa91]") {
  Scene s = furnace(false);
  auto with = [](auto f) {
    Hsa91Options o;
    f(o);
    return o;
  };
  CHECK_THROWS_AS(solve_hsa91(s, with([](Hsa91Options& o) { o.eps = 0; })), std::invalid_argument);
  CHECK_THROWS_AS(solve_hsa91(s, with([](Hsa91Options& o) { o.min_area = 1.5; })), std::invalid_argument);
  CHECK_THROWS_AS(solve_hsa91(s, with([](Hsa91Options& o) { o.rays_per_link = 0; })), std::invalid_argument);
  CHECK_THROWS_AS(solve_hsa91(s, with([](Hsa91Options& o) { o.max_iterations = 0; })), std::invalid_argument);
}

TEST_CASE("bounces that cannot be seen are skipped, with the reason", "[radiosity][hsa91][effects]") {
  // The Cornell geometry with walls of Kd 1e-4: interreflection is bounded (ρ_max/(1-ρ_max) times the
  // brightest reflected radiosity, about 22 times the mean here) far below 2% of what the lit
  // surfaces show. With the real materials it is not.
  auto solve_with = [](const std::string& mtl_text) {
    MtlResolver mtl = [mtl_text](const std::string&) -> std::optional<std::string> { return mtl_text; };
    LoadResult lr = load_obj_text(std::string(cornell_box_obj_text()), "dark.obj", mtl);
    REQUIRE(lr.scene);
    Hsa91Options o;
    o.min_area = 3e-3;
    return solve_hsa91(*lr.scene, o);
  };
  Hsa91Result dark = solve_with("newmtl white\nKd 0.0001 0.0001 0.0001\nnewmtl red\nKd 0.0001 0 0\nnewmtl green\nKd 0 0.0001 0\n"
                                "newmtl light\nKd 0.0001 0.0001 0.0001\nKe 17 12 4\n");
  CHECK_FALSE(dark.stats.bounces_simulated);
  CHECK(dark.stats.iterations == 1);
  CHECK(dark.stats.bounce_reason.find("no bounce can be seen") != std::string::npos);
  Hsa91Result real = solve_with(std::string(cornell_box_mtl_text()));
  CHECK(real.stats.bounces_simulated);
  CHECK(real.stats.iterations > 1);
}
