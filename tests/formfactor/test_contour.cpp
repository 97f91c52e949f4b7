// The contour formula against closed forms (Howell's catalogue), enclosure closure, the exact
// degenerate positions, additivity and invariance. Expected values come from mathematics
// (../shared/notes/reference-values.md sec. 4), never from the program's output.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/contour_mpfr.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include "closed_forms.hpp"
#include "support/generators.hpp"
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>

using namespace penumbra;
using namespace penumbra::test;

namespace {

const Vector_3 up{0, 0, 1};
const Point_3 origin{0, 0, 0};

/// The rectangle [x0,x1]×[y0,y1] at height z, facing down (-z).
std::vector<Point_3> ceiling_rect(const Rational& x0, const Rational& x1, const Rational& y0, const Rational& y1,
                                  const Rational& z) {
  return quad(Point_3{x0, y0, z}, Vector_3{0, y1 - y0, 0}, Vector_3{x1 - x0, 0, 0});
}

Rational q(const char* text) { return parse_decimal(text).value; }

/// k/d in lowest terms: gmpxx's Rational(k, d) does not canonicalize, and GMP's comparisons of
/// non-canonical values are wrong (2/2 != 1).
Rational fraction(int k, int d) {
  Rational r(k, d);
  r.canonicalize();
  return r;
}

} // namespace

TEST_CASE("differential element to a parallel rectangle, normal through a corner", "[formfactor][closed_form]") {
  // reference-values.md sec. 4.1: a = 1, b = 2, c = 1.5
  Region3 r = region({ceiling_rect(0, 1, 0, 2, Rational(3, 2))});
  ContourResult<Real> f = contour_form_factor(r, origin, up);
  CHECK(f.position == PointPosition::in_front);
  CHECK(f.tags.empty());
  CHECK_FALSE(f.clipped);
  CHECK(f.value == Approx(0.122359661642333070642519916357).epsilon(1e-14));
  CHECK(f.value == Approx(parallel_corner(1 / 1.5, 2 / 1.5)).epsilon(1e-14));
}

TEST_CASE("differential element to parallel rectangles anywhere, by superposition", "[formfactor][closed_form]") {
  // Signed corner rectangles (reference-values.md sec. 4.1); the receiver normal need not be unit
  const struct {
    const char *px, *py, *x0, *x1, *y0, *y1, *c;
  } cases[] = {{"0", "0", "-1", "1", "-1", "1", "2"},          {"0.3", "-0.4", "-1", "2", "0.5", "1.5", "0.7"},
               {"5", "5", "-1", "1", "-1", "1", "1"},          {"0", "0", "-1000", "1000", "-1000", "1000", "1"},
               {"0.5", "0.5", "0", "1", "0", "1", "0.001"},    {"1", "0.5", "0", "1", "0", "1", "0.01"},
               {"100.25", "-3", "99", "101", "-4", "-2", "3"}, {"0", "0", "10", "11", "10", "11", "1"}};
  for (const auto& k : cases) {
    Region3 r = region({ceiling_rect(q(k.x0), q(k.x1), q(k.y0), q(k.y1), q(k.c))});
    Point_3 p{q(k.px), q(k.py), 0};
    double expected = parallel_rectangle(to_real(p.x), to_real(p.y), to_real(q(k.x0)), to_real(q(k.x1)),
                                         to_real(q(k.y0)), to_real(q(k.y1)), to_real(q(k.c)));
    INFO("P = " << p << ", rect " << k.x0 << ".." << k.x1 << " x " << k.y0 << ".." << k.y1 << " at " << k.c);
    CHECK(ff(r, p, up) == Approx(expected).epsilon(1e-12));
    CHECK(ff(r, p, Vector_3{0, 0, 7}) == Approx(expected).epsilon(1e-12));
  }
}

TEST_CASE("a small source far off the normal, at grazing height: the documented bound", "[formfactor][closed_form]") {
  // The unit square [10,11]^2 at height 0.1: F = 6.566e-8 from terms of size 1e-3 that cancel to 1
  // part in 10^5. The relative error of the double sum is then above 1e-12 (2.2e-11 measured against
  // MPFR); what holds is the documented bound |error| <= 8 u magnitude (contour.hpp).
  Region3 r = region({ceiling_rect(10, 11, 10, 11, q("0.1"))});
  ContourResult<Real> f = contour_form_factor(r, origin, up);
  const double expected = parallel_rectangle(0, 0, 10, 11, 10, 11, 0.1);
  CHECK(f.value == Approx(expected).epsilon(1e-10));
  CHECK(std::abs(f.value - expected) <= 8 * 0x1.0p-53 * f.magnitude + 1e-13 * expected); // + the reference's own error
  CHECK(f.magnitude / f.value > 1e4);
}

TEST_CASE("differential element to a perpendicular rectangle", "[formfactor][closed_form]") {
  // reference-values.md sec. 4.2: plane y = d, x in [0,w], z in [0,h]; w = 1, d = 0.7, h = 2
  const Rational w = 1, d = q("0.7"), h = 2;
  Region3 r = region({quad(Point_3{0, d, 0}, Vector_3{w, 0, 0}, Vector_3{0, 0, h})});
  REQUIRE(sgn(r.normal.y) < 0); // faces the element
  ContourResult<Real> f = contour_form_factor(r, origin, up);
  CHECK(f.value == Approx(0.129616692608457390008031598191).epsilon(1e-12));
  CHECK(f.value == Approx(perpendicular_corner(1, 0.7, 2)).epsilon(1e-12));
  // Its bottom edge lies in the receiver's tangent plane: tagged grazing, not clipped
  CHECK(f.tags.has(Degeneracy::grazing));
  CHECK_FALSE(f.clipped);
}

TEST_CASE("a source cut by the receiver's tangent plane is clipped exactly", "[formfactor][clip]") {
  // The perpendicular rectangle extended below the element's plane: the part below cannot be seen
  const Rational w = 1, d = q("0.7"), h = 2;
  Region3 r = region({quad(Point_3{0, d, -3}, Vector_3{w, 0, 0}, Vector_3{0, 0, h + 3})});
  ContourResult<Real> f = contour_form_factor(r, origin, up);
  CHECK(f.clipped);
  CHECK_FALSE(f.tags.has(Degeneracy::grazing));
  CHECK(f.value == Approx(perpendicular_corner(1, 0.7, 2)).epsilon(1e-12));

  // Only the part below: nothing left (its top edge grazes)
  Region3 below = region({quad(Point_3{0, d, -3}, Vector_3{w, 0, 0}, Vector_3{0, 0, 3})});
  ContourResult<Real> g = contour_form_factor(below, origin, up);
  CHECK(g.value == 0);
  CHECK(g.tags.has(Degeneracy::grazing));

  // A tilted receiver: the clip line runs obliquely across the source; split the source along that
  // line by hand and compare with the unclipped upper piece. Receiver normal (0, -1, 1): plane z = y.
  // Source: the square x in [0,1], z in [-1, 2] in the plane y = 1 (facing -y). The clip line is z = 1.
  Region3 square = region({quad(Point_3{0, 1, -1}, Vector_3{1, 0, 0}, Vector_3{0, 0, 3})});
  Region3 upper = region({quad(Point_3{0, 1, 1}, Vector_3{1, 0, 0}, Vector_3{0, 0, 1})});
  Vector_3 tilted{0, -1, 1};
  ContourResult<Real> a = contour_form_factor(square, origin, tilted);
  ContourResult<Real> b = contour_form_factor(upper, origin, tilted);
  CHECK(a.clipped);
  CHECK(b.tags.has(Degeneracy::grazing)); // its bottom edge lies in the receiver's plane
  CHECK(a.value == Approx(b.value).epsilon(1e-14));
  CHECK(a.value > 0);
}

TEST_CASE("a non-convex source straddling the receiver's plane", "[formfactor][clip]") {
  // A cup in the plane y = 1, facing -y, whose bottom lies below the receiver's plane z = 0. The
  // clip separates the two arms; Sutherland-Hodgman returns them as one loop that runs back and forth
  // along the clip line, which the contour sum (a line integral) integrates correctly.
  //   z=2   +--+  +--+          after the clip:   +--+  +--+
  //         |  |  |  |                            |  |  |  |
  //   z=0 - | -+--+- | -  clip line          z=0  +--+==+--+   (the == part is run twice, opposite ways)
  //   z=-1  |  +--+  |
  //   z=-2  +--------+
  //        x=0 1  2  3
  std::vector<Point_3> cup = {{0, 1, -2}, {3, 1, -2}, {3, 1, 2}, {2, 1, 2},
                              {2, 1, -1}, {1, 1, -1}, {1, 1, 2}, {0, 1, 2}};
  Region3 r = region({cup});
  REQUIRE(sgn(r.normal.y) < 0);
  Region3 left = region({quad(Point_3{0, 1, 0}, Vector_3{1, 0, 0}, Vector_3{0, 0, 2})});
  Region3 right = region({quad(Point_3{2, 1, 0}, Vector_3{1, 0, 0}, Vector_3{0, 0, 2})});
  for (const Point_3& p : {Point_3{Rational(3, 2), 0, 0}, Point_3{-1, Rational(1, 3), 0}, Point_3{5, -2, 0}}) {
    ContourResult<Real> f = contour_form_factor(r, p, up);
    INFO("P = " << p);
    CHECK(f.clipped);
    CHECK(f.value == Approx(ff(left, p, up) + ff(right, p, up)).epsilon(1e-14));
  }
}

TEST_CASE("the Cornell light from the floor point under its centre", "[formfactor][closed_form][cornell]") {
  // reference-values.md sec. 4.6: F = 0.0142069579317126892879958969815 (unoccluded)
  const Scene s = load_scene(source_path("scenes/cornell_box.obj")); // no contact detection needed
  const int light = s.emitters().at(0);
  Region3 r = whole_polygon(s, s.polygons[static_cast<std::size_t>(light)]);
  Point_3 p{278, 0, q("279.5")};
  CHECK(ff(r, p, Vector_3{0, 1, 0}) == Approx(0.0142069579317126892879958969815).epsilon(1e-13));
  MpfrContourResult m = contour_form_factor_mpfr(r, p, Vector_3{0, 1, 0}, 128);
  CHECK(m.text.substr(0, 29) == "1.420695793171268928799589698"); // 28 digits of the reference
  CHECK(std::abs(m.difference_from_double) < 1e-17);
}

TEST_CASE("closure: inside a closed box the walls' form factors sum to 1", "[formfactor][closure]") {
  const Point_3 lo{-1, -1, -2}, hi{2, 3, 1};
  std::vector<Region3> walls;
  for (std::vector<Point_3>& w : inward_box(lo, hi)) walls.push_back(region({std::move(w)}));
  const Point_3 points[] = {
      {0, 0, 0}, {Rational(1, 3), Rational(1, 7), Rational(-1, 5)}, {q("1.999"), q("2.999"), q("0.999")}};
  const Vector_3 normals[] = {{0, 0, 1}, {1, 1, 1}, {-3, 2, 7}, {0, -1, 0}, {1, 0, 0}, {5, -11, 2}};
  for (const Point_3& p : points)
    for (const Vector_3& n : normals) {
      double sum = 0;
      int clipped = 0;
      for (const Region3& w : walls) {
        ContourResult<Real> f = contour_form_factor(w, p, n);
        sum += f.value;
        clipped += f.clipped;
      }
      INFO("P = " << p << ", n = (" << n.x << ", " << n.y << ", " << n.z << ")");
      CHECK(std::abs(sum - 1) < 1e-14);
      CHECK(clipped >= 4); // the receiver's plane cuts at least four walls of a box around it
    }
}

TEST_CASE("closure in random boxes, points and normals", "[formfactor][closure][prop]") {
  rc::prop("the six inward walls of a lattice box sum to 1 from any interior point", [] {
    const Point_3 a = *lattice_point(4), b = *lattice_point(4);
    RC_PRE(a.x != b.x && a.y != b.y && a.z != b.z);
    const Point_3 lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
    const Point_3 hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
    // An interior point: a convex combination with weights k/64, 0 < k < 64, per axis
    auto inside = [](const Rational& l, const Rational& h, int k) -> Rational { return l + fraction(k, 64) * (h - l); };
    const Point_3 p{inside(lo.x, hi.x, *rc::gen::inRange(1, 64)), inside(lo.y, hi.y, *rc::gen::inRange(1, 64)),
                    inside(lo.z, hi.z, *rc::gen::inRange(1, 64))};
    const Vector_3 n = *lattice_point(3) - Point_3{0, 0, 0};
    RC_PRE(!n.is_zero());
    double sum = 0;
    for (std::vector<Point_3>& w : inward_box(lo, hi)) sum += ff(region({std::move(w)}), p, n);
    RC_ASSERT(std::abs(sum - 1) < 1e-14);
  });
}

TEST_CASE("closure with an inner blocker, visible regions by hand", "[formfactor][closure]") {
  // Box [0,4]^3, point P = (1, 2, 1), a square blocker [1.2,1.6] x [1.8,2.2] at z = 2 (it occludes
  // from both sides). Its central projection from P onto the ceiling z = 4 scales by (4-1)/(2-1) = 3
  // about P: [1.6, 2.8] x [1.4, 2.6], inside the ceiling, so it hides part of the ceiling only.
  // Visible: the floor and four side walls whole, the ceiling minus that square (a hole), and the
  // blocker's downward face; P is behind its upward face. The normals make the receiver's plane cut
  // the holed ceiling, so the clip of a region with a hole is exercised too.
  const Point_3 lo{0, 0, 0}, hi{4, 4, 4};
  std::vector<std::vector<Point_3>> walls = inward_box(lo, hi);
  const Point_3 p{1, 2, 1};
  const Rational bx0 = q("1.2"), bx1 = q("1.6"), by0 = q("1.8"), by1 = q("2.2"), bz = 2;
  auto project = [&](const Rational& x, const Rational& c) -> Rational { return c + 3 * (x - c); };
  std::vector<Point_3> shadow =
      ceiling_rect(project(bx0, p.x), project(bx1, p.x), project(by0, p.y), project(by1, p.y), 4);
  CHECK(shadow[0] == Point_3{q("1.6"), q("1.4"), 4});

  std::vector<Region3> visible;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (i == 1)
      visible.push_back(region({walls[i], reversed(shadow)})); // the ceiling, with its hole
    else
      visible.push_back(region({walls[i]}));
  }
  visible.push_back(region({ceiling_rect(bx0, bx1, by0, by1, bz)}));           // blocker, facing down
  visible.push_back(region({reversed(ceiling_rect(bx0, bx1, by0, by1, bz))})); // blocker, facing up
  const Vector_3 normals[] = {{0, 0, 1}, {0, 0, -1}, {1, 2, 3}, {-1, 0, 1}, {3, -1, -2}};
  for (const Vector_3& n : normals) {
    double sum = 0;
    for (const Region3& r : visible) sum += ff(r, p, n);
    INFO("n = (" << n.x << ", " << n.y << ", " << n.z << ")");
    CHECK(std::abs(sum - 1) < 1e-14);
  }
  // The blocker's upward face: P is behind it
  CHECK(contour_form_factor(visible.back(), p, up).position == PointPosition::behind);
}

TEST_CASE("a region with a hole: the square annulus against closed forms", "[formfactor][closed_form]") {
  // Source [-1,1]^2 at z = 2 minus [-1/2,1/2]^2: 4 (F_corner(1/2,1/2) - F_corner(1/4,1/4))
  Region3 r = region({ceiling_rect(-1, 1, -1, 1, 2),
                      reversed(ceiling_rect(Rational(-1, 2), Rational(1, 2), Rational(-1, 2), Rational(1, 2), 2))});
  CHECK(ff(r, origin, up) == Approx(4 * (parallel_corner(0.5, 0.5) - parallel_corner(0.25, 0.25))).epsilon(1e-13));
}

TEST_CASE("degenerate positions are decided exactly and tagged", "[formfactor][degenerate]") {
  // Unit square in the plane z = 0, facing +z
  Region3 r = region({quad(origin, Vector_3{1, 0, 0}, Vector_3{0, 1, 0})});
  REQUIRE(sgn(r.normal.z) > 0);
  struct Case {
    Point_3 p;
    PointPosition position;
    DegeneracySet tags;
  };
  using D = Degeneracy;
  const Case cases[] = {
      {{Rational(1, 2), Rational(1, 2), 1}, PointPosition::in_front, {}},
      {{Rational(1, 2), Rational(1, 2), -1}, PointPosition::behind, {}},
      {{Rational(1, 2), Rational(1, 2), 0}, PointPosition::in_plane, {D::point_on_source_plane}},
      {{5, 7, 0}, PointPosition::in_plane, {D::point_on_source_plane}},
      {{Rational(1, 3), 0, 0}, PointPosition::on_edge_line, {D::point_on_source_plane, D::point_on_source_edge}},
      {{-3, 1, 0}, PointPosition::on_edge_line, {D::point_on_source_plane, D::point_on_source_edge}},
      {{1, 1, 0}, PointPosition::at_vertex, {D::point_on_source_plane, D::point_on_source_edge}},
      {{0, 0, 0}, PointPosition::at_vertex, {D::point_on_source_plane, D::point_on_source_edge}},
  };
  for (const Case& c : cases) {
    for (const Vector_3& n : {Vector_3{0, 0, 1}, Vector_3{0, 0, -1}, Vector_3{1, 2, 3}}) {
      ContourResult<Real> f = contour_form_factor(r, c.p, n);
      INFO("P = " << c.p << " -> " << to_string(f.position));
      CHECK(f.position == c.position);
      CHECK(f.tags == c.tags);
      if (c.position != PointPosition::in_front) CHECK(f.value == 0);
    }
  }
  // A point just off the plane by a tiny exact amount is in front, with F near 1/2 above the interior
  Point_3 close{Rational(1, 2), Rational(1, 2), Rational(1, mpz_class("1000000000000000000000000000000"))};
  ContourResult<Real> f = contour_form_factor(r, close, Vector_3{0, 0, -1});
  CHECK(f.position == PointPosition::in_front);
  CHECK(f.value == Approx(1.0).margin(1e-14)); // facing the square from 10^-30 away: it fills the hemisphere
  // Empty region and zero normals
  Region3 empty = r;
  empty.loops.clear();
  CHECK(contour_form_factor(empty, close, up).value == 0);
  CHECK_THROWS_AS(contour_form_factor(r, close, Vector_3{0, 0, 0}), std::invalid_argument);
  Region3 bad = r;
  bad.normal = Vector_3{0, 0, 0};
  CHECK_THROWS_AS(contour_form_factor(bad, close, up), std::invalid_argument);
}

TEST_CASE("a zero-length edge contributes nothing", "[formfactor][degenerate]") {
  std::vector<Point_3> sq = ceiling_rect(0, 1, 0, 2, Rational(3, 2));
  std::vector<Point_3> doubled = {sq[0], sq[1], sq[1], sq[2], sq[3], sq[3]};
  CHECK(ff(region({doubled}), origin, up) == Approx(ff(region({sq}), origin, up)).epsilon(1e-15));
}

TEST_CASE("splitting a source into two polygons: F1 + F2 = F", "[formfactor][prop]") {
  rc::prop("a lattice triangle cut from a vertex to a point of the opposite edge", [] {
    const Point_3 a = *lattice_point(4), b = *lattice_point(4), c = *lattice_point(4);
    RC_PRE(!collinear(a, b, c));
    const Point_3 p = *lattice_point(6);
    const Vector_3 n = *lattice_point(2) - Point_3{0, 0, 0};
    RC_PRE(!n.is_zero());
    const int k = *rc::gen::inRange(1, 16);
    const Point_3 m = a + fraction(k, 16) * (b - a);
    Region3 whole = region({{a, b, c}});
    RC_PRE(sgn(dot(whole.normal, p - a)) > 0);
    const double f = ff(whole, p, n);
    const double f1 = ff(region({{a, m, c}}), p, n), f2 = ff(region({{m, b, c}}), p, n);
    RC_ASSERT(std::abs(f1 + f2 - f) <= 1e-14);
    RC_ASSERT(f >= -1e-15);
    RC_ASSERT(f <= 1 + 1e-15);
  });
}

TEST_CASE("F is unchanged by exact rigid motions, mirrors and scalings", "[formfactor][prop]") {
  rc::prop("a lattice quad seen from a lattice point", [] {
    const Point_3 a = *lattice_point(3), b = *lattice_point(3), c = *lattice_point(3);
    RC_PRE(!collinear(a, b, c));
    const Point_3 d = a + fraction(*rc::gen::inRange(1, 4), 2) * (c - b); // a trapezoid: AD parallel to BC
    const Point_3 p = *lattice_point(5);
    const Vector_3 n = *lattice_point(2) - Point_3{0, 0, 0};
    RC_PRE(!n.is_zero());
    const ExactTransform t = *exact_transform();
    std::vector<Point_3> loop = {a, b, c, d};
    RC_PRE(is_simple([&] {
      Region3 r = region({loop});
      int axis = dominant_axis(r.normal);
      std::vector<Point_2> flat;
      for (const Point_3& v : loop) flat.push_back(penumbra::project(v, axis, false));
      return flat;
    }()));
    const ContourResult<Real> f = contour_form_factor(region({loop}), p, n);

    // Map the configuration; a mirror turns the front to the back, so reverse the loop to keep it
    std::vector<Point_3> image;
    for (const Point_3& v : loop) image.push_back(t(v));
    if (t.is_mirror()) image = reversed(image);
    const Vector_3 tn = t(p + n) - t(p);
    const ContourResult<Real> g = contour_form_factor(region({image}), t(p), tn);
    RC_ASSERT(f.position == g.position);
    RC_ASSERT(f.tags == g.tags);
    RC_ASSERT(f.clipped == g.clipped);
    RC_ASSERT(std::abs(f.value - g.value) <= 1e-15);
  });
  rc::prop("the non-convex cup, whose clip runs back and forth along the clip line", [] {
    const std::vector<Point_3> cup = {{0, 1, -2}, {3, 1, -2}, {3, 1, 2}, {2, 1, 2},
                                      {2, 1, -1}, {1, 1, -1}, {1, 1, 2}, {0, 1, 2}};
    const Point_3 p = *lattice_point(5);
    const Vector_3 n = *lattice_point(2) - Point_3{0, 0, 0};
    RC_PRE(!n.is_zero());
    const ExactTransform t = *exact_transform();
    std::vector<Point_3> image;
    for (const Point_3& v : cup) image.push_back(t(v));
    if (t.is_mirror()) image = reversed(image);
    const ContourResult<Real> f = contour_form_factor(region({cup}), p, n);
    const ContourResult<Real> g = contour_form_factor(region({image}), t(p), t(p + n) - t(p));
    RC_ASSERT(f.position == g.position);
    RC_ASSERT(f.clipped == g.clipped);
    RC_ASSERT(std::abs(f.value - g.value) <= 1e-15);
  });
}

TEST_CASE("form_factor at a chosen precision reports the difference from double", "[formfactor][mpfr]") {
  Region3 r = region({ceiling_rect(0, 1, 0, 2, Rational(3, 2))});
  FormFactorValue d = form_factor(r, origin, up, Precision{});
  CHECK(d.difference_from_double == 0);
  CHECK(d.value == Approx(0.122359661642333070642519916357).epsilon(1e-15));
  FormFactorValue m = form_factor(r, origin, up, Precision{256});
  CHECK(m.text.substr(0, 30) == "1.2235966164233307064251991635"); // 29 of the reference's 30 digits
  CHECK(std::abs(m.difference_from_double) < 1e-16);
  CHECK(std::abs(m.value - d.value - m.difference_from_double) < 1e-17);

  CHECK(parse_precision("double") == Precision{});
  CHECK(parse_precision("mpfr:256") == Precision{256});
  CHECK_FALSE(parse_precision("mpfr:"));
  CHECK_FALSE(parse_precision("mpfr:8"));
  CHECK_FALSE(parse_precision("mpfr:12x"));
  CHECK_FALSE(parse_precision("float"));
}

TEST_CASE("MPFR evaluation uses at least the precision asked for and restores the default", "[formfactor][mpfr]") {
  const unsigned before = Mpfr::default_precision();
  Region3 r = region({ceiling_rect(0, 1, 0, 2, Rational(3, 2))});
  for (unsigned bits : {53u, 128u, 256u, 1000u}) {
    MpfrContourResult m = contour_form_factor_mpfr(r, origin, up, bits);
    CHECK(m.bits >= bits);
    CHECK(m.bits < bits + 12);
    CHECK(mpfr_get_prec(m.value.backend().data()) >= static_cast<long>(bits));
    CHECK(m.position == PointPosition::in_front);
  }
  CHECK(Mpfr::default_precision() == before);
}
