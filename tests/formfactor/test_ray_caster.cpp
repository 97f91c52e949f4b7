// The Embree ray-cast estimator: it converges to the exact contour value, with and without a
// blocker whose visible region is derived by hand, and its error falls at least like 1/sqrt(N).
// Seeded; the statistical bounds have wide margins (means over 20 seeds).
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/kernel_moment.hpp"
#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include "closed_forms.hpp"
#include "support/run.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace penumbra;
using namespace penumbra::test;

namespace {

// Light [-1,1]^2 at z = 2 facing down (polygon 0); blocker [-1/4,1/4]^2 at z = 1 (polygon 1).
const std::string blocker_scene = light_over_blocker();

std::vector<Point_3> ceiling_rect(const Rational& x0, const Rational& x1, const Rational& y0, const Rational& y1,
                                  const Rational& z) {
  return quad(Point_3{x0, y0, z}, Vector_3{0, y1 - y0, 0}, Vector_3{x1 - x0, 0, 0});
}

/// Mean absolute error over `seeds` seeds.
double mean_error(const RayCaster& rc, int source, const Point_3& p, const Vector_3& n, int rays, double exact,
                  Visibility v, int seeds = 20) {
  double sum = 0;
  for (int s = 0; s < seeds; ++s)
    sum += std::abs(rc.estimate(source, p, n, rays, 1000 + static_cast<std::uint64_t>(s), v).value - exact);
  return sum / seeds;
}

/// Checks that the mean error falls at least like 1/sqrt(N) from N = 16 to 4096 and prints it.
void check_convergence(const RayCaster& rc, int source, const Point_3& p, const Vector_3& n, double exact, Visibility v,
                       const char* what) {
  const int counts[] = {16, 64, 256, 1024, 4096};
  double errors[5];
  for (int i = 0; i < 5; ++i) errors[i] = mean_error(rc, source, p, n, counts[i], exact, v);
  if (std::getenv("PENUMBRA_TEST_VERBOSE")) {
    std::printf("formfactor rays, %s, exact %.6f; mean |error| over 20 seeds:", what, exact);
    for (int i = 0; i < 5; ++i) std::printf(" N=%d %.2e", counts[i], errors[i]);
    std::printf("\n");
  }
  for (int i = 0; i + 1 < 5; ++i) {
    INFO(what << ": N = " << counts[i] << " -> " << counts[i + 1] << ": " << errors[i] << " -> " << errors[i + 1]);
    CHECK(errors[i + 1] < 0.8 * errors[i]); // 1/sqrt(N) predicts 0.5; jittered sampling does better
  }
  // sqrt(N) * error never grows beyond its value at N = 16 (with a margin for the noise of 20 seeds)
  for (int i = 1; i < 5; ++i) CHECK(errors[i] * std::sqrt(counts[i]) < 1.5 * errors[0] * 4);
  CHECK(errors[4] < 5e-3 * std::max(exact, 1e-2)); // measured: below 2e-3 relative
}

} // namespace

TEST_CASE("rays converge to the exact unoccluded value", "[formfactor][rays]") {
  const Scene s = load_ok(blocker_scene);
  RayCaster rc(s);
  REQUIRE(rc.polygon_count() == 2);
  const Region3 light = whole_polygon(s, s.polygons[0]);
  for (const Point_3& p :
       {Point_3{0, 0, 0}, Point_3{Rational(1, 5), Rational(1, 10), 0}, Point_3{3, 1, Rational(1, 2)}}) {
    const Vector_3 n{0, 0, 1};
    const double exact = contour_form_factor(light, p, n).value;
    check_convergence(rc, 0, p, n, exact, Visibility::unoccluded, "unoccluded");
  }
  // A tilted receiver whose plane cuts the source: both cosines are clamped
  const Point_3 p{0, 0, Rational(3, 2)};
  const Vector_3 n{1, 0, 1};
  const ContourResult<Real> exact = contour_form_factor(light, p, n);
  REQUIRE(exact.clipped);
  check_convergence(rc, 0, p, n, exact.value, Visibility::unoccluded, "unoccluded, clipped");
}

TEST_CASE("rays converge to the exact value behind a parallel square blocker", "[formfactor][rays]") {
  // From P = (px, py, 0) the blocker [-1/4,1/4]^2 at z = 1 projects onto the light's plane z = 2 as
  // the square scaled by 2 about P: [2(-1/4) - px, 2(1/4) - px] x [the same in y], inside the light.
  // The visible region is the light minus that square: an outer loop and a clockwise hole.
  const Scene s = load_ok(blocker_scene);
  RayCaster rc(s);
  for (const Point_3& p : {Point_3{0, 0, 0}, Point_3{Rational(1, 5), Rational(1, 10), 0}}) {
    const Rational x0 = Rational(-1, 2) - p.x, x1 = Rational(1, 2) - p.x, y0 = Rational(-1, 2) - p.y,
                   y1 = Rational(1, 2) - p.y;
    const Region3 visible = region({ceiling_rect(-1, 1, -1, 1, 2), reversed(ceiling_rect(x0, x1, y0, y1, 2))});
    const Vector_3 n{0, 0, 1};
    const double exact = contour_form_factor(visible, p, n).value;
    // The closed form: signed corner rectangles of the light minus those of the shadow
    const double px = to_real(p.x), py = to_real(p.y);
    const double closed = parallel_rectangle(px, py, -1, 1, -1, 1, 2) -
                          parallel_rectangle(px, py, to_real(x0), to_real(x1), to_real(y0), to_real(y1), 2);
    CHECK(exact == Approx(closed).epsilon(1e-13));
    const RayEstimate e = rc.estimate(0, p, n, 1024, 7);
    CHECK(e.blocked > 0);
    CHECK(e.rays == 1024);
    check_convergence(rc, 0, p, n, exact, Visibility::occluded, "behind the blocker");
  }
}

TEST_CASE("ray estimates are seeded and deterministic", "[formfactor][rays]") {
  const Scene s = load_ok(blocker_scene);
  RayCaster rc(s);
  const Point_3 p{0, 0, 0};
  const Vector_3 n{0, 0, 1};
  CHECK(rc.estimate(0, p, n, 100, 42).value == rc.estimate(0, p, n, 100, 42).value);
  CHECK(rc.estimate(0, p, n, 100, 42).value != rc.estimate(0, p, n, 100, 43).value);
  // The blocker seen from above: it is a one-sided source too, P behind it gives 0
  CHECK(rc.estimate(1, Point_3{0, 0, 3}, Vector_3{0, 0, -1}, 64, 1).value == 0);
  CHECK_THROWS_AS(rc.estimate(2, p, n, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(rc.estimate(0, p, Vector_3{0, 0, 0}, 10, 1), std::invalid_argument);
  CHECK_THROWS_AS(rc.estimate(0, p, n, 0, 1), std::invalid_argument);
}

TEST_CASE("neither the receiver's polygon nor one coplanar with the source blocks", "[formfactor][rays]") {
  // A ceiling coplanar with the light and overlapping it (as in the Cornell box), a floor the point
  // lies on, and a wall meeting the floor at the point: none of them occludes the light.
  const Scene s = load_ok("mtllib std.mtl\n" + light_square() + R"(usemtl white
v -3 -3 2
v -3 3 2
v 3 3 2
v 3 -3 2
f 5 6 7 8
v -3 -3 0
v 3 -3 0
v 3 3 0
v -3 3 0
f 9 10 11 12
v 0.5 -3 0
v 0.5 3 0
v 0.5 3 -1
v 0.5 -3 -1
f 13 14 15 16
)");
  RayCaster rc(s);
  const Point_3 p{Rational(1, 2), 0, 0};
  const Vector_3 n{0, 0, 1};
  const RayEstimate occluded = rc.estimate(0, p, n, 256, 5, Visibility::occluded, 2);
  const RayEstimate unoccluded = rc.estimate(0, p, n, 256, 5, Visibility::unoccluded);
  CHECK(occluded.blocked == 0);
  CHECK(occluded.value == unoccluded.value);
}

TEST_CASE("the Cornell floor point under the light: unoccluded value and the tall block's shadow",
          "[formfactor][rays][cornell]") {
  // reference-values.md sec. 4.6: unoccluded F = 0.0142069579317126892879958969815; an exact
  // 41 x 41 sampling found 444/1681 (26.4%) of the sight lines to the light blocked by the tall block.
  const Scene s = load_scene(source_path("scenes/cornell_box.obj")); // no contact detection needed
  RayCaster rc(s);
  const int light = s.emitters().at(0);
  int floor = -1;
  for (std::size_t i = 0; i < s.polygons.size(); ++i)
    if (s.polygons[i].number == 0) floor = static_cast<int>(i);
  const Point_3 p{278, 0, parse_decimal("279.5").value};
  const Vector_3 n{0, 1, 0};
  const RayEstimate u = rc.estimate(light, p, n, 40000, 3, Visibility::unoccluded);
  CHECK(u.value == Approx(0.0142069579317126892879958969815).epsilon(2e-4));
  const RayEstimate o = rc.estimate(light, p, n, 40000, 3, Visibility::occluded, floor);
  const double blocked = static_cast<double>(o.blocked) / o.rays;
  CHECK(blocked > 0.22);
  CHECK(blocked < 0.31);
  CHECK(o.value < 0.85 * u.value);
}

TEST_CASE("rays on a source element: a quarter of the light, behind the blocker, against the closed form",
          "[formfactor][rays]") {
  // The element is the light's quadrant [0,1]^2 at z = 2 (points counter-clockwise about the
  // light's normal (0, 0, -1)); from the origin the blocker's shadow on it is [0,1/2]^2, so the
  // visible part is the quadrant minus that square: corner rectangles of the closed form
  const Scene s = load_ok(blocker_scene);
  RayCaster rc(s);
  const Element quadrant{0, ceiling_rect(0, 1, 0, 1, 2)};
  const Point_3 p{0, 0, 0};
  const Vector_3 n{0, 0, 1};
  const double exact = parallel_rectangle(0, 0, 0, 1, 0, 1, 2) - parallel_rectangle(0, 0, 0, 0.5, 0, 0.5, 2);
  double sum = 0;
  for (int seed = 0; seed < 20; ++seed) sum += std::abs(rc.estimate(quadrant, p, n, 4096, 50 + seed).value - exact);
  CHECK(sum / 20 < 5e-3 * exact);
  // Unoccluded, the estimate converges to the quadrant's own closed form; the whole light as an
  // element is the polygon's estimator
  const double open = parallel_rectangle(0, 0, 0, 1, 0, 1, 2);
  CHECK(rc.estimate(quadrant, p, n, 16384, 3, Visibility::unoccluded).value == Approx(open).epsilon(5e-3));
  const Element whole{0, ceiling_rect(-1, 1, -1, 1, 2)};
  CHECK(rc.estimate(whole, p, n, 16384, 3, Visibility::unoccluded).value ==
        Approx(parallel_rectangle(0, 0, -1, 1, -1, 1, 2)).epsilon(5e-3));
  // The weighted mean of the unblocked samples estimates the kernel-weighted centroid of the
  // visible L-shaped part, which the quadrature of formfactor/kernel_moment.hpp gives too
  const RayEstimate e = rc.estimate(quadrant, p, n, 16384, 5);
  auto ring = [](const std::vector<Point_3>& pts) {
    std::vector<Vec3> out;
    for (const Point_3& q : pts) out.push_back({to_real(q.x), to_real(q.y), to_real(q.z)});
    return out;
  };
  std::vector<std::vector<Vec3>> loops{ring(ceiling_rect(0, 1, 0, 1, 2)), ring(reversed(ceiling_rect(0, Rational(1, 2), 0, Rational(1, 2), 2)))};
  std::optional<Vec3> c = kernel_centroid(loops, Vec3{0, 0, -1}, Vec3{0, 0, 0}, Vec3{0, 0, 1});
  REQUIRE(c);
  CHECK((*c)[0] == Approx((*c)[1]).epsilon(1e-9)); // the part's diagonal symmetry
  CHECK(e.weighted_centre[0] == Approx((*c)[0]).epsilon(0.01));
  CHECK(e.weighted_centre[1] == Approx((*c)[1]).epsilon(0.01));
  CHECK(e.weighted_centre[2] == Approx(2));
  CHECK_THROWS_AS(rc.estimate(Element{0, {Point_3{0, 0, 2}, Point_3{1, 0, 2}}}, p, n, 16, 1), std::invalid_argument);
}
