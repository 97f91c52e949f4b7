// Exact Plücker lines: side, incidence, segment stabbing, the line through a point and two lines
// (DESIGN.md sec. 3 layer 2; paper sec. 2).
#include "penumbra/exact/plucker.hpp"

#include "support/generators.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

using namespace penumbra;
using penumbra::test::exact_transform;
using penumbra::test::lattice_point;

namespace {
PluckerLine line(const Point_3& p, const Point_3& q) { return PluckerLine::through(p, q); }
} // namespace

TEST_CASE("side of two lines: skew signs, coplanar zero", "[exact][plucker]") {
  PluckerLine x_axis = line({0, 0, 0}, {1, 0, 0});
  PluckerLine above_y = line({0, 0, 1}, {0, 1, 1}); // skew to the x axis
  PluckerLine below_y = line({0, 0, -1}, {0, 1, -1});
  CHECK(side(x_axis, above_y) != Sign::zero);
  CHECK(side(x_axis, above_y) == side(above_y, x_axis));
  CHECK(side(x_axis, above_y) == Sign::negative); // (p_a - p_b)·(d_a × d_b) = (0,0,-1)·(0,0,1)
  CHECK(side(x_axis, below_y) == Sign::positive);
  CHECK(side(x_axis, line({0, 1, 1}, {0, 0, 1})) == Sign::positive); // reversing flips
  CHECK(side(x_axis, line({5, 0, 0}, {5, 1, 7})) == Sign::zero);     // meet at (5,0,0)
  CHECK(side(x_axis, line({0, 3, 2}, {1, 3, 2})) == Sign::zero);     // parallel
  CHECK(side(x_axis, line({7, 0, 0}, {-2, 0, 0})) == Sign::zero);    // same line
  CHECK(same_line(x_axis, line({7, 0, 0}, {-2, 0, 0})));
  CHECK_FALSE(same_line(x_axis, line({0, 3, 2}, {1, 3, 2})));
  CHECK_THROWS_AS(line({1, 2, 3}, {1, 2, 3}), std::invalid_argument);
}

TEST_CASE("incidence written in decimals is exact", "[exact][plucker]") {
  Rational tenth(1, 10);
  PluckerLine l = line({0, 0, 0}, {tenth, 2 * tenth, 3 * tenth});
  CHECK(contains(l, Point_3{Rational(3, 10), Rational(6, 10), Rational(9, 10)}));
  CHECK_FALSE(contains(l, Point_3{Rational(3, 10), Rational(6, 10), Rational(9, 10) + Rational(1, 1000000000)}));
  CHECK(contains(l, closest_point_to_origin(l)));
  PluckerLine m = line({1, 2, 3}, {3, 3, 3});
  Point_3 c = closest_point_to_origin(m);
  CHECK(contains(m, c));
  CHECK(dot(c - Point_3{0, 0, 0}, m.d) == 0);
}

TEST_CASE("classify_segment", "[exact][plucker]") {
  PluckerLine z_axis = line({0, 0, 0}, {0, 0, 1});
  CHECK(classify_segment(z_axis, {-1, 0, 5}, {1, 0, 5}) == SegmentStab::interior);
  CHECK(classify_segment(z_axis, {0, 0, 5}, {1, 0, 5}) == SegmentStab::at_source);
  CHECK(classify_segment(z_axis, {1, 0, 5}, {0, 0, 5}) == SegmentStab::at_target);
  CHECK(classify_segment(z_axis, {0, 0, 5}, {0, 0, 7}) == SegmentStab::along);
  CHECK(classify_segment(z_axis, {1, 0, 5}, {2, 0, 5}) == SegmentStab::miss);  // coplanar, outside
  CHECK(classify_segment(z_axis, {1, 0, 5}, {1, 0, 7}) == SegmentStab::miss);  // parallel
  CHECK(classify_segment(z_axis, {-1, 1, 5}, {1, 1, 5}) == SegmentStab::miss); // skew
  CHECK_THROWS_AS(classify_segment(z_axis, {1, 1, 1}, {1, 1, 1}), std::invalid_argument);
}

TEST_CASE("line through a point and two lines: hand cases", "[exact][plucker][vee]") {
  PluckerLine l1 = line({0, 0, 0}, {1, 0, 0}); // x axis
  PluckerLine l2 = line({0, 0, 2}, {0, 1, 2}); // parallel to y at z = 2
  SECTION("generic: the line through (1,1,1) meets (2,0,0) and (0,2,2)") {
    PointLinesResult r = line_through_point_and_two_lines({1, 1, 1}, l1, l2);
    REQUIRE(r.kind == PointLinesResult::Kind::one);
    CHECK(*r.on_first == Point_3{2, 0, 0});
    CHECK(*r.on_second == Point_3{0, 2, 2});
    CHECK(same_line(*r.line, line({2, 0, 0}, {0, 2, 2})));
  }
  SECTION("point on a line: infinitely many") {
    CHECK(line_through_point_and_two_lines({5, 0, 0}, l1, l2).kind == PointLinesResult::Kind::point_on_line);
    CHECK(line_through_point_and_two_lines({0, 7, 2}, l1, l2).kind == PointLinesResult::Kind::point_on_line);
  }
  SECTION("point coplanar with two meeting lines: infinitely many") {
    PluckerLine l3 = line({0, 0, 0}, {0, 1, 0});
    CHECK(line_through_point_and_two_lines({3, 4, 0}, l1, l3).kind == PointLinesResult::Kind::coplanar);
  }
  SECTION("the only candidate is parallel to a line: at infinity") {
    // p = (0,3,5): plane (p, x axis) is 3z = 5y; plane (p, l: x = 1, z = 5) is z = 5; their common
    // line y = 3, z = 5 is parallel to the x axis and meets l at (1,3,5)
    PointLinesResult r = line_through_point_and_two_lines({0, 3, 5}, l1, line({1, 0, 5}, {1, 1, 5}));
    REQUIRE(r.kind == PointLinesResult::Kind::at_infinity);
    CHECK_FALSE(r.on_first);
    CHECK(*r.on_second == Point_3{1, 3, 5});
  }
}

TEST_CASE("side is zero iff the lines are coplanar, and is symmetric", "[exact][plucker][prop]") {
  rc::prop("side agrees with orientation of the four points", [] {
    Point_3 a = *lattice_point(), b = *lattice_point(), c = *lattice_point(), d = *lattice_point();
    RC_PRE(a != b && c != d);
    PluckerLine l = line(a, b), m = line(c, d);
    RC_ASSERT(side(l, m) == side(m, l));
    RC_ASSERT((side(l, m) == Sign::zero) == (orientation(a, b, c, d) == Sign::zero));
    // (a - c)·(d_l × d_m) = det[b - a, c - a, d - a]: the same sign as the orientation of a, b, c, d
    RC_ASSERT(side(l, m) == orientation(a, b, c, d));
  });
}

TEST_CASE("line through a point and two lines meets both", "[exact][plucker][vee][prop]") {
  rc::prop("the returned line passes through p and meets l1 and l2 where it says", [] {
    Point_3 p = *lattice_point(), a = *lattice_point(), b = *lattice_point(), c = *lattice_point(),
            d = *lattice_point();
    RC_PRE(a != b && c != d);
    PluckerLine l1 = line(a, b), l2 = line(c, d);
    PointLinesResult r = line_through_point_and_two_lines(p, l1, l2);
    switch (r.kind) {
    case PointLinesResult::Kind::one:
    case PointLinesResult::Kind::at_infinity:
      RC_ASSERT(r.line.has_value());
      RC_ASSERT(contains(*r.line, p));
      RC_ASSERT(side(*r.line, l1) == Sign::zero);
      RC_ASSERT(side(*r.line, l2) == Sign::zero);
      if (r.on_first) RC_ASSERT(contains(*r.line, *r.on_first) && contains(l1, *r.on_first));
      if (r.on_second) RC_ASSERT(contains(*r.line, *r.on_second) && contains(l2, *r.on_second));
      RC_ASSERT((r.kind == PointLinesResult::Kind::one) == (r.on_first && r.on_second));
      break;
    case PointLinesResult::Kind::point_on_line:
      RC_ASSERT(contains(l1, p) || contains(l2, p));
      break;
    case PointLinesResult::Kind::coplanar:
      RC_ASSERT(orientation(p, a, b, c) == Sign::zero && orientation(p, a, b, d) == Sign::zero);
      break;
    }
  });
  rc::prop("invariant under exact motions", [] {
    Point_3 p = *lattice_point(), a = *lattice_point(), b = *lattice_point(), c = *lattice_point(),
            d = *lattice_point();
    RC_PRE(a != b && c != d);
    penumbra::test::ExactTransform x = *exact_transform();
    PointLinesResult r = line_through_point_and_two_lines(p, line(a, b), line(c, d));
    PointLinesResult s = line_through_point_and_two_lines(x(p), line(x(a), x(b)), line(x(c), x(d)));
    RC_ASSERT(r.kind == s.kind);
    RC_ASSERT(r.on_first.has_value() == s.on_first.has_value());
    RC_ASSERT(r.on_second.has_value() == s.on_second.has_value());
    if (r.on_first) RC_ASSERT(x(*r.on_first) == *s.on_first);
    if (r.on_second) RC_ASSERT(x(*r.on_second) == *s.on_second);
  });
}

TEST_CASE("classify_segment agrees with orientation and locate_on_segment", "[exact][plucker][prop]") {
  rc::prop("segment stabbing", [] {
    Point_3 p = *lattice_point(), q = *lattice_point(), a = *lattice_point(), b = *lattice_point();
    RC_PRE(p != q && a != b);
    PluckerLine l = line(p, q);
    SegmentStab s = classify_segment(l, a, b);
    switch (s) {
    case SegmentStab::miss:
      RC_ASSERT(!contains(l, a) && !contains(l, b));
      if (orientation(p, q, a, b) == Sign::zero && !same_line(l, line(a, b))) {
        // Coplanar: the lines meet outside [a, b] or are parallel
        std::optional<Point_3> x = meeting_point(l, line(a, b));
        if (x) {
          OnSegment o = locate_on_segment(a, b, *x);
          RC_ASSERT(o == OnSegment::before || o == OnSegment::after);
        }
      }
      break;
    case SegmentStab::interior: {
      std::optional<Point_3> x = meeting_point(l, line(a, b));
      RC_ASSERT(x.has_value());
      RC_ASSERT(locate_on_segment(a, b, *x) == OnSegment::inside);
      break;
    }
    case SegmentStab::at_source:
      RC_ASSERT(contains(l, a) && !contains(l, b));
      break;
    case SegmentStab::at_target:
      RC_ASSERT(contains(l, b) && !contains(l, a));
      break;
    case SegmentStab::along:
      RC_ASSERT(same_line(l, line(a, b)));
      break;
    }
  });
}
