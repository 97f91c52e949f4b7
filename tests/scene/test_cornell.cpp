// The Cornell box as published (../shared/notes/reference-values.md sec. 4.6): expectations come
// from the published geometry, derived by hand, not from the program's output.
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/check.hpp"

#include "support/run.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace penumbra;
using namespace penumbra::test;

namespace {
const SceneCheck& cornell() {
  static const SceneCheck c = check_scene_file(source_path("scenes/cornell_box.obj"));
  return c;
}
int number_of(const Scene& s, int index) { return s.polygons[static_cast<std::size_t>(index)].number; }
} // namespace

TEST_CASE("the Cornell box loads with no error and one non-planar warning", "[scene][cornell]") {
  const SceneCheck& c = cornell();
  REQUIRE(c.scene);
  CHECK(c.error_count() == 0);
  REQUIRE(c.warning_count() == 1);
  CHECK(c.diagnostics[0].code == "non_planar");
  CHECK(c.diagnostics[0].loc.line == 60); // the left (red) wall's f line
  const Scene& s = *c.scene;
  CHECK(s.is_valid());
  CHECK(s.face_statements == 16); // floor, light, ceiling, 3 walls, 2 blocks of 5 quads
  CHECK(s.polygons.size() == 17);  // the red wall becomes 2 triangles
}

TEST_CASE("the red wall is not planar by the published determinant", "[scene][cornell]") {
  // reference-values.md: det of the 4th vertex against the plane of the first three = 982044.672
  const Scene& s = *cornell().scene;
  std::vector<Point_3> wall;
  for (const Polygon& p : s.polygons)
    if (p.number == 5) {
      REQUIRE(p.vertices.size() == 3);
      wall.push_back(s.vertices[static_cast<std::size_t>(p.vertices[0])]);
    }
  REQUIRE(wall.size() == 2);
  // 552.8 = 2764/5, 549.6 = 2748/5, 559.2 = 2796/5, 548.8 = 2744/5
  Point_3 v0{Rational(2764, 5), 0, 0}, v1{Rational(2748, 5), 0, Rational(2796, 5)},
      v2{556, Rational(2744, 5), Rational(2796, 5)}, v3{556, Rational(2744, 5), 0};
  Rational det = dot(cross(v1 - v0, v2 - v0), v3 - v0);
  CHECK(abs(det) == Rational(122755584, 125)); // 982044.672 in lowest terms
}

TEST_CASE("the light is the one emitter, 130 x 105 mm, facing down", "[scene][cornell]") {
  const Scene& s = *cornell().scene;
  std::vector<int> em = s.emitters();
  REQUIRE(em.size() == 1);
  const Polygon& light = s.polygons[static_cast<std::size_t>(em[0])];
  CHECK(light.number == 1);
  CHECK(light.normal == Vector_3{0, -2 * 130 * 105, 0});
  CHECK(light.area == 13650.0);
}

TEST_CASE("contacts: blocks on the floor, light flush with the ceiling", "[scene][cornell]") {
  const SceneCheck& c = cornell();
  const Scene& s = *c.scene;
  // Short block sides are faces 7-10, tall block sides 12-15; each side's bottom edge lies on
  // the floor (face 0) at y = 0 inside it. The light (1) lies in the ceiling's plane (2) inside it.
  std::set<std::pair<int, int>> segments, overlaps;
  for (const Contact& k : c.contacts) {
    std::pair<int, int> key{number_of(s, k.a), number_of(s, k.b)};
    if (k.kind == ContactKind::segment) segments.insert(key);
    else if (k.kind == ContactKind::overlap) {
      overlaps.insert(key);
      CHECK(k.coplanar);
      CHECK(k.same_facing);
      CHECK(k.overlap_area == Approx(13650.0).epsilon(1e-12));
    } else {
      FAIL("unexpected contact kind " << to_string(k.kind));
    }
  }
  std::set<std::pair<int, int>> expected_segments = {{0, 7}, {0, 8}, {0, 9}, {0, 10}, {0, 12}, {0, 13}, {0, 14}, {0, 15}};
  CHECK(segments == expected_segments);
  CHECK(overlaps == std::set<std::pair<int, int>>{{1, 2}});
  CHECK(c.degeneracies[Degeneracy::touching] == 9);
}

TEST_CASE("the room is watertight but for its open front", "[scene][cornell]") {
  const SceneCheck& c = cornell();
  const Adjacency& adj = *c.adjacency;
  CHECK(adj.is_valid(*c.scene));
  CHECK(adj.non_manifold_edges().empty());
  // Room: 12 box edges + the red wall's diagonal; light: 4; blocks without bottoms: 12 each
  CHECK(adj.edges().size() == 13 + 4 + 24);
  // Boundaries: the room's 4 front edges, the light's 4, the blocks' 8 bottom edges
  CHECK(adj.boundary_edge_count() == 16);
  // The floor (index 0) borders the back wall, the green wall and the red wall's first triangle
  CHECK(adj.neighbours(0) == std::vector<int>{3, 4, 5});
}
