// Ward's tone map (paper sec. 6.1): the formula against hand-computed values, the adaptation
// luminance (log-average, area-weighted, emitters excluded) and the properties Ward designed it for.
// Expected values were computed with mpmath at 30 digits from the formula
//     sf = [(1.219 + (L_dmax/2)^0.4) / (1.219 + L_wa^0.4)]^2.5 / L_dmax.
#include "penumbra/radiosity/tone_map.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace penumbra;

namespace {

/// A triangle of the given area in the plane z = 0 with the same radiance at its three vertices.
void add_triangle(SolutionMesh& mesh, double area, const Rgb& radiance, bool emitter, double x0 = 0) {
  const int base = static_cast<int>(mesh.positions.size());
  const double side = std::sqrt(2 * area); // right isosceles triangle: area side²/2
  mesh.positions.push_back({x0, 0, 0});
  mesh.positions.push_back({x0 + side, 0, 0});
  mesh.positions.push_back({x0, side, 0});
  for (int k = 0; k < 3; ++k) mesh.radiance.push_back(radiance);
  mesh.triangles.push_back({base, base + 1, base + 2});
  mesh.triangle_polygon.push_back(static_cast<int>(mesh.triangle_polygon.size()));
  mesh.triangle_level.push_back(0);
  mesh.triangle_emitter.push_back(emitter);
}

Rgb grey(double r) { return {r, r, r}; }

/// Grey radiance whose luminance is `cd` cd/m² with the default efficacy 179 lm/W.
Rgb grey_of_luminance(double cd) { return grey(cd / 179); }

} // namespace

TEST_CASE("Ward scale factor matches hand-computed values", "[tonemap]") {
  CHECK(ToneMap(100).scale_factor() == Approx(0.00567197577373806130308720233336).epsilon(1e-13));
  CHECK(ToneMap(1).scale_factor() == Approx(0.120260454377602198871100705953).epsilon(1e-13));
  CHECK(ToneMap(8).scale_factor() == Approx(0.0380427088356389815536501748174).epsilon(1e-13));
  CHECK(ToneMap(1e-4).scale_factor() == Approx(0.510930004926931376016167237766).epsilon(1e-13));
  ToneMapOptions bright;
  bright.display_max_luminance = 300;
  CHECK(ToneMap(1000, bright).scale_factor() == Approx(0.000607652336393894063959687069985).epsilon(1e-13));

  // Adapted to half the display's maximum, a world luminance L_dmax/2 shows at exactly half the range
  CHECK(ToneMap(50).scale_factor() == Approx(0.01).epsilon(1e-14));
  CHECK(ToneMap(50).display_value(50) == Approx(0.5).epsilon(1e-14));
  CHECK(ToneMap(50).display_luminance(50) == Approx(50).epsilon(1e-14));
}

TEST_CASE("a uniform scene maps to the hand-computed display value", "[tonemap]") {
  // Two non-emitting triangles of luminance 100 cd/m²: L_wa = 100
  SolutionMesh mesh;
  add_triangle(mesh, 2.0, grey_of_luminance(100), false);
  add_triangle(mesh, 0.5, grey_of_luminance(100), false, 10);
  CHECK(world_adaptation_luminance(mesh) == Approx(100).epsilon(1e-13));
  const ToneMap tm = ToneMap::for_solution(mesh);
  CHECK(tm.world_adaptation_luminance() == Approx(100).epsilon(1e-13));
  CHECK(tm.luminance(grey_of_luminance(100)) == Approx(100).epsilon(1e-14));
  CHECK(tm.display_luminance(100) == Approx(56.7197577373806130308720233336).epsilon(1e-12));
  const Rgb d = tm.display(grey_of_luminance(100));
  for (double c : d) CHECK(c == Approx(0.567197577373806130308720233336).epsilon(1e-12));
}

TEST_CASE("luminance uses the Rec. 709 weights and the luminous efficacy", "[tonemap]") {
  const ToneMap tm(10);
  CHECK(tm.luminance({1, 0, 0}) == Approx(179 * 0.2126));
  CHECK(tm.luminance({0, 1, 0}) == Approx(179 * 0.7152));
  CHECK(tm.luminance({0, 0, 1}) == Approx(179 * 0.0722));
  // The Cornell light, Ke = (17, 12, 4) W/(m² sr)
  CHECK(tm.luminance({17, 12, 4}) == Approx(2234.8866).epsilon(1e-12));
  ToneMapOptions peak;
  peak.luminous_efficacy = 683;
  CHECK(ToneMap(10, peak).luminance({1, 1, 1}) == Approx(683));
}

TEST_CASE("the adaptation luminance excludes emitters", "[tonemap]") {
  SolutionMesh mesh;
  add_triangle(mesh, 1.0, grey_of_luminance(4), false);
  add_triangle(mesh, 1.0, grey_of_luminance(9), false, 10);
  const double without = world_adaptation_luminance(mesh);
  CHECK(without == Approx(6).epsilon(1e-13)); // sqrt(4 * 9)
  add_triangle(mesh, 50.0, {17, 12, 4}, true, 20);
  CHECK(world_adaptation_luminance(mesh) == Approx(without).epsilon(1e-15));
  // The same triangle not flagged as an emitter dominates the average
  mesh.triangle_emitter.back() = false;
  CHECK(world_adaptation_luminance(mesh) > 1000);
}

TEST_CASE("the adaptation luminance is an area-weighted log-average", "[tonemap]") {
  // Areas 1 and 3, luminances 1 and 16: exp((ln 1 + 3 ln 16) / 4) = 16^(3/4) = 8
  SolutionMesh mesh;
  add_triangle(mesh, 1.0, grey_of_luminance(1), false);
  add_triangle(mesh, 3.0, grey_of_luminance(16), false, 10);
  CHECK(world_adaptation_luminance(mesh) == Approx(8).epsilon(1e-13));
  CHECK(ToneMap::for_solution(mesh).scale_factor() == Approx(0.0380427088356389815536501748174).epsilon(1e-12));

  // A triangle's luminance is that of the mean of its vertex radiances: vertices 0, 0, 3 -> 1
  SolutionMesh ramp;
  add_triangle(ramp, 1.0, grey(0), false);
  ramp.radiance[2] = grey_of_luminance(3);
  CHECK(world_adaptation_luminance(ramp) == Approx(1).epsilon(1e-13));

  // Degenerate (zero-area) triangles carry no weight
  SolutionMesh with_sliver = mesh;
  add_triangle(with_sliver, 0.0, grey_of_luminance(1e6), false, 20);
  CHECK(world_adaptation_luminance(with_sliver) == Approx(8).epsilon(1e-13));
}

TEST_CASE("black surfaces are floored in the log-average", "[tonemap]") {
  SolutionMesh black;
  add_triangle(black, 1.0, grey(0), false);
  CHECK(world_adaptation_luminance(black) == Approx(1e-4).epsilon(1e-13));
  // Half the area black, half at 1 cd/m²: exp((ln 1e-4 + ln 1) / 2) = 1e-2
  add_triangle(black, 1.0, grey_of_luminance(1), false, 10);
  CHECK(world_adaptation_luminance(black) == Approx(1e-2).epsilon(1e-12));
  // No non-emitting area at all: the floor
  SolutionMesh lights_only;
  add_triangle(lights_only, 1.0, {17, 12, 4}, true);
  CHECK(world_adaptation_luminance(lights_only) == Approx(1e-4).epsilon(1e-13));
  CHECK(world_adaptation_luminance(SolutionMesh{}) == Approx(1e-4).epsilon(1e-13));
  ToneMapOptions floor;
  floor.log_floor = 0.5;
  CHECK(world_adaptation_luminance(SolutionMesh{}, floor) == Approx(0.5));
  CHECK(ToneMap(0, floor).world_adaptation_luminance() == Approx(0.5));
}

TEST_CASE("display values are monotone in world luminance and fall with adaptation", "[tonemap]") {
  const ToneMap tm(30);
  double previous = -1;
  for (double l = 0; l < 1e4; l = l * 1.7 + 0.01) {
    const double d = tm.display_value(l);
    CHECK(d > previous);
    previous = d;
  }
  double previous_sf = std::numeric_limits<double>::infinity();
  for (double lwa = 1e-4; lwa < 1e6; lwa *= 3) {
    const double sf = ToneMap(lwa).scale_factor();
    CHECK(sf < previous_sf);
    previous_sf = sf;
  }
}

TEST_CASE("a brighter scene looks brighter, but less than proportionally (not scale invariant)", "[tonemap]") {
  // Scaling all radiance by k > 1 scales L_wa by k; a surface's display value grows, by less than k
  SolutionMesh mesh;
  add_triangle(mesh, 1.0, grey(0.1), false);
  add_triangle(mesh, 2.0, grey(0.4), false, 10);
  for (double k : {1.5, 2.0, 10.0, 1000.0}) {
    SolutionMesh scaled = mesh;
    for (Rgb& r : scaled.radiance)
      for (double& c : r) c *= k;
    const ToneMap before = ToneMap::for_solution(mesh), after = ToneMap::for_solution(scaled);
    CHECK(after.world_adaptation_luminance() == Approx(k * before.world_adaptation_luminance()).epsilon(1e-12));
    const double d0 = before.display_unclamped(grey(0.4))[0];
    const double d1 = after.display_unclamped(grey(0.4 * k))[0];
    CHECK(d1 > d0);
    CHECK(d1 < k * d0);
  }
}

TEST_CASE("display clamps to [0, 1], one factor for all channels", "[tonemap]") {
  const ToneMap tm(50); // sf = 0.01: display = 1.79 · radiance
  const Rgb d = tm.display({0.1, 0.2, 1.0});
  CHECK(d[0] == Approx(0.179).epsilon(1e-13));
  CHECK(d[1] == Approx(0.358).epsilon(1e-13));
  CHECK(d[2] == 1.0);
  CHECK(tm.display_unclamped({0.1, 0.2, 1.0})[2] == Approx(1.79).epsilon(1e-13));
  CHECK(tm.display({-1, 0, std::nan("")}) == Rgb{0, 0, 0});
}

TEST_CASE("tone map rejects bad parameters and inconsistent meshes", "[tonemap]") {
  CHECK_THROWS_AS(ToneMap(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(ToneMap(std::numeric_limits<double>::infinity()), std::invalid_argument);
  ToneMapOptions o;
  o.display_max_luminance = 0;
  CHECK_THROWS_AS(ToneMap(1, o), std::invalid_argument);
  o = {};
  o.luminous_efficacy = -1;
  CHECK_THROWS_AS(ToneMap(1, o), std::invalid_argument);
  o = {};
  o.log_floor = 0;
  CHECK_THROWS_AS(ToneMap(1, o), std::invalid_argument);

  SolutionMesh mesh;
  add_triangle(mesh, 1.0, grey(1), false);
  SolutionMesh bad = mesh;
  bad.radiance.pop_back();
  CHECK_THROWS_AS(world_adaptation_luminance(bad), std::invalid_argument);
  bad = mesh;
  bad.triangle_emitter.clear();
  CHECK_THROWS_AS(world_adaptation_luminance(bad), std::invalid_argument);
  bad = mesh;
  bad.triangles[0][1] = 7;
  CHECK_THROWS_AS(world_adaptation_luminance(bad), std::invalid_argument);
  bad = mesh;
  bad.radiance[0][0] = std::nan("");
  CHECK_THROWS_AS(world_adaptation_luminance(bad), std::invalid_argument);
}
