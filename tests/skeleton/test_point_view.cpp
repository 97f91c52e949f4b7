// Views from the skeleton (paper sec. 4.2.1, 5.3): the visible region of every source from a point, read
// from the point's arcs, against the independent exact method (view/visible_region.hpp: pyramid
// clipping and exact Boolean operations), and closure in closed scenes against mathematics.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/obj_loader.hpp"
#include "penumbra/skeleton/check.hpp"
#include "penumbra/skeleton/point_view.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/build_kind.hpp"
#include "support/generators.hpp"
#include "support/obj_transform.hpp"
#include "support/run.hpp"
#include "support/scene_files.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

struct Setup {
  Scene scene;
  Adjacency adjacency;
  std::unique_ptr<SkeletonScene> skeleton;
  std::unique_ptr<PointViewer> viewer;
  std::unique_ptr<ExactViewer> exact;
};

std::unique_ptr<Setup> setup(const std::filesystem::path& file) {
  LoadResult loaded = load_obj_file(file);
  if (!loaded.scene) return nullptr;
  auto s = std::make_unique<Setup>();
  s->scene = std::move(*loaded.scene);
  s->adjacency = Adjacency::build(s->scene);
  s->skeleton = std::make_unique<SkeletonScene>(s->scene, s->adjacency);
  s->viewer = std::make_unique<PointViewer>(*s->skeleton);
  s->exact = std::make_unique<ExactViewer>(s->scene);
  return s;
}

std::string describe(const std::vector<ChainSegment>& chain) {
  std::ostringstream os;
  for (const ChainSegment& c : chain) os << "  " << to_string(c.a) << " -> " << to_string(c.b) << "\n";
  return os.str();
}

/// Every scene vertex against every polygon: the same region exactly, and the same form factor
/// (with the normal of each face at the vertex) to 1e-12. Returns the number of (vertex, source)
/// pairs compared.
struct Compared {
  int pairs = 0, nonempty = 0;
};

Compared compare_all(const Setup& s, std::size_t stride) {
  int compared = 0, nonempty = 0;
  for (std::size_t v = 0; v < s.scene.vertices.size(); v += stride) {
    const Point_3& P = s.scene.vertices[v];
    PointView view = s.viewer->view(P);
    for (std::size_t q = 0; q < s.scene.polygons.size(); ++q) {
      VisibleRegion want = s.exact->visible_region(static_cast<int>(q), P);
      VisibleRegion got = s.viewer->visible_region(view, static_cast<int>(q));
      INFO("vertex " << v << " " << to_string(P) << ", source " << q);
      std::ostringstream why;
      CHECK(got.is_valid(&why));
      INFO(why.str());
      std::vector<ChainSegment> a = canonical_chain(want.point_loops()), b = canonical_chain(got.point_loops());
      INFO("exact:\n" << describe(a) << "skeleton:\n" << describe(b));
      REQUIRE(a == b);
      if (!a.empty()) ++nonempty;
      const Polygon& poly = s.scene.polygons[q];
      for (const Polygon& at : s.scene.polygons) {
        if (std::find(at.vertices.begin(), at.vertices.end(), static_cast<int>(v)) == at.vertices.end()) continue;
        Point_3 origin = s.scene.vertices[static_cast<std::size_t>(poly.vertices[0])];
        double fa = contour_form_factor(origin, poly.normal, want.point_loops(), P, at.normal).value;
        double fb = contour_form_factor(origin, poly.normal, got.point_loops(), P, at.normal).value;
        CHECK(fb == Approx(fa).margin(1e-12));
      }
      ++compared;
    }
  }
  return {compared, nonempty};
}

} // namespace

TEST_CASE("skeleton views equal exact views: Cornell box", "[skeleton][view]") {
  auto s = setup(source_path("scenes/cornell_box.obj"));
  REQUIRE(s);
  Compared c = compare_all(*s, 1);
  CHECK(c.pairs > 100);
  CHECK(c.nonempty > 100);
}

TEST_CASE("skeleton views equal exact views: every scene file", "[skeleton][view][corpus]") {
  std::vector<std::filesystem::path> files = corpus_obj_files();
  int pairs = 0, nonempty = 0;
  for (const std::filesystem::path& file : files) {
    auto s = setup(file);
    if (!s) continue;
    INFO(file.filename().string());
    Compared c = compare_all(*s, sanitized_build ? 3 : 1);
    pairs += c.pairs;
    nonempty += c.nonempty;
  }
  CHECK(pairs > (sanitized_build ? 3000 : 11000));
  CHECK(nonempty > (sanitized_build ? 800 : 3000));
}

namespace {

/// The projected solid angle, over π, of the convex cone {d : d·g >= 0 for every g in `normals`}
/// measured with the normal normals[0] (so F of a whole hemisphere is 1): the contour formula over
/// the cone's extreme rays, or for a wedge with an edge line over (L, r1, -L, r2). Independent of
/// any scene code: the expected value of the vertex closure test.
double cone_fraction(std::vector<Vector_3> normals) {
  const Vector_3 n = normals[0];
  // Drop repeated half-spaces; opposite ones leave a plane (measure zero)
  std::vector<Vector_3> g;
  for (const Vector_3& v : normals) {
    bool seen = false;
    for (const Vector_3& w : g) {
      if (!cross(v, w).is_zero()) continue;
      if (sgn(dot(v, w)) < 0) return 0;
      seen = true;
    }
    if (!seen) g.push_back(v);
  }
  if (g.size() == 1) return 1;
  auto inside = [&](const Vector_3& d) {
    for (const Vector_3& w : g)
      if (sgn(dot(d, w)) < 0) return false;
    return true;
  };
  auto dbl = [](const Vector_3& v) { return std::array<double, 3>{to_real(v.x), to_real(v.y), to_real(v.z)}; };
  auto unit = [](std::array<double, 3> v) {
    double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return std::array<double, 3>{v[0] / l, v[1] / l, v[2] / l};
  };
  auto cr = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto dt = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  // Rank of the normals: 2 means a wedge around the line L they are all perpendicular to
  Vector_3 L = cross(g[0], g[1]);
  bool wedge = true;
  for (const Vector_3& w : g) wedge = wedge && sgn(dot(w, L)) == 0;
  std::vector<std::array<double, 3>> loop;
  std::array<double, 3> inner{};
  if (wedge) {
    // The sector in the plane normal to L: its two boundary rays, each perpendicular to one g
    std::vector<Vector_3> rays;
    for (const Vector_3& w : g)
      for (const Vector_3& r : {cross(L, w), cross(w, L)})
        if (inside(r)) rays.push_back(r);
    std::vector<Vector_3> distinct;
    for (const Vector_3& r : rays) {
      bool dup = false;
      for (const Vector_3& q : distinct) dup = dup || (cross(r, q).is_zero() && sgn(dot(r, q)) > 0);
      if (!dup) distinct.push_back(r);
    }
    if (distinct.size() != 2) return 0; // a single ray: measure zero
    std::array<double, 3> u1 = unit(dbl(distinct[0])), u2 = unit(dbl(distinct[1]));
    loop = {unit(dbl(L)), u1, unit(dbl(-L)), u2};
    inner = unit({u1[0] + u2[0], u1[1] + u2[1], u1[2] + u2[2]});
  } else {
    std::vector<Vector_3> rays;
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::size_t j = i + 1; j < g.size(); ++j)
        for (const Vector_3& r : {cross(g[i], g[j]), cross(g[j], g[i])})
          if (!r.is_zero() && inside(r)) {
            bool dup = false;
            for (const Vector_3& q : rays) dup = dup || (cross(r, q).is_zero() && sgn(dot(r, q)) > 0);
            if (!dup) rays.push_back(r);
          }
    if (rays.size() < 3) return 0;
    std::array<double, 3> c{0, 0, 0};
    for (const Vector_3& r : rays) {
      std::array<double, 3> u = unit(dbl(r));
      for (std::size_t k = 0; k < 3; ++k) c[k] += u[k];
    }
    inner = unit(c);
    std::array<double, 3> e1 =
        unit(cr(inner, std::abs(inner[0]) < 0.9 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0}));
    std::array<double, 3> e2 = cr(inner, e1);
    std::vector<std::pair<double, std::array<double, 3>>> order;
    for (const Vector_3& r : rays) {
      std::array<double, 3> u = unit(dbl(r));
      order.emplace_back(std::atan2(dt(u, e2), dt(u, e1)), u);
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& o : order) loop.push_back(o.second);
  }
  // The contour formula; the loop's sense is the one that makes it positive about the interior
  std::array<double, 3> nn = unit(dbl(n));
  double sum = 0, sense = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const std::array<double, 3>&a = loop[i], &b = loop[(i + 1) % loop.size()];
    std::array<double, 3> x = cr(a, b);
    double len = std::sqrt(dt(x, x)), gamma = std::atan2(len, dt(a, b));
    sum += gamma * dt(nn, x) / len;
    sense += gamma * dt(inner, x) / len;
  }
  return (sense > 0 ? sum : -sum) / (2 * 3.14159265358979323846);
}

} // namespace
namespace {

/// p lies on the closed polygon (in its plane, inside or on its boundary). Exact.
bool on_polygon(const Scene& s, const Polygon& poly, const Point_3& p) {
  const Point_3& o = s.vertices[static_cast<std::size_t>(poly.vertices[0])];
  if (sgn(dot(poly.normal, p - o)) != 0) return false;
  int axis = dominant_axis(poly.normal);
  std::vector<Point_2> ring;
  for (int v : poly.vertices) ring.push_back(project(s.vertices[static_cast<std::size_t>(v)], axis, false));
  return bounded_side(ring, project(p, axis, false)) != BoundedSide::outside;
}

/// Polygon a lies in the plane of polygon b and inside it (b convex). Exact.
bool lies_on(const Scene& s, const Polygon& a, const Polygon& b) {
  if (!cross(a.normal, b.normal).is_zero()) return false;
  int axis = dominant_axis(b.normal);
  std::vector<Point_2> ring;
  for (int v : b.vertices) ring.push_back(project(s.vertices[static_cast<std::size_t>(v)], axis, false));
  Sign turn = Sign::zero;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    Sign t = orientation(ring[i], ring[(i + 1) % ring.size()], ring[(i + 2) % ring.size()]);
    if (t == Sign::zero) continue;
    if (turn != Sign::zero && t != turn) return false; // not convex
    turn = t;
  }
  for (int v : a.vertices)
    if (!on_polygon(s, b, s.vertices[static_cast<std::size_t>(v)])) return false;
  return true;
}


} // namespace

TEST_CASE("the cone oracle: hemisphere, octant, wedge", "[skeleton][view]") {
  Vector_3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  CHECK(cone_fraction({z}) == 1);
  CHECK(cone_fraction({z, x, y}) == Approx(0.25).margin(1e-15));
  CHECK(cone_fraction({z, x}) == Approx(0.5).margin(1e-15));
  CHECK(cone_fraction({z, -z}) == 0);
  CHECK(cone_fraction({x, z, y}) == Approx(0.25).margin(1e-15));
  // {z >= 0, z >= x}: the wedge between the floor and a 45-degree plane; with the normal z its
  // projected solid angle is (1 + cos 45°) / 2 of the hemisphere's... by the lune formula (1 + n·g)/2
  // for one extra half-space g (unit): n = z, g = (-1, 0, 1)/√2 gives (1 + 1/√2) / 2.
  CHECK(cone_fraction({z, Vector_3{-1, 0, 1}}) == Approx((1 + 1 / std::sqrt(2.0)) / 2).epsilon(1e-14));
}

// Completeness: at every vertex of closed scenes, with each side of each face at it, the
// skeleton views of all polygons (each turned to face the vertex) sum to the share of the
// hemisphere that does not leave the enclosure through the vertex itself: the cone bounded by the
// receiver's plane and the planes of the enclosure's faces through the vertex. A missing or extra
// arc changes the sum at once. A polygon lying on another one (a light flush with the ceiling, a
// box's bottom on the floor) is left out of the sum: coplanar polygons do not block each other (the
// exact viewer's rule too), so it is already counted as part of the one it lies on.
TEST_CASE("completeness: at every vertex of closed scenes the skeleton views sum to the free cone",
          "[skeleton][view][closure]") {
  struct Closed {
    const char* file;
    std::vector<std::string> enclosure; ///< objects bounding the closed space
  };
  const std::vector<Closed> scenes = {
      {"scenes/furnace_box.obj", {"walls", "ceiling"}},
      {"scenes/furnished_room.obj", {"room"}},
      {"degenerate_scenes/box_in_box.obj", {"outer"}},
      {"degenerate_scenes/box_in_box_resting.obj", {"outer"}},
      {"degenerate_scenes/light_flush_ceiling.obj", {"room"}},
      {"degenerate_scenes/light_in_ceiling_hole.obj", {"room", "light"}},
  };
  int checked = 0;
  for (const Closed& c : scenes) {
    INFO(c.file);
    LoadResult loaded = load_obj_file(source_path(c.file));
    REQUIRE(loaded.scene);
    const Scene& scene = *loaded.scene;
    std::vector<int> enclosure;
    Point_3 centre{0, 0, 0};
    int count = 0;
    for (std::size_t q = 0; q < scene.polygons.size(); ++q) {
      const std::string& name = scene.objects[static_cast<std::size_t>(scene.polygons[q].object)].name;
      if (std::find(c.enclosure.begin(), c.enclosure.end(), name) == c.enclosure.end()) continue;
      enclosure.push_back(static_cast<int>(q));
      for (int v : scene.polygons[q].vertices) {
        centre = centre + (scene.vertices[static_cast<std::size_t>(v)] - Point_3{0, 0, 0});
        ++count;
      }
    }
    REQUIRE(count > 0);
    Rational inv = Rational(1) / count;
    centre = Point_3{0, 0, 0} + inv * (centre - Point_3{0, 0, 0});
    std::vector<bool> overlaid(scene.polygons.size(), false);
    for (std::size_t a = 0; a < scene.polygons.size(); ++a)
      for (std::size_t b = 0; b < scene.polygons.size(); ++b)
        if (a != b && lies_on(scene, scene.polygons[a], scene.polygons[b])) overlaid[a] = true;
    std::size_t stride = sanitized_build ? 5 : 1;
    for (std::size_t v = 0; v < scene.vertices.size(); v += stride) {
      const Point_3& P = scene.vertices[v];
      // The enclosure's inward half-spaces at P
      std::vector<Vector_3> walls;
      for (int q : enclosure) {
        const Polygon& g = scene.polygons[static_cast<std::size_t>(q)];
        if (!on_polygon(scene, g, P)) continue;
        const Point_3& o = scene.vertices[static_cast<std::size_t>(g.vertices[0])];
        walls.push_back(sgn(dot(g.normal, centre - o)) > 0 ? g.normal : -g.normal);
      }
      Scene turned = facing(scene, P);
      Adjacency adjacency = Adjacency::build(turned);
      SkeletonScene skeleton(turned, adjacency);
      PointViewer viewer(skeleton);
      PointView view = viewer.view(P);
      std::vector<VisibleRegion> regions;
      for (std::size_t q = 0; q < turned.polygons.size(); ++q) regions.push_back(viewer.visible_region(view, static_cast<int>(q)));
      for (const Polygon& at : scene.polygons) {
        if (std::find(at.vertices.begin(), at.vertices.end(), static_cast<int>(v)) == at.vertices.end()) continue;
        for (int side : {1, -1}) {
          Vector_3 n = side > 0 ? at.normal : -at.normal;
          std::vector<Vector_3> constraints{n};
          constraints.insert(constraints.end(), walls.begin(), walls.end());
          double want = cone_fraction(constraints);
          double sum = 0;
          for (std::size_t q = 0; q < turned.polygons.size(); ++q) {
            if (overlaid[q]) continue;
            const Polygon& poly = turned.polygons[q];
            sum += contour_form_factor(turned.vertices[static_cast<std::size_t>(poly.vertices[0])], poly.normal,
                                       regions[q].point_loops(), P, n)
                       .value;
          }
          INFO("vertex " << to_string(P) << ", normal " << side << " x polygon " << at.number);
          CHECK(sum == Approx(want).margin(1e-12));
          ++checked;
        }
      }
    }
  }
  CHECK(checked > (sanitized_build ? 150 : 800));
}

TEST_CASE("skeleton views equal exact views from random lattice points", "[skeleton][view][prop]") {
  // Points on a lattice of the scene's box land often on polygon planes, edge lines and
  // shadow boundaries: the degenerate viewpoints.
  std::vector<std::unique_ptr<Setup>> scenes;
  for (const char* f : {"scenes/cornell_box.obj", "degenerate_scenes/crossing_quads.obj",
                        "degenerate_scenes/edge_on_plane.obj", "degenerate_scenes/parallel_slats_grid.obj",
                        "degenerate_scenes/coplanar_overlapping_quads.obj", "degenerate_scenes/t_junction.obj"})
    scenes.push_back(setup(source_path(f)));
  rc::prop("same region, same form factor", [&] {
    const Setup& s = *scenes[*rc::gen::inRange<std::size_t>(0, scenes.size())];
    Point_3 lo = s.scene.vertices[0], hi = lo;
    for (const Point_3& p : s.scene.vertices) {
      if (p.x < lo.x) lo.x = p.x;
      if (p.y < lo.y) lo.y = p.y;
      if (p.z < lo.z) lo.z = p.z;
      if (p.x > hi.x) hi.x = p.x;
      if (p.y > hi.y) hi.y = p.y;
      if (p.z > hi.z) hi.z = p.z;
    }
    auto coord = [](const Rational& a, const Rational& b, int k) {
      Rational t = Rational(k, 8);
      t.canonicalize();
      return Rational(a + t * (b - a));
    };
    const int i = *rc::gen::inRange(-1, 10), j = *rc::gen::inRange(-1, 10), k = *rc::gen::inRange(-1, 10);
    Point_3 P{coord(lo.x, hi.x, i), coord(lo.y, hi.y, j), coord(lo.z, hi.z, k)};
    PointView view = s.viewer->view(P);
    int seen = 0;
    for (std::size_t q = 0; q < s.scene.polygons.size(); ++q) {
      VisibleRegion want = s.exact->visible_region(static_cast<int>(q), P);
      VisibleRegion got = s.viewer->visible_region(view, static_cast<int>(q));
      RC_ASSERT(got.is_valid());
      RC_ASSERT(canonical_chain(want.point_loops()) == canonical_chain(got.point_loops()));
      seen += want.loops.empty() ? 0 : 1;
    }
    RC_TAG(seen == 0 ? "sees nothing" : "sees something");
  });
}

TEST_CASE("point views are invariant under exact motions", "[skeleton][view][prop]") {
  // Integer translations, signed axis permutations (90-degree rotations and mirrors) and scaling by
  // powers of two: the view of every polygon from the image of a vertex is the image of its view,
  // with the same number of arcs. (Not the Cornell box: its non-planar faces are split into
  // triangles along a diagonal that depends on the vertex order, which a mirror reverses.)
  struct Original {
    std::filesystem::path path;
    std::string text;
    std::unique_ptr<Setup> setup;
  };
  std::vector<Original> originals;
  for (const char* f : {"scenes/furnace_box.obj", "degenerate_scenes/edge_on_plane.obj",
                        "degenerate_scenes/crossing_quads.obj", "degenerate_scenes/box_in_box_resting.obj",
                        "degenerate_scenes/light_in_ceiling_hole.obj", "degenerate_scenes/aligned_vertices_four.obj"}) {
    Original o;
    o.path = source_path(f);
    o.text = slurp(o.path);
    o.setup = setup(o.path);
    originals.push_back(std::move(o));
  }
  rc::prop("same views, same arc counts", [&] {
    const Original& o = originals[*rc::gen::inRange<std::size_t>(0, originals.size())];
    ExactTransform t = *exact_transform();
    std::filesystem::path dir = o.path.parent_path();
    LoadResult moved_load = load_obj_text(transform_obj_text(o.text, t), o.path.string(),
                                          [&](const std::string& name) -> std::optional<std::string> {
                                            return slurp(dir / name);
                                          });
    RC_ASSERT(moved_load.scene.has_value());
    Scene moved = std::move(*moved_load.scene);
    Adjacency adjacency = Adjacency::build(moved);
    SkeletonScene skeleton(moved, adjacency);
    PointViewer viewer(skeleton);
    const Scene& scene = o.setup->scene;
    RC_ASSERT(moved.polygons.size() == scene.polygons.size());
    for (const Polygon& poly : scene.polygons) RC_ASSERT(poly.part == 0); // no split faces
    for (int k = 0; k < 3; ++k) {
      const Point_3& P = scene.vertices[*rc::gen::inRange<std::size_t>(0, scene.vertices.size())];
      PointView a = o.setup->viewer->view(P), b = viewer.view(t(P));
      for (std::size_t q = 0; q < scene.polygons.size(); ++q) {
        auto ia = a.arcs_of.find(static_cast<int>(q));
        auto ib = b.arcs_of.find(static_cast<int>(q));
        RC_ASSERT((ia == a.arcs_of.end()) == (ib == b.arcs_of.end()));
        if (ia != a.arcs_of.end()) RC_ASSERT(ia->second.size() == ib->second.size());
        std::vector<ChainSegment> image;
        for (const ChainSegment& c : canonical_chain(o.setup->viewer->visible_region(a, static_cast<int>(q)).point_loops()))
          image.push_back(t.is_mirror() ? ChainSegment{t(c.b), t(c.a)} : ChainSegment{t(c.a), t(c.b)});
        std::vector<ChainSegment> want = canonical_chain(image),
                                  got = canonical_chain(viewer.visible_region(b, static_cast<int>(q)).point_loops());
        if (want != got)
          RC_LOG() << o.path.filename().string() << " vertex " << to_string(P) << " polygon " << q << " mirror "
                   << t.is_mirror() << "\nimage of the view:\n"
                   << describe(want) << "view of the image:\n"
                   << describe(got);
        RC_ASSERT(want == got);
      }
    }
  });
}

TEST_CASE("inexact predicates: equal on small integers, broken on the degenerate corpus", "[skeleton][view]") {
  // With small integer coordinates every double product and sum here is exact, so deciding the
  // predicates in double changes nothing.
  const char* text = "mtllib std.mtl\no floor\nusemtl white\nv 0 0 0\nv 8 0 0\nv 8 0 8\nv 0 0 8\nf 1 4 3 2\n"
                     "o light\nusemtl light\nv 2 6 2\nv 6 6 2\nv 6 6 6\nv 2 6 6\nf 5 6 7 8\n"
                     "o blocker\nusemtl white\nv 1 3 3\nv 5 3 1\nv 4 3 7\nf 9 11 10\n";
  LoadResult loaded = load_obj_text(text, "small.obj", [](const std::string&) -> std::optional<std::string> {
    return "newmtl white\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0.5 0.5 0.5\nKe 1 1 1\n";
  });
  REQUIRE(loaded.scene);
  Scene scene = std::move(*loaded.scene);
  Adjacency adjacency = Adjacency::build(scene);
  SkeletonScene skeleton(scene, adjacency);
  PointViewer exact(skeleton), inexact(skeleton, Predicates::inexact);
  int nonempty = 0;
  for (int x = 0; x <= 8; x += 2)
    for (int z = 0; z <= 8; z += 2) {
      Point_3 P{x, 0, z};
      PointView a = exact.view(P), b = inexact.view(P);
      CHECK(check_point_view(inexact, b).empty());
      for (std::size_t q = 0; q < scene.polygons.size(); ++q) {
        std::vector<ChainSegment> ca = canonical_chain(exact.visible_region(a, static_cast<int>(q)).point_loops());
        CHECK(ca == canonical_chain(inexact.visible_region(b, static_cast<int>(q)).point_loops()));
        nonempty += ca.empty() ? 0 : 1;
      }
    }
  CHECK(nonempty > 20);
  // Decimal coordinates written to be degenerate: in double, points fall off the planes they lie in
  auto s = setup(source_path("degenerate_scenes/edge_on_plane.obj"));
  PointViewer loose(*s->skeleton, Predicates::inexact);
  VertexLinkCheck c = check_vertex_links(loose);
  CHECK_FALSE(c.violations.empty());
  CHECK(check_vertex_links(*s->viewer).violations.empty());
  // On threads: the same totals and the same violations in the same order
  for (unsigned threads : {2u, 4u}) {
    VertexLinkCheck t = check_vertex_links(loose, threads);
    CHECK(t.vertices == c.vertices);
    CHECK(t.arcs == c.arcs);
    CHECK(t.links == c.links);
    CHECK(t.violations == c.violations);
  }
}
