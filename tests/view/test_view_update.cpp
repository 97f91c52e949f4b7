// The solver's view updates (paper sec. 5.3): complete blocker lists of element pairs from the exact
// shaft, views of source elements (whole polygons and triangles of their subdivision) computed from
// a list alone, and the contour cached in double. Checked against independent methods: exact
// segment-triangle tests for completeness, the Boolean reference over the whole scene (BVH) for the
// views, the exact contour formula for the stored form factors, and exact additivity of areas.
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/scene/load.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/view/split_view.hpp"
#include "penumbra/view/view_batch.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/build_kind.hpp"
#include "support/run.hpp"
#include "support/scene_files.hpp"
#include "support/scene_text.hpp"
#include "view/limit_checks.hpp"
#include "view/sampling.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;
using namespace penumbra::view_checks;

namespace {

/// A random exact point of the convex polygon `pts`: dyadic barycentric weights on a fan triangle;
/// with `where` 1 on an edge, 2 at a vertex, else inside.
Point_3 random_point(const std::vector<Point_3>& pts, std::mt19937& rng, int where = 0) {
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  if (where == 2) return pts[pick(rng)];
  std::uniform_int_distribution<int> unit(1, 255);
  if (where == 1) {
    std::size_t i = pick(rng);
    Rational t(unit(rng), 256);
    t.canonicalize();
    return pts[i] + t * (pts[(i + 1) % pts.size()] - pts[i]);
  }
  std::size_t k = 1 + std::uniform_int_distribution<std::size_t>(0, pts.size() - 3)(rng);
  int a = unit(rng), b = unit(rng);
  if (a + b >= 256) {
    a = 256 - a;
    b = 256 - b;
  }
  Rational u(a, 256), v(b, 256);
  u.canonicalize();
  v.canonicalize();
  return pts[0] + u * (pts[k] - pts[0]) + v * (pts[k + 1] - pts[0]);
}

/// The triangles of a convex polygon's subdivision: its fan (less the flat triangles of aligned
/// vertices), each fan triangle cut in four at its edges' midpoints (counter-clockwise like the polygon).
std::vector<Element> subdivided(const Scene& s, int polygon) {
  std::vector<Point_3> pts = s.points_of(s.polygons[static_cast<std::size_t>(polygon)]);
  std::vector<Element> out;
  Rational half(1, 2);
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    const Point_3 &a = pts[0], &b = pts[k], &c = pts[k + 1];
    if (collinear(a, b, c)) continue;
    Point_3 ab = a + half * (b - a), bc = b + half * (c - b), ca = c + half * (a - c);
    for (std::vector<Point_3> t : {std::vector<Point_3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}})
      out.push_back(Element{polygon, std::move(t)});
  }
  return out;
}

/// A triangle element cut in four at its edges' midpoints, counter-clockwise like it.
std::vector<Element> quarters(const Element& t) {
  Rational half(1, 2);
  const Point_3 &a = t.points[0], &b = t.points[1], &c = t.points[2];
  Point_3 ab = a + half * (b - a), bc = b + half * (c - b), ca = c + half * (a - c);
  std::vector<Element> out;
  for (std::vector<Point_3> q : {std::vector<Point_3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}})
    out.push_back(Element{t.polygon, std::move(q)});
  return out;
}

/// Fan triangles of a convex polygon.
std::vector<std::array<Point_3, 3>> fan(const std::vector<Point_3>& pts) {
  std::vector<std::array<Point_3, 3>> out;
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) out.push_back({pts[0], pts[k], pts[k + 1]});
  return out;
}

std::vector<Scene> corpus_scenes() {
  std::vector<Scene> out;
  for (const auto& file : corpus_obj_files()) {
    LoadResult lr = load_scene_file(file);
    if (lr.scene) out.push_back(std::move(*lr.scene));
  }
  return out;
}

/// A random pair of distinct polygons: the source whole or one triangle of its subdivision, the
/// receiver whole; nullopt when the two draws coincide.
struct RandomLink {
  int src, rcv;
  Element source, receiver;
};

std::optional<RandomLink> random_link(const Scene& s, std::mt19937& rng, bool whole_source) {
  int np = static_cast<int>(s.polygons.size());
  int src = std::uniform_int_distribution<int>(0, np - 1)(rng), rcv = std::uniform_int_distribution<int>(0, np - 1)(rng);
  if (src == rcv) return std::nullopt;
  std::vector<Element> pieces = subdivided(s, src);
  Element source = whole_source ? Element::whole(s, src) : pieces[rng() % pieces.size()];
  return RandomLink{src, rcv, std::move(source), Element::whole(s, rcv)};
}

} // namespace

TEST_CASE("blocker lists are complete: no polygon outside a list crosses a sampled open segment",
          "[view][update][prop]") {
  std::mt19937 rng(5);
  int segments = 0, listed = 0, empty_lists = 0;
  for (const Scene& s : corpus_scenes()) {
    ShaftCuller shafts(s);
    int np = static_cast<int>(s.polygons.size());
    std::vector<std::vector<std::array<Point_3, 3>>> tris;
    for (const Polygon& p : s.polygons) tris.push_back(fan(s.points_of(p)));
    int pairs = sanitized_build ? 4 : 24;
    for (int k = 0; k < pairs; ++k) {
      int a = std::uniform_int_distribution<int>(0, np - 1)(rng),
          b = std::uniform_int_distribution<int>(0, np - 1)(rng);
      if (a == b) continue;
      // Whole polygons, or a triangle of each one's subdivision
      std::vector<Element> as = subdivided(s, a), bs = subdivided(s, b);
      Element ea = k % 2 ? Element::whole(s, a) : as[rng() % as.size()];
      Element eb = k % 3 ? Element::whole(s, b) : bs[rng() % bs.size()];
      std::vector<int> list = shafts.blocker_list(ea, eb);
      listed += static_cast<int>(list.size());
      empty_lists += list.empty();
      for (int t = 0; t < 12; ++t) {
        Point_3 x = random_point(ea.points, rng, t % 4 == 3 ? 1 : 0),
                y = random_point(eb.points, rng, t % 5 == 4 ? 2 : 0);
        ++segments;
        for (int c = 0; c < np; ++c) {
          if (std::binary_search(list.begin(), list.end(), c)) continue;
          for (const auto& tri : tris[static_cast<std::size_t>(c)]) {
            std::optional<bool> hit = segment_hits_triangle(x, y, tri);
            INFO("polygons " << a << " -> " << b << ", unlisted " << c << ", x " << to_string(x) << ", y "
                             << to_string(y));
            CHECK(hit != std::optional<bool>(true));
          }
        }
      }
    }
  }
  CHECK(segments > 500);
  CHECK(listed > 0);
  CHECK(empty_lists > 0);
}

TEST_CASE("blocker lists leave out polygons that touch the shaft at its ends only", "[view][update][degenerate]") {
  // The Cornell box: the light is flush in the ceiling, the walls meet the floor at its edges
  Scene s = load_scene(source_path("scenes/cornell_box.obj"));
  ShaftCuller shafts(s);
  int light = s.emitters().at(0);
  const Point_3& on_light =
      s.vertices[static_cast<std::size_t>(s.polygons[static_cast<std::size_t>(light)].vertices[0])];
  auto in_light_plane = [&](int c) {
    for (const Point_3& v : s.points_of(s.polygons[static_cast<std::size_t>(c)]))
      if (sgn(dot(s.polygons[static_cast<std::size_t>(light)].normal, v - on_light)) != 0) return false;
    return true;
  };
  std::size_t blocks = 0;
  for (std::size_t i = 0; i < s.polygons.size(); ++i) {
    std::vector<int> list = shafts.blocker_list(Element::whole(s, light), Element::whole(s, static_cast<int>(i)));
    for (int c : list) {
      INFO("receiver " << i << " lists " << c);
      CHECK_FALSE(in_light_plane(c)); // the ceiling around the flush light
      // the floor's list: the blocks only (the walls meet it at its edges, outside the shaft)
      const std::string& object =
          s.objects[static_cast<std::size_t>(s.polygons[static_cast<std::size_t>(c)].object)].name;
      if (i == 0) CHECK(object.find("block") != std::string::npos);
      if (i == 0) ++blocks;
    }
  }
  CHECK(blocks >= 4); // the blocks' tops and some of their sides
  // A point under the light, above the blocks: the empty list (the ceiling is coplanar with it)
  Element p = Element::point({Rational(278), Rational(500), Rational(279)});
  std::vector<int> list = shafts.blocker_list(Element::whole(s, light), p);
  CHECK(list.empty());
}

TEST_CASE("views from complete blocker lists equal the Boolean reference over the whole scene",
          "[view][update][prop]") {
  std::mt19937 rng(11);
  int compared = 0, occluded = 0, elements = 0;
  for (const Scene& s : corpus_scenes()) {
    ExactViewer viewer(s);
    ShaftCuller shafts(s);
    int links = sanitized_build ? 3 : 16;
    for (int k = 0; k < links; ++k) {
      std::optional<RandomLink> link = random_link(s, rng, k % 2 == 1);
      if (!link) continue;
      const auto& [src, rcv, source, receiver] = *link;
      elements += k % 2 == 0;
      std::vector<int> list = shafts.blocker_list(source, receiver);
      for (int t = 0; t < 6; ++t) {
        Point_3 p = random_point(receiver.points, rng, t % 3);
        VisibleRegion fast = viewer.visible_region(source, p, list), ref = viewer.visible_region(source, p);
        INFO("source " << src << " receiver " << rcv << " at " << to_string(p) << "\nupdate:\n"
                       << describe(fast) << "reference:\n"
                       << describe(ref));
        CHECK(fast.is_valid(&std::cerr));
        CHECK(same_region(fast, ref));
        ++compared;
        occluded += !ref.unoccluded;
      }
    }
  }
  CHECK(compared > 300);
  CHECK(occluded > 20);
  CHECK(elements > 50);
}

TEST_CASE("blockers projected whole give the regions of blockers clipped to the pyramid first, tags included",
          "[view][update][prop][degenerate]") {
  // The default construction projects a blocker between the viewpoint's parallel plane and the
  // source's plane whole; the clip-first construction (paper sec. 4.2.1) is the check. Points on
  // the receivers' edges and vertices make the coincidences (a blocker vertex on a sight line
  // through a source vertex, a blocker resting on the receiver) common.
  std::mt19937 rng(13);
  int compared = 0, occluded = 0, limits = 0;
  for (const Scene& s : corpus_scenes()) {
    ExactViewer viewer(s), clip_first(s, ViewConstruction::clip_then_project);
    ShaftCuller shafts(s);
    for (int k = 0; k < (sanitized_build ? 3 : 16); ++k) {
      std::optional<RandomLink> link = random_link(s, rng, k % 2 == 1);
      if (!link) continue;
      const auto& [src, rcv, source, receiver] = *link;
      std::vector<int> list = shafts.blocker_list(source, receiver);
      for (int t = 0; t < 6; ++t) {
        Point_3 p = random_point(receiver.points, rng, t % 3);
        VisibleRegion a = viewer.visible_region(source, p), b = clip_first.visible_region(source, p);
        INFO("source " << src << " receiver " << rcv << " at " << to_string(p) << "\nprojected whole:\n"
                       << describe(a) << "clipped first:\n"
                       << describe(b));
        CHECK(same_region(a, b));
        CHECK(vertex_generators(a) == vertex_generators(b));
        ++compared;
        occluded += !b.unoccluded;
        // The one-sided limit into the receiver, from its points on edges and vertices
        if (t % 3 == 0) continue;
        Vector_3 u = limit_checks::centroid(receiver.points) - p;
        if (u.is_zero()) continue;
        LimitRegion la = viewer.limit_region(source, p, u, list), lb = clip_first.limit_region(source, p, u, list);
        CHECK(same_region(la.region, lb.region));
        CHECK(vertex_generators(la.region) == vertex_generators(lb.region));
        CHECK(la.tags == lb.tags);
        ++limits;
      }
    }
  }
  CHECK(compared > 300);
  CHECK(occluded > 20);
  CHECK(limits > 100);
}

TEST_CASE("views of many points on 1, 2 and 4 threads: each the view computed alone, in query order",
          "[view][update][threads]") {
  std::mt19937 rng(23);
  std::size_t compared = 0, with_lists = 0, occluded = 0;
  for (const Scene& s : corpus_scenes()) {
    ExactViewer viewer(s);
    ShaftCuller shafts(s);
    const int np = static_cast<int>(s.polygons.size());
    std::vector<ViewQuery> queries;
    const int links = sanitized_build ? 2 : 6;
    for (int k = 0; k < links; ++k) {
      const int src = std::uniform_int_distribution<int>(0, np - 1)(rng),
                rcv = std::uniform_int_distribution<int>(0, np - 1)(rng);
      if (src == rcv) continue;
      std::vector<Element> pieces = subdivided(s, src);
      Element source = k % 2 ? Element::whole(s, src) : pieces[rng() % pieces.size()];
      Element receiver = Element::whole(s, rcv);
      std::vector<int> list = shafts.blocker_list(source, receiver);
      for (int t = 0; t < 6; ++t)
        queries.push_back(ViewQuery{source, random_point(receiver.points, rng, t % 3),
                                    t % 2 ? std::optional<std::vector<int>>(list) : std::nullopt});
    }
    std::vector<VisibleRegion> alone;
    for (const ViewQuery& q : queries)
      alone.push_back(q.blockers ? viewer.visible_region(q.source, q.p, *q.blockers)
                                 : viewer.visible_region(q.source, q.p));
    for (unsigned threads : {1u, 2u, 4u}) {
      const std::vector<VisibleRegion> batch = visible_regions(viewer, queries, threads);
      REQUIRE(batch.size() == queries.size());
      for (std::size_t i = 0; i < queries.size(); ++i) {
        INFO(threads << " threads, query " << i << " at " << to_string(queries[i].p));
        CHECK(same_region(batch[i], alone[i]));
        CHECK(to_string(batch[i].viewpoint) == to_string(queries[i].p));
      }
    }
    compared += queries.size();
    for (std::size_t i = 0; i < queries.size(); ++i) {
      with_lists += queries[i].blockers.has_value();
      occluded += !alone[i].unoccluded;
    }
  }
  CHECK(compared > 200);
  CHECK(with_lists > 100);
  CHECK(occluded > 20);
}

TEST_CASE("element views add up: the subdivision's views cover the polygon's view exactly", "[view][update]") {
  Scene s = load_scene(source_path("scenes/cornell_box.obj"));
  ExactViewer viewer(s);
  ShaftCuller shafts(s);
  std::mt19937 rng(3);
  int sources[] = {s.emitters().at(0), 2, 5}; // the light, and two walls or blocks' faces
  int checked = 0;
  for (int src : sources) {
    for (int t = 0; t < (sanitized_build ? 3 : 12); ++t) {
      int rcv = std::uniform_int_distribution<int>(0, static_cast<int>(s.polygons.size()) - 1)(rng);
      if (rcv == src) continue;
      Element receiver = Element::whole(s, rcv);
      Point_3 p = random_point(receiver.points, rng);
      VisibleRegion whole = viewer.visible_region(src, p);
      Vector_3 sum{0, 0, 0};
      for (const Element& e : subdivided(s, src)) {
        VisibleRegion piece = viewer.visible_region(e, p, shafts.blocker_list(e, receiver));
        sum = sum + piece.vector_area_2x();
      }
      INFO("source " << src << " receiver " << rcv << " at " << to_string(p));
      CHECK(sum == whole.vector_area_2x());
      ++checked;
    }
  }
  CHECK(checked > (sanitized_build ? 5 : 20)); // fewer points under the sanitizers
}

TEST_CASE("the update method: any receiver polygon holding the point gives the same view and form factor",
          "[view][update][formfactor]") {
  std::mt19937 rng(17);
  int shared = 0, compared = 0;
  for (const Scene& s : corpus_scenes()) {
    FormFactorQueries q(s);
    for (int e : s.emitters()) {
      int number = s.polygons[static_cast<std::size_t>(e)].number;
      for (std::size_t r = 0; r < s.polygons.size(); r += (sanitized_build ? 5 : 1)) {
        std::vector<Point_3> pts = s.points_of(s.polygons[r]);
        Point_3 p = random_point(pts, rng, static_cast<int>(r % 3));
        std::vector<int> holders = q.polygons_containing(p);
        REQUIRE(std::find(holders.begin(), holders.end(), static_cast<int>(r)) != holders.end());
        std::vector<UpdatedView> first = q.updated_regions(number, p, holders[0]);
        std::vector<VisibleRegion> ref = q.regions(number, p);
        for (std::size_t h = 0; h < holders.size(); ++h) {
          std::vector<UpdatedView> other = h ? q.updated_regions(number, p, holders[h]) : first;
          std::vector<UpdatedView> alone = q.updated_regions(number, p, -1);
          for (std::size_t k = 0; k < ref.size(); ++k) {
            INFO("emitter " << e << " at " << to_string(p) << " holder " << holders[h]);
            CHECK(same_region(other[k].region, ref[k]));
            CHECK(same_region(alone[k].region, ref[k]));
          }
        }
        shared += holders.size() > 1;
        // The form factor: the stored contour against the exact contour formula
        ReceiverPoint at{p, s.polygons[r].normal};
        PointFormFactor upd = q.evaluate(number, at, *FormFactorMethod::parse("update"));
        PointFormFactor exact = q.evaluate(number, at, *FormFactorMethod::parse("exact"));
        INFO("emitter " << e << " receiver " << r << " at " << to_string(p));
        CHECK(std::abs(upd.value.value - exact.value.value) <= 1e-12);
        CHECK(upd.value.position == exact.value.position);
        CHECK(upd.value.tags == exact.value.tags);
        CHECK(upd.value.clipped == exact.value.clipped);
        ++compared;
      }
    }
  }
  CHECK(compared > (sanitized_build ? 40 : 200)); // every fifth receiver under the sanitizers
  CHECK(shared > (sanitized_build ? 2 : 10));
}

TEST_CASE("stored contours agree with the exact contour formula, clipped or not", "[formfactor][update]") {
  // A unit square source at z = 2 facing down; receivers below it, tilted so that their tangent
  // planes cut the source (clipped) or not; and the double fan formula of hsa91 on the same input
  std::mt19937 rng(23);
  std::vector<Point_3> square{{0, 0, 2}, {0, 1, 2}, {1, 1, 2}, {1, 0, 2}};
  Vector_3 down{0, 0, -1};
  int clipped = 0;
  for (int k = 0; k < 400; ++k) {
    auto coord = [&](int lo, int hi) {
      Rational q(std::uniform_int_distribution<int>(lo, hi)(rng), 16);
      q.canonicalize();
      return q;
    };
    Point_3 p{coord(-32, 48), coord(-32, 48), coord(-16, 28)};
    Vector_3 n{coord(-16, 16), coord(-16, 16), coord(-4, 16)};
    if (n.is_zero()) continue;
    ContourResult<Real> exact = contour_form_factor(square[0], down, std::span(&square, 1), p, n);
    std::vector<Vec3> r;
    for (const Point_3& v : square) r.push_back({to_real(v.x - p.x), to_real(v.y - p.y), to_real(v.z - p.z)});
    bool in_front = sgn(dot(down, p - square[0])) > 0;
    StoredContour stored({r}, in_front);
    Vec3 nd{to_real(n.x), to_real(n.y), to_real(n.z)};
    INFO("p " << to_string(p) << " n " << to_real(n.x) << ',' << to_real(n.y) << ',' << to_real(n.z));
    CHECK(std::abs(stored.form_factor(nd) - exact.value) <= 1e-13);
    std::vector<Vec3> sq;
    for (const Point_3& v : square) sq.push_back({to_real(v.x), to_real(v.y), to_real(v.z)});
    double len = std::sqrt(nd[0] * nd[0] + nd[1] * nd[1] + nd[2] * nd[2]);
    Vec3 unit{nd[0] / len, nd[1] / len, nd[2] / len};
    CHECK(std::abs(contour_form_factor_real(sq, {0, 0, -1}, {to_real(p.x), to_real(p.y), to_real(p.z)}, unit) -
                   exact.value) <= 1e-12);
    clipped += exact.clipped;
  }
  CHECK(clipped > 40);
}

TEST_CASE("penumbra ff --method update: the exact method's value and the blocker list's length", "[cli][update]") {
  const std::string scene = source_path("scenes/cornell_box.obj");
  // The split red wall (number 5, two parts) seen from the floor past the short block
  RunResult upd = run_cli("ff " + shell_quote(scene) + " --source 5 --at 100,0,100 --normal 0,1,0 --method update");
  RunResult exact = run_cli("ff " + shell_quote(scene) + " --source 5 --at 100,0,100 --normal 0,1,0");
  REQUIRE(upd.status == 0);
  REQUIRE(exact.status == 0);
  auto ju = nlohmann::json::parse(upd.out), je = nlohmann::json::parse(exact.out);
  CHECK(ju["method"] == "update");
  CHECK(ju.contains("blocker_list"));
  CHECK(std::abs(ju["ff"].get<double>() - je["ff"].get<double>()) <= 1e-12);
  CHECK(ju["blockers"] == je["blockers"]);
  RunResult bad = run_cli("ff " + shell_quote(scene) +
                          " --source 5 --at 100,0,100 --normal 0,1,0 --method update --precision mpfr:128");
  CHECK(bad.status == 2);
}

TEST_CASE("source refinement: a view split among the source's children is each child's own view",
          "[view][update][split]") {
  // Paper sec. 5.3, Fig. 17: the children's views are the parent's clipped to them, with no new
  // visibility; the exact viewer computing each child's view from scratch is the reference.
  std::mt19937 rng(29);
  int compared = 0, occluded = 0, same_shape = 0, bridges = 0;
  for (const Scene& s : corpus_scenes()) {
    ExactViewer viewer(s);
    for (int src : s.emitters()) {
      const std::vector<Element> children = subdivided(s, src);
      if (children.empty()) continue;
      for (std::size_t r = 0; r < s.polygons.size(); r += (sanitized_build ? 5 : 1)) {
        if (static_cast<int>(r) == src) continue;
        std::vector<Point_3> pts = s.points_of(s.polygons[r]);
        Point_3 p = random_point(pts, rng, static_cast<int>(r % 3));
        for (const auto& [parent, parts] :
             {std::pair{Element::whole(s, src), children}, std::pair{children.front(), quarters(children.front())}}) {
          VisibleRegion whole = viewer.visible_region(parent, p);
          std::vector<VisibleRegion> pieces = split_view(s, whole, parts);
          REQUIRE(pieces.size() == parts.size());
          Vector_3 sum{0, 0, 0};
          for (std::size_t k = 0; k < parts.size(); ++k) {
            VisibleRegion direct = viewer.visible_region(parts[k], p);
            INFO("source " << src << " part " << k << " from " << to_string(p) << "\nsplit:\n"
                           << describe(pieces[k]) << "direct:\n"
                           << describe(direct));
            std::ostringstream why;
            CHECK(pieces[k].is_valid(&why));
            CHECK(pieces[k].vector_area_2x() == direct.vector_area_2x());
            const Vector_3& n = s.polygons[r].normal;
            const Point_3& on_source = parent.points.front();
            const Vector_3& sn = s.polygons[static_cast<std::size_t>(src)].normal;
            double a = contour_form_factor(Region3{on_source, sn, pieces[k].point_loops()}, p, n).value,
                   b = contour_form_factor(Region3{on_source, sn, direct.point_loops()}, p, n).value;
            CHECK(std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)));
            // The same vertices and kinds, unless a degenerate vertex (a blocker's vertex exactly on
            // a child's side) is kept on the straight side by one and dropped or doubled by the other
            bool same = canonical(pieces[k]) == canonical(direct);
            same_shape += same;
            bridges += pieces[k].loops.size() != direct.loops.size();
            if (!same)
              CHECK((pieces[k].kind_counts()[static_cast<std::size_t>(RegionVertexKind::degenerate)] > 0 ||
                     direct.kind_counts()[static_cast<std::size_t>(RegionVertexKind::degenerate)] > 0));
            sum = sum + pieces[k].vector_area_2x();
            ++compared;
            occluded += !direct.unoccluded;
          }
          CHECK(sum == whole.vector_area_2x());
        }
      }
    }
  }
  INFO(compared << " child views, " << occluded << " occluded, " << same_shape << " with the same vertices and kinds, "
                << bridges << " with another loop count");
  CHECK(compared > (sanitized_build ? 50 : 500));
  CHECK(occluded > 10);
  CHECK(same_shape * 10 > compared * 9);
  CHECK(bridges == 0); // the parts the clip joins along a child's side are split again
}
