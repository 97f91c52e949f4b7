// Exact shaft tests (the blocker lists of paper sec. 5.3): whether a convex polygon meets the
// interior of the convex hull of two elements. Hand cases for the touching configurations a room
// is full of, then random lattice input against an independent reference (shaft_reference.hpp):
// every separating axis a brute-force argument allows, decided in rationals without filter.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/view/shaft.hpp"

#include "view/shaft_reference.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <vector>

using namespace penumbra;

namespace {

Rational q(long n, long d = 1) {
  Rational r(n, d);
  r.canonicalize();
  return r;
}

/// A random lattice polygon (shaft_reference.hpp) of 3 to 5 points.
std::vector<Point_3> random_lattice_polygon(long scale, int plane, long offset) {
  std::vector<Point_2> pts;
  const int n = *rc::gen::inRange(3, 6);
  for (int i = 0; i < n; ++i) pts.push_back({q(*rc::gen::inRange(0, 5)), q(*rc::gen::inRange(0, 5))});
  return shaft_checks::lattice_polygon(pts, scale, plane, offset);
}

} // namespace

TEST_CASE("shaft tests: polygons touching the hull only on its boundary do not meet its interior", "[view][shaft]") {
  // Floor square and ceiling square of the unit cube
  std::vector<Point_3> floor{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Point_3> ceiling{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};
  // A wall on the cube's side, a rug on the floor, a block standing on the floor outside
  std::vector<Point_3> wall{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}};
  std::vector<Point_3> rug{{q(1, 4), q(1, 4), 0}, {q(3, 4), q(1, 4), 0}, {q(3, 4), q(3, 4), 0}};
  std::vector<Point_3> outside{{q(3, 2), 0, 0}, {q(3, 2), 1, 0}, {q(3, 2), 1, 1}};
  std::vector<Point_3> corner{{1, 1, 0}, {2, 2, 0}, {2, 2, 1}}; // touches the hull at its corner (1, 1, 0)
  CHECK_FALSE(meets_hull_interior(floor, ceiling, wall));
  CHECK_FALSE(meets_hull_interior(floor, ceiling, rug));
  CHECK_FALSE(meets_hull_interior(floor, ceiling, outside));
  CHECK_FALSE(meets_hull_interior(floor, ceiling, corner));
  // A table top inside, a pole through the middle with no vertex inside, a sheet poking in by a sliver
  std::vector<Point_3> table{{q(1, 4), q(1, 4), q(1, 2)}, {q(3, 4), q(1, 4), q(1, 2)}, {q(3, 4), q(3, 4), q(1, 2)}};
  std::vector<Point_3> across{{-1, q(1, 2), -1}, {2, q(1, 2), -1}, {q(1, 2), q(1, 2), 3}};
  std::vector<Point_3> sliver{{q(-1, 10), 0, q(1, 2)}, {q(1, 100), q(1, 2), q(1, 2)}, {q(-1, 10), 1, q(1, 2)}};
  CHECK(meets_hull_interior(floor, ceiling, table));
  CHECK(meets_hull_interior(floor, ceiling, across));
  CHECK(meets_hull_interior(floor, ceiling, sliver));
  // The same sheet stopping exactly at the wall's plane: touching only
  std::vector<Point_3> flush{{q(-1, 10), 0, q(1, 2)}, {0, q(1, 2), q(1, 2)}, {q(-1, 10), 1, q(1, 2)}};
  CHECK_FALSE(meets_hull_interior(floor, ceiling, flush));
  // Coplanar elements span no interior
  std::vector<Point_3> beside{{1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}};
  CHECK_FALSE(meets_hull_interior(floor, beside, table));
}

TEST_CASE("shaft tests equal a brute-force exact separating-axis test on random lattice input", "[view][shaft][prop]") {
  rc::prop("same answer", [] {
    const long scale = *rc::gen::element(2L, 10L, 3L);
    auto polygon = [&] { return random_lattice_polygon(scale, *rc::gen::inRange(0, 4), *rc::gen::inRange(0, 5)); };
    std::vector<Point_3> a = polygon(), b = polygon();
    for (int t = 0; t < 8; ++t) {
      std::vector<Point_3> blocker = polygon();
      bool expected = shaft_checks::meets_hull_interior_reference(a, b, blocker);
      RC_ASSERT(meets_hull_interior(a, b, blocker) == expected);
      RC_CLASSIFY(expected, "meets");
    }
  });
}
