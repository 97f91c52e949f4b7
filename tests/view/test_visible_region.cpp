// The exact visible region of a source from a point (paper sec. 4.2.1): hand-derived regions,
// vertex tags, degenerate coincidences, an independent check by exact segment-triangle occlusion,
// and invariance under exact motions.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/generators.hpp"
#include "view/sampling.hpp"
#include "support/run.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <sstream>

using namespace penumbra;
using namespace penumbra::test;
using namespace penumbra::view_checks;

namespace {

/// An axis-aligned rectangle [x0,x1]×[y0,y1] at height z as OBJ text, facing down (-z) or up.
std::string rect_z(const std::string& name, const std::string& material, const std::string& x0, const std::string& x1,
                   const std::string& y0, const std::string& y1, const std::string& z, bool down) {
  std::ostringstream os;
  os << "o " << name << "\nusemtl " << material << "\n";
  os << "v " << x0 << ' ' << y0 << ' ' << z << "\nv " << x1 << ' ' << y0 << ' ' << z << "\nv " << x1 << ' ' << y1 << ' '
     << z << "\nv " << x0 << ' ' << y1 << ' ' << z << "\n";
  os << (down ? "f -1 -2 -3 -4\n" : "f -4 -3 -2 -1\n");
  return os.str();
}

/// The test source: the square [-1,1]² at z = 4, facing down, polygon 0.
std::string square_source() { return "mtllib std.mtl\n" + rect_z("light", "light", "-1", "1", "-1", "1", "4", true); }

const Point_3 origin{0, 0, 0};

int count_kind(const VisibleRegion& r, RegionVertexKind k) { return r.kind_counts()[static_cast<std::size_t>(k)]; }

const RegionVertex* vertex_at(const VisibleRegion& r, const Point_3& p) {
  for (const auto& loop : r.loops)
    for (const RegionVertex& v : loop)
      if (v.point == p) return &v;
  return nullptr;
}

} // namespace

TEST_CASE("an unoccluded source is its own region, four source vertices", "[view]") {
  Scene s = load_ok(square_source() + rect_z("floor", "white", "-2", "2", "-2", "2", "0", false));
  ExactViewer viewer(s);
  VisibleRegion r = viewer.visible_region(0, origin);
  INFO(describe(r));
  CHECK(r.is_valid(&std::cerr));
  CHECK(r.unoccluded);
  REQUIRE(r.loops.size() == 1);
  CHECK(count_kind(r, RegionVertexKind::source_vertex) == 4);
  CHECK(r.vector_area_2x() == Vector_3{0, 0, -8}); // area 4, along the source's normal -z
}

TEST_CASE("a centred parallel blocker leaves a square with a square hole", "[view]") {
  // Blocker [-1/4,1/4]² at z = 2 projects from the origin onto z = 4 scaled by 4/2: [-1/2,1/2]²
  Scene s = load_ok(square_source() + rect_z("blocker", "white", "-0.25", "0.25", "-0.25", "0.25", "2", true));
  ExactViewer viewer(s);
  VisibleRegion r = viewer.visible_region(0, origin);
  INFO(describe(r));
  CHECK(r.is_valid(&std::cerr));
  CHECK_FALSE(r.unoccluded);
  CHECK(r.blockers == 1);
  REQUIRE(r.loops.size() == 2);
  CHECK(count_kind(r, RegionVertexKind::source_vertex) == 4);
  CHECK(count_kind(r, RegionVertexKind::blocker_vertex) == 4);
  CHECK(r.vector_area_2x() == Vector_3{0, 0, -6}); // 4 - 1 = 3
  const RegionVertex* corner = vertex_at(r, {Rational(1, 2), Rational(1, 2), 4});
  REQUIRE(corner);
  CHECK(corner->kind == RegionVertexKind::blocker_vertex);
  REQUIRE(corner->generators.size() == 1);
  CHECK(corner->generators[0].kind == ViewGenerator::Kind::blocker_vertex);
  CHECK(corner->generators[0].polygon == 1);
  // The blocker facing up or down makes no difference: occlusion is two-sided
  Scene up = load_ok(square_source() + rect_z("blocker", "white", "-0.25", "0.25", "-0.25", "0.25", "2", false));
  CHECK(ExactViewer(up).visible_region(0, origin).vector_area_2x() == r.vector_area_2x());
}

TEST_CASE("a blocker across the source's edge gives edge crossings (VEE)", "[view]") {
  // [1/4,1]×[-1/4,1/4] at z = 2 projects to [1/2,2]×[-1/2,1/2]; it crosses the edge x = 1
  Scene s = load_ok(square_source() + rect_z("blocker", "white", "0.25", "1", "-0.25", "0.25", "2", true));
  VisibleRegion r = ExactViewer(s).visible_region(0, origin);
  INFO(describe(r));
  CHECK(r.is_valid(&std::cerr));
  REQUIRE(r.loops.size() == 1);
  CHECK(r.vector_area_2x() == Vector_3{0, 0, -7}); // 4 - 1/2
  CHECK(count_kind(r, RegionVertexKind::source_vertex) == 4);
  CHECK(count_kind(r, RegionVertexKind::blocker_vertex) == 2);
  CHECK(count_kind(r, RegionVertexKind::edge_crossing) == 2);
  const RegionVertex* x = vertex_at(r, {1, Rational(1, 2), 4});
  REQUIRE(x);
  CHECK(x->kind == RegionVertexKind::edge_crossing);
  REQUIRE(x->generators.size() == 2);
  CHECK(x->generators[0].kind == ViewGenerator::Kind::source_edge);
  CHECK(x->generators[1].kind == ViewGenerator::Kind::blocker_edge);
}

TEST_CASE("a blocker that hides the whole source leaves nothing", "[view]") {
  Scene s = load_ok(square_source() + rect_z("blocker", "white", "-0.5", "0.5", "-0.5", "0.5", "2", true));
  VisibleRegion r = ExactViewer(s).visible_region(0, origin);
  INFO(describe(r));
  CHECK(r.loops.empty());
  CHECK(r.blockers == 1);
}

TEST_CASE("degenerate positions are explicit rules, not accidents", "[view][degenerate]") {
  SECTION("a blocker whose shadow only touches the source's edge removes nothing") {
    // [1/2,3/4]×[-1/4,1/4] at z = 2 projects to [1,3/2]×[-1/2,1/2]: outside, sharing x = 1
    Scene s = load_ok(square_source() + rect_z("blocker", "white", "0.5", "0.75", "-0.25", "0.25", "2", true));
    VisibleRegion r = ExactViewer(s).visible_region(0, origin);
    INFO(describe(r));
    CHECK(r.unoccluded);
    CHECK(r.blockers == 0);
    CHECK(r.vector_area_2x() == Vector_3{0, 0, -8});
  }
  SECTION("a polygon coplanar with the source (a ceiling around a flush light) does not block") {
    Scene s = load_ok(square_source() + rect_z("ceiling", "white", "-3", "3", "-3", "3", "4", true));
    VisibleRegion r = ExactViewer(s).visible_region(0, origin);
    CHECK(r.unoccluded);
    CHECK(r.vector_area_2x() == Vector_3{0, 0, -8});
  }
  SECTION("a polygon seen edge-on from the point does not block") {
    // The vertical quad x = 0 contains the origin's sight lines to x = 0 only: no area
    Scene s = load_ok(square_source() + "o wall\nusemtl white\nv 0 -0.5 1\nv 0 0.5 1\nv 0 0.5 3\nv 0 -0.5 3\nf -4 -3 -2 -1\n");
    VisibleRegion r = ExactViewer(s).visible_region(0, origin);
    CHECK(r.unoccluded);
  }
  SECTION("a blocker vertex projecting onto the source's edge is a degenerate vertex, tagged grazing") {
    // Triangle (1/2,0,2), (0,1/4,2), (0,-1/4,2) projects to (1,0), (0,1/2), (0,-1/2): its tip on x = 1
    Scene s = load_ok(square_source() + "o tri\nusemtl white\nv 0.5 0 2\nv 0 0.25 2\nv 0 -0.25 2\nf -3 -2 -1\n");
    VisibleRegion r = ExactViewer(s).visible_region(0, origin);
    INFO(describe(r));
    CHECK(r.is_valid(&std::cerr));
    CHECK(r.vector_area_2x() == Vector_3{0, 0, -7}); // the hole has area 1/2
    const RegionVertex* tip = vertex_at(r, {1, 0, 4});
    REQUIRE(tip);
    CHECK(tip->kind == RegionVertexKind::degenerate);
    CHECK(tip->tags == std::vector<Degeneracy>{Degeneracy::grazing});
    CHECK(r.degeneracies()[Degeneracy::grazing] >= 1);
  }
  SECTION("two blocker vertices aligned with the point are one degenerate vertex, aligned_vertices") {
    // A = [1/4,1/2]² at z = 2 projects to [1/2,1]²; B = [0,3/8]² at z = 3 projects to [0,1/2]²:
    // their corners (1/4,1/4,2) and (3/8,3/8,3) lie on one line through the origin
    Scene s = load_ok(square_source() + rect_z("a", "white", "0.25", "0.5", "0.25", "0.5", "2", true) +
                      rect_z("b", "white", "0", "0.375", "0", "0.375", "3", true));
    VisibleRegion r = ExactViewer(s).visible_region(0, origin);
    INFO(describe(r));
    CHECK(r.is_valid(&std::cerr));
    CHECK(r.vector_area_2x() == Vector_3{0, 0, -7}); // 4 - 1/4 - 1/4
    const RegionVertex* pinch = vertex_at(r, {Rational(1, 2), Rational(1, 2), 4});
    REQUIRE(pinch);
    CHECK(pinch->kind == RegionVertexKind::degenerate);
    CHECK(std::find(pinch->tags.begin(), pinch->tags.end(), Degeneracy::aligned_vertices) != pinch->tags.end());
  }
  SECTION("a point in the source's plane or behind it sees nothing") {
    Scene s = load_ok(square_source() + rect_z("floor", "white", "-2", "2", "-2", "2", "0", false));
    ExactViewer viewer(s);
    CHECK(viewer.side(0, {5, 5, 4}) == ViewpointSide::in_plane);
    CHECK(viewer.visible_region(0, {5, 5, 4}).loops.empty());
    CHECK(viewer.side(0, {0, 0, 5}) == ViewpointSide::behind);
    CHECK(viewer.visible_region(0, {0, 0, 5}).loops.empty());
  }
}

TEST_CASE("blockers that cross the source's plane cut it where they meet it", "[view][degenerate]") {
  // A vertical wall x = 1/2, z in [3, 5], crosses the source plane z = 4. The sight line from the
  // origin to (sx, sy, 4) meets x = 1/2 at height 2/sx, before the source iff sx > 1/2, and within
  // the wall iff 2/sx >= 3: the strip 1/2 < sx <= 2/3 is hidden, area (2/3 - 1/2)·2 = 1/3
  Scene s = load_ok(square_source() + "o wall\nusemtl white\nv 0.5 -2 3\nv 0.5 2 3\nv 0.5 2 5\nv 0.5 -2 5\nf -4 -3 -2 -1\n");
  VisibleRegion r = ExactViewer(s).visible_region(0, origin);
  INFO(describe(r));
  CHECK(r.is_valid(&std::cerr));
  CHECK(r.vector_area_2x() == Vector_3{0, 0, Rational(-22, 3)}); // 2 · (4 - 1/3)
  const RegionVertex* foot = vertex_at(r, {Rational(2, 3), 1, 4});
  REQUIRE(foot);
  CHECK(foot->kind == RegionVertexKind::edge_crossing);
  const RegionVertex* meet = vertex_at(r, {Rational(1, 2), 1, 4});
  REQUIRE(meet);
  CHECK(std::any_of(meet->generators.begin(), meet->generators.end(),
                    [](const ViewGenerator& g) { return g.kind == ViewGenerator::Kind::blocker_plane; }));
}

TEST_CASE("regions agree with exact segment-triangle occlusion on the Cornell box", "[view]") {
  LoadResult lr = load_obj_file(source_path("scenes/cornell_box.obj"));
  REQUIRE(lr.scene);
  const Scene& s = *lr.scene;
  ExactViewer viewer(s);
  int light = s.emitters().at(0);
  // Floor points around the blocks (partly shadowed), a wall point and a block top
  std::vector<Point_3> points = {{278, 0, 279}, {100, 0, 100}, {330, 0, 200}, {250, 0, 500},
                                 {500, 0, 150}, {0, 274, 279}, {186, 165, 169}, {420, 0, 200}};
  int decided = 0, occluded = 0;
  for (const Point_3& p : points) {
    VisibleRegion r = viewer.visible_region(light, p);
    INFO("point " << to_string(p));
    CHECK(r.is_valid(&std::cerr));
    occluded += !r.unoccluded;
    SamplingCheck c = check_by_sampling(s, r, 200, 7);
    INFO(c.first_mismatch);
    CHECK(c.mismatches == 0);
    decided += c.decided;
  }
  CHECK(decided > 1000);
  CHECK(occluded >= 2);
}

TEST_CASE("regions agree with exact occlusion for random lattice blockers", "[view][prop]") {
  rc::prop("visibility of samples matches membership", [](void) {
    int n = *rc::gen::inRange(1, 5);
    std::string obj = square_source();
    for (int i = 0; i < n; ++i) {
      // Triangles with lattice vertices in [-2,2]² × {1, 2, 3}: many aligned and coplanar cases
      std::array<Point_3, 3> t;
      for (Point_3& v : t) {
        v = {*rc::gen::inRange(-4, 5), *rc::gen::inRange(-4, 5), *rc::gen::inRange(1, 4)};
        v.x /= 2;
        v.y /= 2;
      }
      RC_PRE(!collinear(t[0], t[1], t[2]));
      obj += "o t" + std::to_string(i) + "\nusemtl white\n";
      for (const Point_3& v : t) obj += "v " + to_string(v.x) + " " + to_string(v.y) + " " + to_string(v.z) + "\n";
      obj += "f -3 -2 -1\n";
    }
    LoadResult lr = load_text(obj);
    RC_PRE(lr.scene.has_value());
    // mpq_class(k, 4) is not in lowest terms, and GMP's arithmetic requires it: canonicalize
    Point_3 p{Rational(*rc::gen::inRange(-4, 5), 4), Rational(*rc::gen::inRange(-4, 5), 4), 0};
    p.x.canonicalize();
    p.y.canonicalize();
    VisibleRegion r = ExactViewer(*lr.scene).visible_region(0, p);
    RC_ASSERT(r.is_valid(&std::cerr));
    SamplingCheck c = check_by_sampling(*lr.scene, r, 60, 11);
    if (c.mismatches > 0) RC_FAIL(c.first_mismatch);
  });
}

TEST_CASE("regions are invariant under exact motions and mirrors", "[view][prop]") {
  const std::string base = square_source() + rect_z("a", "white", "0.25", "1", "-0.25", "0.25", "2", true) +
                           "o tri\nusemtl white\nv 0.5 0 3\nv -0.5 0.5 2\nv -0.5 -0.5 2.5\nf -3 -2 -1\n";
  Scene s = load_ok(base);
  VisibleRegion r = ExactViewer(s).visible_region(0, origin);
  REQUIRE(r.is_valid(&std::cerr));
  rc::prop("transformed vertices and kinds are the region's, transformed", [&](void) {
    ExactTransform x = *exact_transform();
    // Transform the scene's text exactly; a mirror reverses every face so fronts stay fronts
    Scene t = s;
    for (Point_3& v : t.vertices) v = x(v);
    for (Polygon& p : t.polygons) {
      if (x.is_mirror()) std::reverse(p.vertices.begin(), p.vertices.end());
      std::vector<Point_3> pts = t.points_of(p);
      p.normal = newell_normal(pts);
    }
    RC_ASSERT(t.is_valid(&std::cerr));
    VisibleRegion rt = ExactViewer(t).visible_region(0, x(origin));
    RC_ASSERT(rt.is_valid(&std::cerr));
    std::vector<std::pair<Point_3, RegionVertexKind>> want, got;
    for (const auto& loop : r.loops)
      for (const RegionVertex& v : loop) want.push_back({x(v.point), v.kind});
    for (const auto& loop : rt.loops)
      for (const RegionVertex& v : loop) got.push_back({v.point, v.kind});
    auto less = [](const auto& a, const auto& b) { return compare_xyz(a.first, b.first) < 0; };
    std::sort(want.begin(), want.end(), less);
    std::sort(got.begin(), got.end(), less);
    RC_ASSERT(want == got);
  });
}
