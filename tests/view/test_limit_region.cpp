// One-sided limits at boundary vertices (docs/design.md, "Gathering at boundary vertices"): the
// limit view and form factor at v as the receiver point v + δu tends to v from the receiver's
// interior. Expected values from mathematics (a corner's wall takes 3/8 of the hemisphere, an
// edge's wall 1/2, a closed scene's form factors sum to 1) and from the ordinary exact method at
// v + δu for shrinking exact δ (the convergence oracle); never from the limit code itself.
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/box_scenes.hpp"
#include "support/scene_text.hpp"
#include "view/limit_checks.hpp"
#include "view/sampling.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace penumbra;
using namespace penumbra::test;
using namespace penumbra::limit_checks;
using namespace penumbra::view_checks;

namespace {

// The room [0,1]³, faces inward: polygons 0 floor (z = 0), 1 ceiling, 2 wall x = 0, 3 wall x = 1,
// 4 wall y = 1, 5 wall y = 0
constexpr int floor_z0 = 0, wall_x0 = 2, wall_x1 = 3, wall_y1 = 4, wall_y0 = 5;

std::string room() { return "mtllib std.mtl\n" + box("room", axis_box(0, 1), true, "light"); }

/// The block [0.3, 0.6]² × [0, 0.3] standing on the room's floor: polygons 6 (+z), 7 (x = 0.3),
/// 8 (x = 0.6), 9 (y = 0.6), 10 (y = 0.3).
std::string block() { return standing_box("block", axis_box({"0.3", "0.3", "0"}, {"0.6", "0.6", "0.3"}), "white"); }
constexpr int block_x03 = 7, block_y03 = 10;

Rational q(long a, long b = 1) {
  Rational r(a, b);
  r.canonicalize();
  return r;
}

/// |F(v + δu) - limit| for δ = 10^-3, 10^-5, 10^-7 (exact), the ordinary exact method.
std::array<double, 3> convergence(const ExactViewer& viewer, int source, const GatherPoint& g, double limit) {
  const Vector_3& n = viewer.scene().polygons[static_cast<std::size_t>(g.receiver)].normal;
  std::array<double, 3> err{};
  const long denominators[] = {1000, 100000, 10000000};
  for (std::size_t k = 0; k < 3; ++k) {
    Point_3 p = g.v + q(1, denominators[k]) * g.u;
    err[k] = std::abs(exact_ff(viewer, source, p, n) - limit);
  }
  return err;
}

/// The oracle: the error falls with δ, and is below 1e-4 at δ = 10^-7 (the measured rate is O(δ):
/// each step of 100 in δ divides it by about 100; we ask for at least 10).
void check_converges(const ExactViewer& viewer, int source, const GatherPoint& g, const char* what) {
  LimitValue lim = limit_ff(viewer, source, g);
  std::array<double, 3> e = convergence(viewer, source, g, lim.exact);
  INFO(what << ": source " << source << " at " << g.v << " u " << (Point_3{g.u.x, g.u.y, g.u.z}) << ": limit "
            << lim.exact << " (rule " << to_string(lim.view.rule) << "), errors " << e[0] << ' ' << e[1] << ' '
            << e[2]);
  std::cout << "[limit] " << what << " source " << source << ": limit " << lim.exact << ", |F(δ) - limit| " << e[0]
            << ' ' << e[1] << ' ' << e[2] << '\n';
  CHECK(lim.view.region.is_valid(&std::cerr));
  CHECK(std::abs(lim.stored - lim.exact) < 1e-12);
  CHECK(e[2] < 1e-4);
  if (e[0] > 1e-12) {
    CHECK(e[1] * 10 < e[0] + 1e-13);
    CHECK(e[2] * 10 < e[1] + 1e-13);
  }
}

} // namespace

TEST_CASE("limit: a room corner's walls take 3/8 of the floor's hemisphere each", "[limit][view]") {
  Scene s = load_ok(room());
  ExactViewer viewer(s);
  GatherPoint corner{floor_z0, {0, 0, 0}, {q(1, 2), q(1, 2), 0}}; // u toward the floor's centre
  for (int wall : {wall_y0, wall_x0}) {
    LimitValue f = limit_ff(viewer, wall, corner);
    CHECK(f.view.rule == LimitRule::in_source_plane);
    CHECK(std::abs(f.exact - 0.375) < 1e-14);
    CHECK(std::abs(f.stored - 0.375) < 1e-14);
    // The ordinary value at v itself is 0: v lies in the wall's plane
    CHECK(exact_ff(viewer, wall, corner.v, s.polygons[floor_z0].normal) == 0);
    check_converges(viewer, wall, corner, "room corner");
  }
  // u along the floor's edge y = 0: the wall y = 0 is seen edge-on (0), the wall x = 0 takes the
  // quarter of the azimuth between -x and +y: 1/4
  GatherPoint along{floor_z0, {0, 0, 0}, {1, 0, 0}};
  CHECK(limit_ff(viewer, wall_y0, along).view.rule == LimitRule::away);
  CHECK(limit_ff(viewer, wall_y0, along).exact == 0);
  CHECK(std::abs(limit_ff(viewer, wall_x0, along).exact - 0.25) < 1e-14);
}

TEST_CASE("limit: at a floor edge's midpoint the wall takes half the hemisphere", "[limit][view]") {
  Scene s = load_ok(room());
  ExactViewer viewer(s);
  GatherPoint mid{floor_z0, {q(1, 2), 0, 0}, {0, q(1, 2), 0}};
  LimitValue f = limit_ff(viewer, wall_y0, mid);
  CHECK(std::abs(f.exact - 0.5) < 1e-14);
  CHECK(std::abs(f.stored - 0.5) < 1e-14);
  check_converges(viewer, wall_y0, mid, "floor edge midpoint");
  // A generic u into the floor: still 1/2 (the wall fills the half-space y < 0 of directions)
  GatherPoint skew{floor_z0, {q(1, 2), 0, 0}, {q(1, 3), q(1, 2), 0}};
  CHECK(std::abs(limit_ff(viewer, wall_y0, skew).exact - 0.5) < 1e-14);
  check_converges(viewer, wall_y0, skew, "floor edge midpoint, skew u");
}

TEST_CASE("limit: a block standing on the floor, gathering at its foot", "[limit][view]") {
  Scene s = load_ok(room() + block());
  ExactViewer viewer(s);
  SECTION("v at the foot corner as a floor point, u away from the block: faces holding v block the walls") {
    for (const Vector_3& u : {Vector_3{-1, -2, 0}, Vector_3{1, -2, 0}, Vector_3{-2, 1, 0}}) {
      GatherPoint g{floor_z0, {q(3, 10), q(3, 10), 0}, u};
      LimitRegion view = viewer.limit_region(Element::whole(s, wall_x1), g.v, g.u);
      CHECK(view.rule == LimitRule::touching);
      CHECK(view.touching == std::vector<int>{floor_z0, block_x03, block_y03}); // the floor seen edge-on
      for (int source = 1; source <= 5; ++source) check_converges(viewer, source, g, "block foot, floor receiver");
    }
  }
  SECTION("v at the foot corner on a block face: the floor is in the source's plane") {
    std::vector<Point_3> face = s.points_of(s.polygons[block_y03]);
    GatherPoint g{block_y03, {q(3, 10), q(3, 10), 0}, centroid(face) - Point_3{q(3, 10), q(3, 10), 0}};
    LimitValue floor = limit_ff(viewer, floor_z0, g);
    CHECK(floor.view.rule == LimitRule::in_source_plane);
    CHECK(std::abs(floor.exact - 0.5) < 1e-14); // the floor fills the lower half of the hemisphere
    for (int source : {floor_z0, 1, wall_y0, wall_x0, 4})
      check_converges(viewer, source, g, "block foot, face receiver");
  }
  SECTION("v at the foot edge's midpoint on a block face") {
    GatherPoint g{block_y03, {q(9, 20), q(3, 10), 0}, {0, 0, 1}};
    for (int source : {floor_z0, 1, wall_y0}) check_converges(viewer, source, g, "block foot midpoint");
  }
}

TEST_CASE("limit: a lone panel through v blocks by the planes through its edges and u", "[limit][view]") {
  // The panel x = 0.3, y in [0.3, 0.6], z in [0, 0.3] (both-sided occluder), v its foot corner on
  // the floor: the shadow's side plane contains u, not the panel's normal
  std::string panel = "o panel\nusemtl white\nv 0.3 0.3 0\nv 0.3 0.6 0\nv 0.3 0.6 0.3\nv 0.3 0.3 0.3\nf -4 -3 -2 -1\n";
  Scene s = load_ok(room() + panel);
  ExactViewer viewer(s);
  for (const Vector_3& u : {Vector_3{-1, -1, 0}, Vector_3{-1, -3, 0}, Vector_3{-3, 1, 0}}) {
    GatherPoint g{floor_z0, {q(3, 10), q(3, 10), 0}, u};
    LimitRegion view = viewer.limit_region(Element::whole(s, wall_x1), g.v, g.u);
    CHECK(view.touching == std::vector<int>{floor_z0, 6});
    CHECK(std::find(view.tags.begin(), view.tags.end(), Degeneracy::touching) != view.tags.end());
    // At v itself the panel is seen edge-on and hides nothing
    CHECK(viewer.visible_region(Element::whole(s, wall_x1), g.v).unoccluded);
    // With u at 18° to the panel's plane, v + δu lies beside it: it hides the wall beyond
    if (u == Vector_3{-3, 1, 0}) CHECK(!view.region.unoccluded);
    for (int source : {1, wall_x1, wall_y1}) check_converges(viewer, source, g, "panel foot");
  }
}

TEST_CASE("limit: form factors at every boundary point of a closed scene sum to 1", "[limit][view][closed]") {
  auto check_scene = [](const Scene& s, const char* what, std::vector<int> skip = {}) {
    ExactViewer viewer(s);
    double worst = 0, worst_stored = 0;
    int points = 0;
    for (std::size_t r = 0; r < s.polygons.size(); ++r) {
      if (std::find(skip.begin(), skip.end(), static_cast<int>(r)) != skip.end()) continue;
      for (const GatherPoint& g : gather_points(s, static_cast<int>(r))) {
        LimitSum sum = limit_sum(viewer, g);
        INFO(what << ": receiver " << r << " at " << g.v << ": sum " << sum.exact << " stored " << sum.stored);
        CHECK(std::abs(sum.exact - 1) < 1e-12);
        CHECK(std::abs(sum.stored - 1) < 1e-12);
        worst = std::max(worst, std::abs(sum.exact - 1));
        worst_stored = std::max(worst_stored, std::abs(sum.stored - 1));
        ++points;
      }
    }
    std::cout << "[limit] " << what << ": " << points << " points, worst |Σ F - 1| " << worst << " (stored "
              << worst_stored << ")\n";
  };
  SECTION("the closed box with a rotated inner box") {
    check_scene(load_ok(room() + box("inner", rotated_box(), false, "white")), "closed box + rotated box");
  }
  SECTION("the closed box with a block standing on the floor") {
    check_scene(load_ok(room() + block()), "closed box + standing block");
  }
  SECTION("the Cornell box closed at the front, without its flush light") {
    // The light lies in the ceiling's plane inside it (counted twice); the front is open. The
    // front face emits, so that the scene has an emitter
    std::string obj(cornell_box_obj_text());
    std::size_t light = obj.find("f 5 6 7 8\n");
    REQUIRE(light != std::string::npos);
    obj.erase(light, 10);
    obj += "\no front\nusemtl light\nv 0 0 0\nv 552.8 0 0\nv 556.0 548.8 0\nv 0 548.8 0\nf -4 -3 -2 -1\n";
    LoadResult lr = load_obj_text(obj, "cornell_closed.obj", [](const std::string& n) -> std::optional<std::string> {
      if (n != "cornell_box.mtl") return std::nullopt;
      return std::string(cornell_box_mtl_text());
    });
    for (const Diagnostic& d : lr.diagnostics) UNSCOPED_INFO(format(d));
    REQUIRE(lr.scene);
    check_scene(*lr.scene, "Cornell box, closed");
  }
}

TEST_CASE("limit: the embedded Cornell box is open at the front, its sums at most 1", "[limit][view][cornell]") {
  Scene s = cornell_box();
  ExactViewer viewer(s);
  int light = -1;
  for (std::size_t i = 0; i < s.polygons.size(); ++i)
    if (s.polygons[i].number == 1) light = static_cast<int>(i);
  REQUIRE(light >= 0);
  for (std::size_t r = 0; r < s.polygons.size(); ++r) {
    if (static_cast<int>(r) == light) continue;
    for (const GatherPoint& g : gather_points(s, static_cast<int>(r))) {
      double sum = 0;
      for (std::size_t src = 0; src < s.polygons.size(); ++src)
        if (src != r && static_cast<int>(src) != light) sum += limit_ff(viewer, static_cast<int>(src), g).exact;
      INFO("receiver " << r << " at " << g.v << ": " << sum);
      CHECK(sum <= 1 + 1e-12);
      CHECK(sum > 0);
    }
  }
}

TEST_CASE("limit: strictly inside the receiver and on no other plane, the limit is the view at v", "[limit][view]") {
  Scene s = load_ok(room() + box("inner", rotated_box(), false, "white"));
  ExactViewer viewer(s);
  const Point_3 v{q(1, 7), q(2, 9), 0}; // inside the floor, away from the inner box's planes
  for (std::size_t src = 1; src < s.polygons.size(); ++src) {
    Element e = Element::whole(s, static_cast<int>(src));
    LimitRegion lim = viewer.limit_region(e, v, {1, 3, 0});
    VisibleRegion at_v = viewer.visible_region(e, v);
    INFO("source " << src);
    CHECK(same_region(lim.region, at_v));
    const Vector_3& ns = s.polygons[src].normal;
    std::vector<std::vector<Point_3>> loops = at_v.point_loops();
    double ordinary = contour_form_factor(s.points_of(s.polygons[src])[0], ns, loops, v, s.polygons[0].normal).value;
    double limit =
        limit_form_factor(s.points_of(s.polygons[src])[0], ns, loops, v, s.polygons[0].normal, {1, 3, 0}).value;
    CHECK(ordinary == limit);
    CHECK((lim.rule == LimitRule::ordinary || (lim.rule == LimitRule::away && at_v.loops.empty())));
  }
}

TEST_CASE("limit: degenerate inputs: u in the source's plane, v at a source vertex, blockers meeting at v",
          "[limit][view][degenerate]") {
  Scene s = load_ok(room() + block());
  ExactViewer viewer(s);
  SECTION("u in the source's plane: empty, F = 0 (the sight lines stay in the plane)") {
    GatherPoint g{wall_y0, {0, 0, 0}, {1, 0, 0}}; // v the wall's corner, u along its edge on the floor
    LimitValue f = limit_ff(viewer, floor_z0, g);
    CHECK(f.view.rule == LimitRule::away);
    CHECK(f.view.region.loops.empty());
    CHECK(f.exact == 0);
    CHECK(f.stored == 0);
    CHECK(std::find(f.view.tags.begin(), f.view.tags.end(), Degeneracy::point_on_source_edge) != f.view.tags.end());
  }
  SECTION("v at a source vertex, u toward its front: the whole source seen, tagged") {
    GatherPoint g{wall_x0, {0, 0, 0}, {0, q(1, 2), q(1, 2)}};
    LimitValue f = limit_ff(viewer, floor_z0, g);
    CHECK(f.view.rule == LimitRule::in_source_plane);
    CHECK(std::find(f.view.tags.begin(), f.view.tags.end(), Degeneracy::point_on_source_plane) != f.view.tags.end());
    CHECK(f.view.region.is_valid(&std::cerr));
    CHECK(std::abs(f.exact - 0.375) < 1e-14); // the corner again, seen from the wall x = 0
  }
  SECTION("two blockers meeting at v (the block's corner edge), v strictly in front of the source") {
    GatherPoint g{floor_z0, {q(3, 10), q(3, 10), 0}, {-1, -1, 0}};
    LimitRegion view = viewer.limit_region(Element::whole(s, wall_x1), g.v, g.u);
    CHECK(view.region.is_valid(&std::cerr));
    CHECK(view.touching.size() == 3); // the floor and the block's faces x = 0.3 and y = 0.3
    CHECK(view.rule == LimitRule::touching);
    // The block is closed: what its two faces at v hide in the limit, its far faces hide from v
    CHECK(view.region.vector_area_2x() == viewer.visible_region(Element::whole(s, wall_x1), g.v).vector_area_2x());
    check_converges(viewer, wall_x1, g, "block corner edge");
  }
  SECTION("a blocker edge through v, in the source's plane: zero-area shadows dropped, tagged grazing") {
    // v on the floor's edge y = 0 at x = 0.3, on the line of the block's foot edge x = 0.3; the
    // block's face x = 0.3 meets the floor on that line: no area
    GatherPoint g{wall_y0, {q(3, 10), 0, 0}, {0, 0, 1}};
    LimitValue f = limit_ff(viewer, floor_z0, g);
    CHECK(f.view.rule == LimitRule::in_source_plane);
    CHECK(std::find(f.view.tags.begin(), f.view.tags.end(), Degeneracy::grazing) != f.view.tags.end());
    check_converges(viewer, floor_z0, g, "blocker edge line through v");
  }
}
