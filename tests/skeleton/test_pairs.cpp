// The skeleton's pair query (paper sec. 4.1) against exact polygon clipping: a pair some interior
// point of one sees part of the other from is never ruled out, and pairs that geometry hides are.
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/scene/load.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/skeleton/arcs.hpp"
#include "penumbra/skeleton/pairs.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/view/visible_region.hpp"
#include "support/build_kind.hpp"
#include "support/scene_files.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <tuple>
#include <numeric>
#include <random>

namespace penumbra {
namespace {

VisiblePairs pairs_of(const Scene& scene) {
  Adjacency adjacency = Adjacency::build(scene);
  SkeletonScene skeleton(scene, adjacency);
  SkeletonNodes nodes = SkeletonNodes::find(skeleton);
  return VisiblePairs::build(skeleton, nodes, find_contacts(scene));
}

/// Points strictly inside polygon a: per triangle of the fan from its first vertex, the centroid
/// and a point near each corner; for a non-convex polygon only those the polygon holds.
std::vector<Point_3> interior_samples(const Scene& scene, int a) {
  std::vector<Point_3> v = scene.points_of(scene.polygons[static_cast<std::size_t>(a)]);
  std::vector<Point_3> out;
  const Rational third(1, 3), near(2, 3), far(1, 6);
  for (std::size_t k = 1; k + 1 < v.size(); ++k) {
    std::array<Point_3, 3> t{v[0], v[k], v[k + 1]};
    auto at = [&](const Rational& w0, const Rational& w1, const Rational& w2) {
      return Point_3{w0 * t[0].x + w1 * t[1].x + w2 * t[2].x, w0 * t[0].y + w1 * t[1].y + w2 * t[2].y,
                     w0 * t[0].z + w1 * t[1].z + w2 * t[2].z};
    };
    for (Point_3 p : {at(third, third, third), at(near, far, far), at(far, near, far), at(far, far, near)}) {
      std::vector<int> in = polygons_containing(scene, p);
      if (std::find(in.begin(), in.end(), a) != in.end()) out.push_back(p);
    }
  }
  return out;
}

} // namespace

TEST_CASE("pair query: no pair that exact clipping sees through is ruled out", "[skeleton][pairs]") {
  // Over every corpus scene (the degenerate ones: touching, coplanar, aligned; the Cornell box;
  // the paper's scenes in optimised builds), every facing pair (a, b): if the exact Boolean view
  // of b from some interior point of a is not empty, the skeleton must not rule the pair out.
  std::size_t scenes = 0, checked = 0, seen = 0;
  for (const std::filesystem::path& file : test::corpus_obj_files()) {
    LoadResult loaded = load_scene_file(file);
    if (!loaded.scene) continue; // the scenes that must fail to load
    const Scene& scene = *loaded.scene;
    if (scene.polygons.size() > (test::sanitized_build ? 20u : 70u)) continue;
    INFO(file.filename().string());
    VisiblePairs pairs = pairs_of(scene);
    ExactViewer viewer(scene);
    ++scenes;
    for (int a = 0; a < static_cast<int>(scene.polygons.size()); ++a) {
      std::vector<Point_3> samples = interior_samples(scene, a);
      for (int b = 0; b < static_cast<int>(scene.polygons.size()); ++b) {
        if (a == b || !can_exchange(scene, a, b)) continue;
        ++checked;
        bool visible = std::any_of(samples.begin(), samples.end(),
                                   [&](const Point_3& p) { return !viewer.visible_region(b, p).loops.empty(); });
        seen += visible;
        INFO("polygons " << a << " and " << b);
        if (visible) CHECK(pairs.may_see(a, b));
        CHECK(pairs.may_see(a, b) == pairs.may_see(b, a));
      }
    }
  }
  INFO(scenes << " scenes, " << checked << " ordered facing pairs, " << seen << " seen");
  CHECK(scenes >= 30);
  CHECK(seen > 0);
}

namespace {

/// The scene with its faces in another order: polygon k of the result is polygon order[k].
Scene with_faces_in(const Scene& scene, const std::vector<int>& order) {
  Scene shuffled = scene;
  for (std::size_t k = 0; k < order.size(); ++k) {
    shuffled.polygons[k] = scene.polygons[static_cast<std::size_t>(order[k])];
    shuffled.polygons[k].number = static_cast<int>(k);
    shuffled.polygons[k].part = 0;
  }
  return shuffled;
}

} // namespace

TEST_CASE("pair query: the pairs kept do not depend on the order of the faces", "[skeleton][pairs]") {
  // A line ending where several polygons meet (an edge or vertex they share) is filed under the
  // first of them by geometry (SkeletonScene::face_rank), so a scene's file order does not change
  // which pairs the query keeps, facing or not.
  std::mt19937 rng(3);
  std::size_t scenes = 0, pairs_compared = 0;
  for (const std::filesystem::path& file : test::corpus_obj_files()) {
    LoadResult loaded = load_scene_file(file);
    if (!loaded.scene || loaded.scene->polygons.size() > (test::sanitized_build ? 20u : 70u)) continue;
    const Scene& scene = *loaded.scene;
    const int n = static_cast<int>(scene.polygons.size());
    VisiblePairs original = pairs_of(scene);
    for (int trial = 0; trial < 2; ++trial) {
      std::vector<int> order(static_cast<std::size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      const Scene shuffled = with_faces_in(scene, order);
      VisiblePairs moved = pairs_of(shuffled);
      INFO(file.filename().string() << ", order " << trial);
      for (int p = 0; p < n; ++p)
        for (int q = p + 1; q < n; ++q) {
          const int a = order[static_cast<std::size_t>(p)], b = order[static_cast<std::size_t>(q)];
          INFO("polygons " << a << " and " << b);
          CHECK(moved.may_see(p, q) == original.may_see(a, b));
          ++pairs_compared;
        }
    }
    ++scenes;
  }
  CHECK(scenes >= 30);
  CHECK(pairs_compared > 1000);
}

namespace {

/// The global arcs counted by the polygons at their ends (named through `label`: the original
/// polygon of a shuffled face) and by type.
std::map<std::tuple<int, int, int>, int> arcs_by_pair(const Scene& scene, const std::vector<int>& label) {
  Adjacency adjacency = Adjacency::build(scene);
  SkeletonScene skeleton(scene, adjacency);
  SkeletonNodes nodes = SkeletonNodes::find(skeleton);
  SkeletonArcs arcs = SkeletonArcs::build(skeleton, nodes);
  std::map<std::tuple<int, int, int>, int> out;
  for (const Arc& a : arcs.arcs()) {
    auto name = [&](int f) { return f < 0 ? -1 : label[static_cast<std::size_t>(f)]; };
    int p = name(a.extremities[0]), q = name(a.extremities[1]);
    ++out[{std::min(p, q), std::max(p, q), static_cast<int>(a.support.type)}];
  }
  return out;
}

} // namespace

TEST_CASE("arcs: the arcs of each polygon pair, by type, do not depend on the order of the faces",
          "[skeleton][arcs][pairs]") {
  // The line traced inside each interval of a pencil is built from the nodes' directions scaled to
  // a largest coordinate of 1, so it does not depend on how a node's direction was built (which
  // of its faces or edges came first): the same arcs join the same polygons in any file order.
  std::mt19937 rng(5);
  std::size_t scenes = 0;
  for (const std::filesystem::path& file : test::corpus_obj_files()) {
    LoadResult loaded = load_scene_file(file);
    if (!loaded.scene || loaded.scene->polygons.size() > (test::sanitized_build ? 20u : 70u)) continue;
    const Scene& scene = *loaded.scene;
    std::vector<int> identity(scene.polygons.size());
    std::iota(identity.begin(), identity.end(), 0);
    const auto original = arcs_by_pair(scene, identity);
    for (int trial = 0; trial < 2; ++trial) {
      std::vector<int> order = identity;
      std::shuffle(order.begin(), order.end(), rng);
      INFO(file.filename().string() << ", order " << trial);
      CHECK(arcs_by_pair(with_faces_in(scene, order), order) == original);
    }
    ++scenes;
  }
  CHECK(scenes >= 30);
}

TEST_CASE("pair query: a slab wider than floor and ceiling hides one from the other", "[skeleton][pairs]") {
  // test::floor_under_slab(): every segment from the floor to the light crosses the slab. The
  // slab's bottom sees the floor, its top the light.
  Scene scene = test::load_ok(test::floor_under_slab());
  REQUIRE(scene.polygons.size() == 8);
  REQUIRE(can_exchange(scene, 0, 1));
  VisiblePairs pairs = pairs_of(scene);
  CHECK_FALSE(pairs.may_see(0, 1));
  CHECK(pairs.may_see(0, 2)); // the slab's bottom
  CHECK(pairs.may_see(1, 3)); // the slab's top
}

TEST_CASE("pair query: a leg's top flush under a table top sees nothing above", "[skeleton][pairs]") {
  // A leg [0,1]^2 x [0,1] under a table top [-1,2]^2 x [1,2] (resting: the leg's top face lies in
  // the table top's bottom face) and a light above. Every line leaving the leg's top upward enters
  // the table, so the pair (leg top, light) is hidden, although the two face each other.
  std::string obj = "mtllib std.mtl\no light\nusemtl light\nv -1 -1 3\nv -1 2 3\nv 2 2 3\nv 2 -1 3\nf -4 -3 -2 -1\n"
                    "o leg\nusemtl white\n"
                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                    "f -4 -3 -2 -1\nf -8 -7 -3 -4\nf -7 -6 -2 -3\nf -6 -5 -1 -2\nf -5 -8 -4 -1\n"
                    "o table\nusemtl white\n"
                    "v -1 -1 1\nv 2 -1 1\nv 2 2 1\nv -1 2 1\nv -1 -1 2\nv 2 -1 2\nv 2 2 2\nv -1 2 2\n"
                    "f -8 -5 -6 -7\nf -4 -3 -2 -1\nf -8 -7 -3 -4\nf -7 -6 -2 -3\nf -6 -5 -1 -2\nf -5 -8 -4 -1\n";
  Scene scene = test::load_ok(obj);
  REQUIRE(scene.polygons.size() == 12);
  const int light = 0, leg_top = 1;
  REQUIRE(can_exchange(scene, leg_top, light));
  VisiblePairs pairs = pairs_of(scene);
  CHECK_FALSE(pairs.may_see(leg_top, light));
  CHECK(pairs.may_see(light, 7)); // the table's top face
}

} // namespace penumbra
