// Exact orientation predicates on parsed input (DESIGN.md sec. 3, layer 2).
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"

#include "support/generators.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

using namespace penumbra;
using penumbra::test::exact_transform;
using penumbra::test::lattice_point;

namespace {
Rational q(const char* s) { return parse_decimal(s).value; }
Point_3 p3(const char* x, const char* y, const char* z) { return {q(x), q(y), q(z)}; }
} // namespace

TEST_CASE("points written as collinear decimals are collinear exactly", "[exact][predicates]") {
  Point_3 a = p3("0.1", "0.2", "0.3"), b = p3("0.2", "0.4", "0.6"), c = p3("0.3", "0.6", "0.9");
  CHECK(collinear(a, b, c));
  CHECK(orientation(a, b, c, p3("1", "0", "0")) == Sign::zero);
  // The same points through double need not be: 0.1 + 0.2 != 0.3 in binary
  CHECK(0.1 + 0.2 != 0.3);
  CHECK_FALSE(collinear(a, b, p3("0.3", "0.6", "0.9000000000000000000001")));
}

TEST_CASE("orientation signs", "[exact][predicates]") {
  Point_3 o{0, 0, 0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(orientation(o, x, y, z) == Sign::positive);
  CHECK(orientation(o, y, x, z) == Sign::negative);
  CHECK(orientation(o, x, y, Point_3{5, 7, 0}) == Sign::zero);
  CHECK(orientation(Point_2{0, 0}, Point_2{1, 0}, Point_2{0, 1}) == Sign::positive);
  CHECK(orientation(Point_2{0, 0}, Point_2{1, 0}, Point_2{2, 0}) == Sign::zero);
}

TEST_CASE("Newell normal is twice the vector area", "[exact][predicates]") {
  std::vector<Point_3> square = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
  CHECK(newell_normal(square) == Vector_3{0, 0, 12});
  std::vector<Point_3> reversed(square.rbegin(), square.rend());
  CHECK(newell_normal(reversed) == Vector_3{0, 0, -12});
  // A concave L shape: area 3 units
  std::vector<Point_2> l = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  CHECK(signed_area_2x(l) == 6);
}

TEST_CASE("locate_on_segment", "[exact][predicates]") {
  Point_3 a{0, 0, 0}, b{2, 2, 2};
  CHECK(locate_on_segment(a, b, Point_3{-1, -1, -1}) == OnSegment::before);
  CHECK(locate_on_segment(a, b, a) == OnSegment::at_start);
  CHECK(locate_on_segment(a, b, Point_3{1, 1, 1}) == OnSegment::inside);
  CHECK(locate_on_segment(a, b, b) == OnSegment::at_end);
  CHECK(locate_on_segment(a, b, Point_3{3, 3, 3}) == OnSegment::after);
}

TEST_CASE("2D polygon operations", "[exact][polygon]") {
  std::vector<Point_2> sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  std::vector<Point_2> bowtie = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  std::vector<Point_2> spike = {{0, 0}, {2, 0}, {1, 0}, {1, 2}}; // folds back along its own edge
  CHECK(is_simple(sq));
  CHECK_FALSE(is_simple(bowtie));
  CHECK_FALSE(is_simple(spike));
  CHECK(bounded_side(sq, {1, 1}) == BoundedSide::inside);
  CHECK(bounded_side(sq, {2, 1}) == BoundedSide::on_boundary);
  CHECK(bounded_side(sq, {0, 0}) == BoundedSide::on_boundary);
  CHECK(bounded_side(sq, {3, 1}) == BoundedSide::outside);
  std::vector<Point_2> shifted = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
  CHECK(intersection_area(sq, shifted) == 1);
  std::vector<Point_2> beside = {{2, 0}, {4, 0}, {4, 2}, {2, 2}}; // shares an edge only
  CHECK(intersection_area(sq, beside) == 0);
  std::vector<Point_2> clockwise(shifted.rbegin(), shifted.rend());
  CHECK(intersection_area(sq, clockwise) == 1);
  std::vector<Point_2> tenth = {{q("0.1"), 0}, {q("0.3"), 0}, {q("0.3"), q("0.2")}, {q("0.1"), q("0.2")}};
  CHECK(intersection_area(sq, tenth) == Rational(1, 25));
}

TEST_CASE("orientation is invariant under exact motions", "[exact][predicates][prop]") {
  rc::prop("rotations, mirrors, scalings, translations", [] {
    Point_3 a = *lattice_point(), b = *lattice_point(), c = *lattice_point(), d = *lattice_point();
    auto t = *exact_transform();
    Sign before = orientation(a, b, c, d);
    Sign after = orientation(t(a), t(b), t(c), t(d));
    Sign expected = t.is_mirror() ? static_cast<Sign>(-static_cast<int>(before)) : before;
    RC_ASSERT(after == expected);
    RC_ASSERT(collinear(a, b, c) == collinear(t(a), t(b), t(c)));
  });
  rc::prop("swapping two points flips the sign", [] {
    Point_3 a = *lattice_point(), b = *lattice_point(), c = *lattice_point(), d = *lattice_point();
    RC_ASSERT(static_cast<int>(orientation(a, b, c, d)) == -static_cast<int>(orientation(b, a, c, d)));
  });
}
