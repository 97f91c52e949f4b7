// The exact view's last step (paper sec. 4.2.1): a source minus the union of convex cutters.
// Hand-derived regions for the coincidences a view meets (shared and collinear edges, vertices on
// edges, holes and parts touching at a point, zero-width gaps), then random lattice input against
// an independent reference, CGAL's general Boolean difference.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/view/internal/convex_difference.hpp"

#include "view/loop_checks.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <vector>

using namespace penumbra;
using penumbra::internal::subtract_convex;

namespace {

using Loop = view_checks::Loop_2;
using view_checks::canonical_loops;

Point_2 pt(int x, int y) { return {Rational(x), Rational(y)}; }

std::vector<Loop> reference(const Loop& source, const std::vector<Loop>& cutters) {
  std::vector<Loop> loops;
  for (PolygonWithHoles_2& p : difference(source, cutters)) {
    loops.push_back(std::move(p.outer));
    for (Loop& h : p.holes) loops.push_back(std::move(h));
  }
  return loops;
}

Rational total_area_2x(const std::vector<Loop>& loops) {
  Rational a = 0;
  for (const Loop& l : loops) a += signed_area_2x(l);
  return a;
}

const Loop square8{pt(0, 0), pt(8, 0), pt(8, 8), pt(0, 8)};

} // namespace

TEST_CASE("convex difference: a cutter inside leaves the source with a clockwise hole", "[view][exact]") {
  std::vector<Loop> got = subtract_convex({square8}, {{pt(2, 2), pt(6, 2), pt(4, 6)}});
  CHECK(canonical_loops(got) == canonical_loops({square8, {pt(2, 2), pt(4, 6), pt(6, 2)}}));
  CHECK(total_area_2x(got) == 128 - 16); // 2·(64 - 8)
}

TEST_CASE("convex difference: cutters that tile the source leave nothing, gaps of zero width included",
          "[view][exact][degenerate]") {
  // Two halves sharing the edge x = 4
  CHECK(subtract_convex({square8}, {{pt(0, 0), pt(4, 0), pt(4, 8), pt(0, 8)}, {pt(4, 0), pt(8, 0), pt(8, 8), pt(4, 8)}})
            .empty());
  // Three triangles meeting along two diagonals, the middle one given clockwise
  CHECK(subtract_convex({square8}, {{pt(0, 0), pt(8, 0), pt(0, 8)}, {pt(8, 8), pt(0, 8), pt(8, 0)}}).empty());
  // A cutter equal to the source
  CHECK(subtract_convex({square8}, {square8}).empty());
}

TEST_CASE("convex difference: where the boundary runs straight past a cutter's vertex, the vertex stays",
          "[view][exact][degenerate]") {
  // Two cutters side by side along y = 4: the boundary runs straight through (4, 4), their shared
  // vertex (a Boolean operation on the same input keeps it, and it tells which cutter's edge
  // bounds the region on either side)
  std::vector<Loop> got =
      subtract_convex({square8}, {{pt(0, 4), pt(4, 4), pt(4, 8), pt(0, 8)}, {pt(4, 4), pt(8, 4), pt(8, 8), pt(4, 8)}});
  CHECK(canonical_loops(got) == canonical_loops({{pt(0, 0), pt(8, 0), pt(8, 4), pt(4, 4), pt(0, 4)}}));
  // The pieces of the source split along a cutter's extended edges leave no vertex behind
  got = subtract_convex({square8}, {{pt(2, 2), pt(4, 2), pt(4, 4), pt(2, 4)}});
  REQUIRE(got.size() == 2);
  CHECK(canonical_loops(got)[0] == square8);
}

TEST_CASE(
    "convex difference: a hole touching the boundary is a loop of its own, and parts touching at a point are one loop",
    "[view][exact][degenerate]") {
  // A diamond with its lowest vertex on the source's bottom edge: the outer loop keeps (4, 0)
  std::vector<Loop> got = subtract_convex({square8}, {{pt(4, 0), pt(6, 2), pt(4, 4), pt(2, 2)}});
  CHECK(canonical_loops(got) == canonical_loops({{pt(0, 0), pt(4, 0), pt(8, 0), pt(8, 8), pt(0, 8)},
                                                 {pt(4, 0), pt(2, 2), pt(4, 4), pt(6, 2)}}));
  // Two quadrants removed: the other two touch at (4, 4) and form one loop through it twice
  got =
      subtract_convex({square8}, {{pt(0, 4), pt(4, 4), pt(4, 8), pt(0, 8)}, {pt(4, 0), pt(8, 0), pt(8, 4), pt(4, 4)}});
  CHECK(canonical_loops(got) ==
        canonical_loops({{pt(0, 0), pt(4, 0), pt(4, 4), pt(8, 4), pt(8, 8), pt(4, 8), pt(4, 4), pt(0, 4)}}));
  // Two holes touching at a corner stay two holes
  got =
      subtract_convex({square8}, {{pt(1, 1), pt(4, 1), pt(4, 4), pt(1, 4)}, {pt(4, 4), pt(7, 4), pt(7, 7), pt(4, 7)}});
  CHECK(got.size() == 3);
  CHECK(total_area_2x(got) == 128 - 36);
}

TEST_CASE("convex difference: a non-convex source given as triangles", "[view][exact]") {
  // An L of three unit squares as four triangles, minus a square over its corner
  const Loop l{pt(0, 0), pt(2, 0), pt(2, 1), pt(1, 1), pt(1, 2), pt(0, 2)};
  std::vector<Loop> pieces{{pt(0, 0), pt(2, 0), pt(2, 1)},
                           {pt(0, 0), pt(2, 1), pt(1, 1)},
                           {pt(0, 0), pt(1, 1), pt(1, 2)},
                           {pt(0, 0), pt(1, 2), pt(0, 2)}};
  CHECK(canonical_loops(subtract_convex(pieces, {})) == canonical_loops({l}));
  std::vector<Loop> cut{{pt(0, 0), pt(1, 0), pt(1, 1), pt(0, 1)}};
  std::vector<Loop> got = subtract_convex(pieces, cut);
  CHECK(canonical_loops(got) == canonical_loops(reference(l, cut)));
  CHECK(total_area_2x(got) == 4);
}

TEST_CASE("convex difference equals CGAL's Boolean difference on random lattice input", "[view][exact][prop]") {
  // Convex hulls of points of a 9×9 half-unit lattice: coincidences are common
  auto lattice_hull = [] {
    std::vector<Point_2> pts;
    const int n = *rc::gen::inRange(3, 7);
    for (int i = 0; i < n; ++i) {
      Point_2 p{Rational(*rc::gen::inRange(0, 9), 2), Rational(*rc::gen::inRange(0, 9), 2)};
      p.x.canonicalize();
      p.y.canonicalize();
      pts.push_back(std::move(p));
    }
    return convex_hull(pts);
  };
  rc::prop("same loops", [&] {
    Loop source = lattice_hull();
    RC_PRE(source.size() >= 3);
    std::vector<Loop> cutters;
    const int n = *rc::gen::inRange(1, 6);
    for (int i = 0; i < n; ++i)
      if (Loop c = lattice_hull(); c.size() >= 3) cutters.push_back(std::move(c));
    std::vector<Loop> got = subtract_convex({source}, cutters);
    RC_ASSERT(canonical_loops(got) == canonical_loops(reference(source, cutters)));
    RC_CLASSIFY(got.empty(), "nothing left");
    RC_CLASSIFY(got.size() > 1, "several loops");
  });
}
