// The path tracer against what mathematics and independent methods say: the white furnace
// (L = Ke/(1-ρ) in a closed box whatever blocks inside), one bounce from an emitter square with
// the closed-form form factor (Howell B-3) and, behind a blocker, the exact view's form factor,
// back faces carrying nothing, and results independent of the thread count.
#include "formfactor/closed_forms.hpp"
#include "support/build_kind.hpp"
#include "support/furnace.hpp"

#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/render/path_tracer.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/point_location.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace penumbra;
using namespace penumbra::test;

namespace {

/// Paths per point: fewer under the sanitizers, which run this code 20-40 times slower.
constexpr std::int64_t spp = sanitized_build ? 1000 : 8000;

/// A point of the scene, on the polygon whose front faces n (which must exist).
RadianceQuery on_scene(const Scene& scene, const Point_3& p, const Vector_3& n) {
  PointLocation at = locate_point(scene, p, n);
  REQUIRE(at.kind == PointLocation::Kind::on_front);
  return {p, at.polygon};
}

/// |mean - expected| within five standard errors in every channel.
void check_within_error(const RadianceEstimate& e, const Rgb& expected) {
  for (std::size_t c = 0; c < 3; ++c) {
    INFO("channel " << c << ": mean " << e.mean[c] << ", stderr " << e.std_error[c] << ", expected " << expected[c]);
    CHECK(std::abs(e.mean[c] - expected[c]) < 5 * e.std_error[c]);
  }
}

Scene load_with(const std::string& obj, const std::string& mtl) {
  MtlResolver resolver = [mtl](const std::string& n) -> std::optional<std::string> {
    if (n != "m.mtl") return std::nullopt;
    return mtl;
  };
  LoadResult r = load_obj_text(obj, "one_bounce.obj", resolver);
  for (const Diagnostic& d : r.diagnostics) UNSCOPED_INFO(format(d));
  REQUIRE(r.scene);
  return std::move(*r.scene);
}

/// Emitter [0,1]² at z = 1 (polygon 0, Ke 1 2 4, Kd 0) facing down, or up with `emitter_up`;
/// receiver [-1,2]² at z = 0 facing up (polygon 1, Kd 1/2 1/4 1/8); optionally a blocker
/// [1/5,4/5]² at z = 1/2 (polygon 2, Kd 1/2) facing up, so the receiver sees only its back.
Scene one_bounce(bool blocker, bool emitter_up = false) {
  std::string obj = "mtllib m.mtl\nusemtl light\nv 0 0 1\nv 0 1 1\nv 1 1 1\nv 1 0 1\n";
  obj += emitter_up ? "f 4 3 2 1\n" : "f 1 2 3 4\n";
  obj += "usemtl receiver\nv -1 -1 0\nv 2 -1 0\nv 2 2 0\nv -1 2 0\nf 5 6 7 8\n";
  if (blocker) obj += "usemtl grey\nv 0.2 0.2 0.5\nv 0.8 0.2 0.5\nv 0.8 0.8 0.5\nv 0.2 0.8 0.5\nf 9 10 11 12\n";
  return load_with(obj, "newmtl light\nKd 0 0 0\nKe 1 2 4\nnewmtl receiver\nKd 0.5 0.25 0.125\n"
                        "newmtl grey\nKd 0.5 0.5 0.5\n");
}

constexpr Rgb emitted{1, 2, 4};
constexpr Rgb receiver_rho{0.5, 0.25, 0.125};

Rgb one_bounce_radiance(double f) {
  return {receiver_rho[0] * emitted[0] * f, receiver_rho[1] * emitted[1] * f, receiver_rho[2] * emitted[2] * f};
}

} // namespace

TEST_CASE("path tracer: the white furnace gives Ke/(1-ρ) = 2 everywhere", "[reference][render]") {
  const Vector_3 up{0, 1, 0}, down{0, -1, 0}, east{1, 0, 0};
  for (bool blocker : {false, true}) {
    INFO((blocker ? "with" : "without") << " the rotated inner box");
    Scene scene = furnace(blocker);
    PathTracer tracer(scene);
    std::vector<RadianceQuery> points = {
        on_scene(scene, Point_3{Rational(3, 10), 0, Rational(7, 10)}, up),           // floor
        on_scene(scene, Point_3{Rational(1, 2), 1, Rational(1, 2)}, down),           // ceiling
        on_scene(scene, Point_3{0, Rational(1, 100), Rational(1, 50)}, east),        // a wall, near a corner
        on_scene(scene, Point_3{Rational(1, 1000000), 0, Rational(1, 1000000)}, up), // closer than the offsets of old
        on_scene(scene, Point_3{0, 0, Rational(1, 2)}, up),                          // on an edge: the interior's limit
        on_scene(scene, Point_3{1, 0, 1}, up),                                       // at a corner
    };
    if (blocker) points.push_back(on_scene(scene, Point_3{Rational(1, 2), Rational(45, 100), Rational(1, 2)}, up));
    std::vector<RadianceEstimate> e = tracer.radiance(points, spp, 7, 2);
    for (const RadianceEstimate& r : e) {
      CHECK(r.paths == spp);
      check_within_error(r, {2, 2, 2});
      for (double s : r.std_error) CHECK(s < (sanitized_build ? 0.05 : 0.02)); // 1% of 2 in the full build
    }
  }
}

TEST_CASE("path tracer: one unoccluded bounce is ρ·Ke·F with F in closed form", "[reference][render]") {
  Scene scene = one_bounce(false);
  PathTracer tracer(scene);
  // Points of the receiver (z = 0, normal +z) seeing the emitter [0,1]² at height 1
  const std::array<std::array<Rational, 2>, 3> at = {
      {{Rational(1, 2), Rational(1, 2)}, {Rational(-1, 2), Rational(3, 2)}, {Rational(19, 10), Rational(1, 5)}}};
  for (const auto& xy : at) {
    const double f = parallel_rectangle(to_real(xy[0]), to_real(xy[1]), 0, 1, 0, 1, 1);
    RadianceEstimate e = tracer.radiance(Point_3{xy[0], xy[1], 0}, 1, spp, 11);
    INFO("at (" << to_real(xy[0]) << ", " << to_real(xy[1]) << "), F = " << f);
    check_within_error(e, one_bounce_radiance(f));
    CHECK(e.std_error[0] < (sanitized_build ? 0.03 : 0.01) * e.mean[0]); // √8 times fewer paths there
  }
  // A point of the emitter: its own Ke, and nothing it could reflect (Kd 0), so no variance
  RadianceEstimate light = tracer.radiance(Point_3{Rational(1, 2), Rational(1, 2), 1}, 0, 100, 1);
  CHECK(light.mean == emitted);
  CHECK(light.std_error == Rgb{0, 0, 0});
}

TEST_CASE("path tracer: one occluded bounce is ρ·Ke·F with F from the exact view", "[reference][render]") {
  Scene scene = one_bounce(true);
  PathTracer tracer(scene);
  FormFactorQueries exact(scene);
  const FormFactorMethod method{FormFactorMethod::Kind::exact, 0};
  for (const Point_3& p : {Point_3{Rational(6, 5), Rational(1, 2), 0}, Point_3{Rational(9, 10), Rational(11, 20), 0},
                           Point_3{Rational(-1, 2), Rational(1, 10), 0}}) {
    const double f = exact.evaluate(0, ReceiverPoint{p, Vector_3{0, 0, 1}}, method).value.value;
    RadianceEstimate e = tracer.radiance(p, 1, spp, 5);
    INFO("at " << to_string(p) << ", F = " << f);
    REQUIRE(f > 0);
    check_within_error(e, one_bounce_radiance(f));
  }
  // Below the blocker's centre the emitter is hidden with a margin (umbra): nothing arrives
  RadianceEstimate umbra = tracer.radiance(Point_3{Rational(1, 2), Rational(1, 2), 0}, 1, spp, 5);
  CHECK(exact.evaluate(0, ReceiverPoint{Point_3{Rational(1, 2), Rational(1, 2), 0}, Vector_3{0, 0, 1}}, method)
            .value.value == 0);
  CHECK(umbra.mean == Rgb{0, 0, 0});
}

TEST_CASE("path tracer: light from a back face is 0", "[reference][render]") {
  // The emitter faces away from the receiver: neither next-event estimation nor a bounce off its
  // back may bring light down
  Scene scene = one_bounce(false, true);
  PathTracer tracer(scene);
  RadianceEstimate e = tracer.radiance(Point_3{Rational(1, 2), Rational(1, 2), 0}, 1, 2000, 3);
  CHECK(e.mean == Rgb{0, 0, 0});
  CHECK(e.std_error == Rgb{0, 0, 0});
  // The blocker's top faces the emitter, the receiver its back: only direct light reaches the
  // receiver, whatever the blocker reflects upward
  Scene blocked = one_bounce(true);
  PathTracer through(blocked);
  RadianceEstimate top = through.radiance(Point_3{Rational(1, 2), Rational(1, 2), Rational(1, 2)}, 2, spp, 3);
  const double f_top = parallel_rectangle(0.5, 0.5, 0, 1, 0, 1, 0.5);
  check_within_error(top, {0.5 * 1 * f_top, 0.5 * 2 * f_top, 0.5 * 4 * f_top});
}

TEST_CASE("path tracer: results depend on the seed and point index, not on the thread count", "[reference][render]") {
  Scene scene = furnace(true);
  PathTracer tracer(scene);
  std::vector<RadianceQuery> points;
  for (int k = 1; k <= 5; ++k)
    points.push_back(on_scene(scene, Point_3{Rational(k, 6), 0, Rational(1, 3)}, Vector_3{0, 1, 0}));
  std::vector<RadianceEstimate> one = tracer.radiance(points, 200, 42, 1);
  std::vector<RadianceEstimate> three = tracer.radiance(points, 200, 42, 3);
  std::vector<RadianceEstimate> other = tracer.radiance(points, 200, 43, 3);
  REQUIRE(one.size() == points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    CHECK(one[k].mean == three[k].mean);
    CHECK(one[k].std_error == three[k].std_error);
    CHECK(one[k].mean != other[k].mean);
    CHECK(tracer.radiance(points[k].p, points[k].polygon, 200, point_seed(42, k)).mean == one[k].mean);
  }
  CHECK_THROWS_AS(tracer.radiance(points, 0, 1, 1), std::invalid_argument);
  CHECK_THROWS_AS(tracer.radiance(points, 10, 1, 0), std::invalid_argument);
  CHECK(std::isnan(tracer.radiance(points[0].p, points[0].polygon, 1, 1).std_error[0]));
}

TEST_CASE("locate_point: the polygon a point lies on, exactly, facing its normal", "[reference][scene]") {
  Scene scene = one_bounce(true);
  const Point_3 centre{Rational(1, 2), Rational(1, 2), 0};
  CHECK(locate_point(scene, centre, Vector_3{0, 0, 1}).polygon == 1);
  CHECK(locate_point(scene, centre, Vector_3{0, 0, -1}).kind == PointLocation::Kind::facing_away);
  CHECK(locate_point(scene, Point_3{Rational(1, 2), Rational(1, 2), Rational(1, 1000000)}, Vector_3{0, 0, 1}).kind ==
        PointLocation::Kind::off_surface);
  CHECK(locate_point(scene, Point_3{2, 2, 0}, Vector_3{1, 1, 1}).polygon == 1); // a corner: closed region
  CHECK(locate_point(scene, Point_3{3, 0, 0}, Vector_3{0, 0, 1}).kind == PointLocation::Kind::off_surface);
  CHECK_THROWS_AS(locate_point(scene, centre, Vector_3{0, 0, 0}), std::invalid_argument);
}

TEST_CASE("locate_point: at a corner two polygons share, the one whose normal the point carries", "[reference][scene]") {
  // The Cornell red wall leans out, so its normal faces up a little: the floor's front also faces it
  Scene scene = cornell_box();
  const Point_3 corner{Rational(5528, 10), 0, 0};
  std::vector<int> holding = polygons_containing(scene, corner);
  REQUIRE(holding.size() >= 2);
  for (int i : holding) {
    const Vector_3& n = scene.polygons[static_cast<std::size_t>(i)].normal;
    PointLocation at = locate_point(scene, corner, n);
    REQUIRE(at.kind == PointLocation::Kind::on_front);
    CHECK(at.polygon == i);
    // A normal rounded to a few digits still picks the same polygon
    const double len = std::sqrt(to_real(dot(n, n)));
    auto rounded = [&](const Rational& c) { return Rational(static_cast<long>(std::lround(to_real(c) / len * 1e4)), 10000); };
    // (the red wall's two parts, split because it is not planar, may swap: the same scene polygon)
    PointLocation near = locate_point(scene, corner, Vector_3{rounded(n.x), rounded(n.y), rounded(n.z)});
    REQUIRE(near.kind == PointLocation::Kind::on_front);
    CHECK(scene.polygons[static_cast<std::size_t>(near.polygon)].number == scene.polygons[static_cast<std::size_t>(i)].number);
  }
}
