// The floating-point view (`solve --predicates inexact`) against the exact view it stands in for:
// on generic viewpoints, the same form factor to rounding (the exact view's through the contour
// formula in double); where exact arithmetic says polygons meet (faces sharing an edge, seen from
// inside a block), what rounding does there is measured in docs/results.md, not asserted here.
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/view/double_view.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/scene_text.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace penumbra;

namespace {

/// F of a double region from its viewpoint with receiver normal n.
double double_ff(const DoubleRegion& r, const Vec3& n) {
  std::vector<std::vector<Vec3>> loops;
  for (const std::vector<Vec3>& loop : r.loops) {
    loops.emplace_back();
    for (const Vec3& x : loop) loops.back().push_back({x[0] - r.viewpoint[0], x[1] - r.viewpoint[1], x[2] - r.viewpoint[2]});
  }
  return StoredContour(std::move(loops), true).form_factor(n);
}

} // namespace

TEST_CASE("double view: the form factor of the exact view to rounding, under a blocker, from a lattice of floor points",
          "[view][double]") {
  // The light [-1,1]^2 at z = 2 over the blocker [-1/4,1/4]^2 at z = 1: floor points (i/7, j/7, 0)
  // on a lattice not aligned with the blocker's edges are lit or in penumbra (no point of the
  // floor is in umbra: the blocker seen from it covers at most [-1/2,1/2]^2 of the light)
  Scene scene = test::load_ok(test::light_over_blocker());
  ExactViewer exact(scene);
  DoubleViewer inexact(scene);
  const Element light = Element::whole(scene, 0);
  const std::vector<int> list{1};
  const Vec3 up{0, 0, 1};
  int lit = 0, penumbra = 0;
  double worst = 0;
  for (int i = -14; i <= 14; ++i)
    for (int j = -14; j <= 14; ++j) {
      Rational x(i, 7), y(j, 7);
      x.canonicalize();
      y.canonicalize();
      Point_3 p{x, y, 0};
      VisibleRegion e = exact.visible_region(light, p, list);
      DoubleRegion d = inexact.view(light, p, std::span<const int>(list));
      INFO(i << ", " << j);
      REQUIRE_FALSE(d.failed);
      double fe = store_contour(e).form_factor(up), fd = double_ff(d, up);
      CHECK(std::abs(fd - fe) <= 1e-12 + 1e-9 * fe);
      worst = std::max(worst, std::abs(fd - fe));
      CHECK(d.unoccluded == e.unoccluded);
      lit += e.unoccluded;
      penumbra += fe > 0 && !e.unoccluded;
    }
  INFO("largest |F_double - F_exact| " << worst); // 1.9e-16 when written
  CHECK(lit > 0);
  CHECK(penumbra > 0);
}

TEST_CASE("double view: the Cornell box's views from random floor and wall points agree with the exact ones",
          "[view][double][cornell]") {
  // Random points with dyadic coordinates, every polygon a candidate (the box query), every
  // source: generic configurations, where rounding moves a view's vertices by ulps only
  Scene scene = cornell_box();
  ExactViewer exact(scene);
  DoubleViewer inexact(scene);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(1, 4095);
  int checked = 0, occluded = 0;
  double worst = 0;
  for (int k = 0; k < 40; ++k) {
    // the floor is y = 0 over about [0, 549.6] x [0, 559.2]: points at (x, 0, z), x and z
    // multiples of 1/8, outside the blocks' footprints (where the whole ceiling is hidden: seen
    // from inside a block, the faces meeting at its edges are what rounding opens, docs/results.md)
    Rational x(2 * coord(rng) % 4391 + 1, 8), z(2 * coord(rng) % 4473 + 1, 8);
    x.canonicalize(); // GMP's rationals must be in lowest terms
    z.canonicalize();
    Point_3 p{x, 0, z};
    const Vec3 n{0, 1, 0};
    const int ceiling = 2;
    REQUIRE(scene.polygons[ceiling].normal.y < 0);
    if (exact.visible_region(ceiling, p).loops.empty()) continue;
    for (int s = 0; s < static_cast<int>(scene.polygons.size()); ++s) {
      if (exact.side(s, p) != ViewpointSide::in_front) continue;
      const Element source = Element::whole(scene, s);
      VisibleRegion e = exact.visible_region(source, p);
      DoubleRegion d = inexact.view(source, p, std::nullopt);
      INFO("point " << k << " source " << s);
      REQUIRE_FALSE(d.failed);
      double fe = store_contour(e).form_factor(n), fd = double_ff(d, n);
      CHECK(std::abs(fd - fe) <= 1e-12 + 1e-9 * fe);
      worst = std::max(worst, std::abs(fd - fe));
      ++checked;
      occluded += !e.unoccluded;
    }
  }
  INFO("largest |F_double - F_exact| " << worst); // 3.2e-15 when written
  CHECK(checked > 100);
  CHECK(occluded > 0);
}

TEST_CASE("double view: nothing from behind or in the source's plane, and bad input refused", "[view][double]") {
  Scene scene = test::load_ok(test::light_over_blocker());
  DoubleViewer inexact(scene);
  const Element light = Element::whole(scene, 0);
  CHECK(inexact.view(light, Point_3{0, 0, 3}, std::nullopt).loops.empty()); // behind the light
  CHECK(inexact.view(light, Point_3{5, 0, 2}, std::nullopt).loops.empty()); // in its plane
  CHECK_THROWS_AS(inexact.view(Element{7, light.points}, Point_3{0, 0, 0}, std::nullopt), std::out_of_range);
  CHECK_THROWS_AS(inexact.view(Element{0, {light.points[0], light.points[1]}}, Point_3{0, 0, 0}, std::nullopt),
                  std::invalid_argument);
}
