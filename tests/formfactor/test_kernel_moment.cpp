// The kernel-weighted centroid of a region against symmetry and against an independent midpoint
// rule on a fine grid.
#include "penumbra/formfactor/kernel_moment.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace penumbra;

namespace {

/// ∫ K y / ∫ K over the axis-aligned rectangle [x0, x1] × [y0, y1] at height h (normal -z), minus
/// an optional hole, by the midpoint rule on an N × N grid; the viewpoint at the origin facing +z.
Vec3 grid_centroid(double x0, double x1, double y0, double y1, double h, const std::array<double, 4>* hole, int N = 1000) {
  double m0 = 0, mx = 0, my = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double x = x0 + (i + 0.5) * (x1 - x0) / N, y = y0 + (j + 0.5) * (y1 - y0) / N;
      if (hole && x > (*hole)[0] && x < (*hole)[1] && y > (*hole)[2] && y < (*hole)[3]) continue;
      const double r2 = x * x + y * y + h * h, k = h * h / (r2 * r2);
      m0 += k, mx += k * x, my += k * y;
    }
  return {mx / m0, my / m0, h};
}

std::vector<Vec3> rectangle(double x0, double x1, double y0, double y1, double h, bool clockwise_about_minus_z) {
  // Counter-clockwise about the source normal (0, 0, -1) is clockwise seen from +z
  std::vector<Vec3> r{{x0, y0, h}, {x0, y1, h}, {x1, y1, h}, {x1, y0, h}};
  if (clockwise_about_minus_z) std::reverse(r.begin(), r.end());
  return r;
}

const Vec3 origin{0, 0, 0}, up{0, 0, 1}, down{0, 0, -1};

} // namespace

TEST_CASE("kernel centroid: a square centred above the point is weighted at its centre", "[formfactor][kernel]") {
  std::vector<std::vector<Vec3>> loops{rectangle(-1, 1, -1, 1, 2, false)};
  std::optional<Vec3> c = kernel_centroid(loops, down, origin, up);
  REQUIRE(c);
  CHECK(std::abs((*c)[0]) < 1e-12);
  CHECK(std::abs((*c)[1]) < 1e-12);
  CHECK((*c)[2] == Approx(2));
}

TEST_CASE("kernel centroid: an offset rectangle, against a fine midpoint grid", "[formfactor][kernel]") {
  for (double h : {0.05, 0.5, 3.0}) {
    INFO("height " << h);
    std::vector<std::vector<Vec3>> loops{rectangle(0.2, 1.7, -0.4, 0.9, h, false)};
    std::optional<Vec3> c = kernel_centroid(loops, down, origin, up);
    REQUIRE(c);
    Vec3 g = grid_centroid(0.2, 1.7, -0.4, 0.9, h, nullptr);
    // Pulled toward the point's nadir, away from the area centre (0.95, 0.25)
    CHECK((*c)[0] < 0.95);
    CHECK(std::abs((*c)[0] - g[0]) < 2e-3);
    CHECK(std::abs((*c)[1] - g[1]) < 2e-3);
  }
}

TEST_CASE("kernel centroid: a region with a hole, holes clockwise", "[formfactor][kernel]") {
  const std::array<double, 4> hole{0.5, 1.2, 0.1, 0.6};
  std::vector<std::vector<Vec3>> loops{rectangle(0.2, 1.7, -0.4, 0.9, 0.7, false),
                                       rectangle(hole[0], hole[1], hole[2], hole[3], 0.7, true)};
  std::optional<Vec3> c = kernel_centroid(loops, down, origin, up);
  REQUIRE(c);
  Vec3 g = grid_centroid(0.2, 1.7, -0.4, 0.9, 0.7, &hole);
  CHECK(std::abs((*c)[0] - g[0]) < 2e-3);
  CHECK(std::abs((*c)[1] - g[1]) < 2e-3);
}

TEST_CASE("kernel centroid: nothing to weigh", "[formfactor][kernel]") {
  std::vector<std::vector<Vec3>> behind{rectangle(-1, 1, -1, 1, -2, false)};
  CHECK_FALSE(kernel_centroid(behind, down, origin, up)); // the source's back faces the point
  CHECK_FALSE(kernel_centroid(std::vector<std::vector<Vec3>>{}, down, origin, up));
  // A source facing the point but behind its tangent plane
  std::vector<std::vector<Vec3>> under{rectangle(-1, 1, -1, 1, -2, true)};
  CHECK_FALSE(kernel_centroid(under, up, origin, up));
}
