// The one-sided limit of the contour formula at a point of the source's plane (contour.hpp
// limit_form_factor, store_limit_contour): closed forms in the limit (Howell's perpendicular corner
// as its distance tends to 0), the ordinary formula at v + δu for shrinking exact δ, and the
// special cases (v in front, behind, u along the plane, v outside the source).
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/point_query.hpp"

#include "formfactor/closed_forms.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

Rational q(long a, long b = 1) {
  Rational r(a, b);
  r.canonicalize();
  return r;
}

/// The rectangle x in [0, w], z in [0, h] in the plane y = 0, facing -y (toward y < 0).
Region3 wall(long w, long h) { return region({quad({0, 0, 0}, {w, 0, 0}, {0, 0, h})}); }

/// A limit view holding these loops, seen from v (what store_limit_contour takes).
VisibleRegion as_view(const Region3& r, const Point_3& v) {
  VisibleRegion view;
  view.viewpoint = v;
  for (const std::vector<Point_3>& loop : r.loops) {
    std::vector<RegionVertex> l;
    for (const Point_3& p : loop) l.push_back({p, RegionVertexKind::source_vertex, {}, {}});
    view.loops.push_back(std::move(l));
  }
  return view;
}

double stored(const Region3& r, const Point_3& v, const Vector_3& n, const Vector_3& u) {
  return store_limit_contour(as_view(r, v), r.normal, n, u).form_factor({to_real(n.x), to_real(n.y), to_real(n.z)});
}

/// The oracle: the ordinary formula at v + δu for δ = 10^-3, 10^-5, 10^-7 (exact) approaches the
/// limit monotonically, within 1e-5 at the smallest δ; the stored contour gives the limit too.
void check_converges(const Region3& r, const Point_3& v, const Vector_3& n, const Vector_3& u) {
  double lim = limit_form_factor(r, v, n, u).value;
  double prev = 1;
  for (long k : {1000L, 100000L, 10000000L}) {
    double e = std::abs(contour_form_factor(r, v + q(1, k) * u, n).value - lim);
    INFO("v " << v << " n " << (Point_3{n.x, n.y, n.z}) << " δ 1/" << k << ": |F(δ) - limit| " << e);
    std::cout << "[limit] v " << v << " n " << (Point_3{n.x, n.y, n.z}) << " δ 1/" << k << ": |F(δ) - limit| " << e
              << '\n';
    CHECK(e <= prev);
    prev = e;
  }
  CHECK(prev < 1e-5);
  CHECK(std::abs(stored(r, v, n, u) - lim) < 1e-14);
}

} // namespace

TEST_CASE("limit form factor: Howell's perpendicular corner as its distance tends to 0", "[limit][formfactor]") {
  // perpendicular_corner(w, d, h) -> 1/4 as d -> 0: the element at distance d from the corner of
  // the rectangle, the rectangle taking a quarter of the cosine-weighted hemisphere
  CHECK(std::abs(perpendicular_corner(2, 1e-9, 3) - 0.25) < 1e-8);
  Region3 r = wall(2, 3);
  const Vector_3 n{0, 0, 1}, u{0, -1, 0};
  ContourResult<Real> f = limit_form_factor(r, {0, 0, 0}, n, u);
  CHECK(std::abs(f.value - 0.25) < 1e-15);
  CHECK(f.position == PointPosition::at_vertex);
  CHECK(f.tags.has(Degeneracy::point_on_source_plane));
  CHECK(std::abs(stored(r, {0, 0, 0}, n, u) - 0.25) < 1e-15);
  // Against the closed form at small exact distances: the same rectangle seen from (0, -d, 0)
  for (long k : {1000L, 100000L, 10000000L}) {
    double d = 1.0 / static_cast<double>(k);
    double ordinary = contour_form_factor(r, {0, -q(1, k), 0}, n).value;
    CHECK(std::abs(ordinary - perpendicular_corner(2, d, 3)) < 1e-13);
  }
}

TEST_CASE("limit form factor: v inside an edge, the antiparallel edge's term is π N·unit(u × edge)",
          "[limit][formfactor]") {
  // v at the middle of the bottom edge: two perpendicular corners, 1/2
  Region3 r = wall(2, 3);
  const Point_3 v{1, 0, 0};
  for (const Vector_3& u : {Vector_3{0, -1, 0}, Vector_3{q(1, 3), -1, 0}, Vector_3{-2, -1, 0}}) {
    ContourResult<Real> f = limit_form_factor(r, v, {0, 0, 1}, u);
    CHECK(std::abs(f.value - 0.5) < 1e-15);
    CHECK(f.position == PointPosition::on_edge_line);
    CHECK(std::abs(stored(r, v, {0, 0, 1}, u) - 0.5) < 1e-15);
  }
  // The receiver facing the wall (n = +y, from the wall's front y < 0): the wall fills the half of
  // the hemisphere above the plane z = 0, so 1/2 again, every vertex on the tangent plane
  ContourResult<Real> facing = limit_form_factor(r, v, {0, 1, 0}, {0, -1, 0});
  CHECK(std::abs(facing.value - 0.5) < 1e-15);
  CHECK(facing.tags.has(Degeneracy::grazing));
  // Tilted receiver normals, u in the receiver's plane: against the ordinary formula at v + δu
  for (const Vector_3& n : {Vector_3{1, 0, 2}, Vector_3{0, 1, 1}, Vector_3{-1, -1, 3}}) {
    Vector_3 u = cross(n, Vector_3{1, 0, 0});
    if (sgn(dot(u, r.normal)) <= 0) u = -u;
    check_converges(r, v, n, u);
  }
}

TEST_CASE("limit form factor: v strictly inside the source, the receiver's clip through v", "[limit][formfactor]") {
  // A receiver at v on the source facing it at a tilt: the formula at v + δu converges
  Region3 r = wall(4, 4);
  const Point_3 v{1, 0, 2};
  const Vector_3 n{0, -1, 1};  // faces the source's front half-space (-y) and up
  const Vector_3 u{1, -1, -1}; // n·u = 0, u toward the front
  // The receiver's tangent plane keeps the part of the source with z >= 2 (in the limit)
  check_converges(r, v, n, u);
}

TEST_CASE("limit form factor: the special cases", "[limit][formfactor][degenerate]") {
  Region3 r = wall(2, 3);
  SECTION("v strictly in front: exactly the ordinary formula") {
    const Point_3 v{1, -1, 1};
    CHECK(limit_form_factor(r, v, {0, 1, 0}, {1, 0, 0}).value == contour_form_factor(r, v, {0, 1, 0}).value);
  }
  SECTION("v behind: 0") { CHECK(limit_form_factor(r, {1, 1, 1}, {0, -1, 0}, {0, -1, 0}).value == 0); }
  SECTION("u along the source's plane or away from it: 0, and the stored contour empty") {
    for (const Vector_3& u : {Vector_3{1, 0, 1}, Vector_3{0, 1, 0}}) {
      ContourResult<Real> f = limit_form_factor(r, {0, 0, 0}, {0, 0, 1}, u);
      CHECK(f.value == 0);
      CHECK(f.position == PointPosition::at_vertex);
      CHECK(stored(r, {0, 0, 0}, {0, 0, 1}, u) == 0);
    }
  }
  SECTION("v in the plane outside the source: 0 up to rounding") {
    ContourResult<Real> f = limit_form_factor(r, {5, 0, 1}, {0, 0, 1}, {0, -1, 0});
    CHECK(std::abs(f.value) < 1e-15);
    CHECK(f.position == PointPosition::in_plane);
  }
  SECTION("a zero u is refused") {
    CHECK_THROWS_AS(limit_form_factor(r, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}), std::invalid_argument);
  }
}
