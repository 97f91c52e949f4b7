// Visibility events on a receiver (skeleton/events.hpp, paper sec. 6.2-6.3): against the shadow
// of a triangle between parallel planes (Minkowski sum and difference, closed form), and on the
// corpus against the exact Boolean viewer (tests/skeleton/event_checks.hpp).
#include "event_checks.hpp"

#include "penumbra/scene/load.hpp"
#include "support/build_kind.hpp"
#include "support/scene_files.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>

#include <iomanip>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

namespace penumbra {
namespace {

using event_checks::EventSetup;

Point_2 xy(const Point_3& p) { return {p.x, p.y}; }

/// Whether segment [a, b] lies on segment [p, q]; if so its parameters along p -> q.
std::optional<std::pair<Rational, Rational>> on_edge(const Point_2& p, const Point_2& q, const Point_2& a,
                                                     const Point_2& b) {
  if (orientation(p, q, a) != Sign::zero || orientation(p, q, b) != Sign::zero) return std::nullopt;
  Rational dx = q.x - p.x, dy = q.y - p.y, l2 = dx * dx + dy * dy;
  Rational s = ((a.x - p.x) * dx + (a.y - p.y) * dy) / l2, t = ((b.x - p.x) * dx + (b.y - p.y) * dy) / l2;
  if (s > t) std::swap(s, t);
  if (s < 0 || t > 1) return std::nullopt;
  return std::make_pair(s, t);
}

/// The events of `kind` lie on the boundary of the convex polygon `ring` (counter-clockwise) and
/// cover it exactly.
void require_boundary(const std::vector<Point_2>& ring, const ReceiverEvents& ev, EventKind kind) {
  std::vector<std::vector<std::pair<Rational, Rational>>> cover(ring.size());
  int count = 0;
  for (const ReceiverEvent& e : ev.events) {
    if (e.kind != kind) continue;
    ++count;
    REQUIRE(e.shape == EventShape::segment);
    bool placed = false;
    for (std::size_t k = 0; k < ring.size() && !placed; ++k)
      if (auto st = on_edge(ring[k], ring[(k + 1) % ring.size()], xy(e.ends[0].rational), xy(e.ends[1].rational))) {
        cover[k].push_back(*st);
        placed = true;
      }
    INFO(to_string(kind) << " event " << to_string(e.support) << " from " << e.ends[0].rational << " to "
                         << e.ends[1].rational);
    CHECK(placed);
  }
  CHECK(count >= static_cast<int>(ring.size()));
  for (std::size_t k = 0; k < ring.size(); ++k) {
    std::sort(cover[k].begin(), cover[k].end());
    Rational reached = 0;
    for (const auto& [s, t] : cover[k]) {
      CHECK(s <= reached); // no gap
      reached = std::max(reached, t);
    }
    INFO("edge " << k << " of the expected boundary");
    CHECK(reached == 1);
  }
}

TEST_CASE("events: the shadow of a triangle between parallel planes is the Minkowski sum and difference",
          "[skeleton][events]") {
  // A light triangle L at z = 2 facing down, a blocker triangle B at z = 1, the floor at z = 0. From
  // light point l the blocker's shadow is 2B - l, so the penumbra's outer edge bounds
  // conv{2b - l} (the light boundary) and the umbra is the intersection of the 2B - l over L's
  // vertices (the umbra boundary). No edge of L is parallel to an edge of B.
  const std::array<Point_2, 3> light{{{0, 0}, {1, Rational(1, 5)}, {Rational(1, 4), 1}}};
  const std::array<Point_2, 3> blocker{{{-1, -1}, {2, Rational(-1, 2)}, {Rational(1, 2), 2}}};
  auto decimal = [](const Rational& x) { // the lattice here is in quarters and fifths: exact in decimals
    std::ostringstream s;
    s << std::setprecision(6) << to_real(x);
    REQUIRE(parse_decimal(s.str()).value == x);
    return s.str();
  };
  auto v = [&](const Point_2& p, int z) {
    return "v " + decimal(p.x) + " " + decimal(p.y) + " " + std::to_string(z) + "\n";
  };
  std::string obj =
      "mtllib std.mtl\no light\nusemtl light\n" + v(light[2], 2) + v(light[1], 2) + v(light[0], 2) +
      "f -3 -2 -1\no blocker\nusemtl white\n" + v(blocker[0], 1) + v(blocker[1], 1) + v(blocker[2], 1) +
      "f -3 -2 -1\no floor\nusemtl white\nv -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf -4 -3 -2 -1\n";
  Scene scene = test::load_ok(obj);
  EventSetup setup(scene);
  ReceiverEvents ev = setup.finder->between(0, 2, 1e-6 * polygon_diameter(scene, 2));
  REQUIRE(ev.facing);

  std::vector<Point_2> sums;
  for (const Point_2& b : blocker)
    for (const Point_2& l : light) sums.push_back({2 * b.x - l.x, 2 * b.y - l.y});
  std::vector<Point_2> hull = convex_hull(sums);
  REQUIRE(hull.size() == 6);
  if (signed_area_2x(hull) < 0) std::reverse(hull.begin(), hull.end());

  // The umbra: for each edge of 2B (counter-clockwise), the half-plane n.x >= c shifted by the light
  // vertex reaching furthest against it
  std::array<std::pair<Point_2, Point_2>, 3> lines; // a point and a direction per side
  for (std::size_t k = 0; k < 3; ++k) {
    Point_2 p{2 * blocker[k].x, 2 * blocker[k].y}, q{2 * blocker[(k + 1) % 3].x, 2 * blocker[(k + 1) % 3].y};
    Rational nx = p.y - q.y, ny = q.x - p.x; // inward normal of a counter-clockwise side
    Rational worst = nx * light[0].x + ny * light[0].y;
    Point_2 shift = light[0];
    for (const Point_2& l : light)
      if (nx * l.x + ny * l.y < worst) {
        worst = nx * l.x + ny * l.y;
        shift = l;
      }
    lines[k] = {{p.x - shift.x, p.y - shift.y}, {q.x - p.x, q.y - p.y}};
  }
  REQUIRE(signed_area_2x(std::vector<Point_2>{{-2, -2}, {4, -1}, {1, 4}}) > 0);
  std::vector<Point_2> umbra;
  for (std::size_t k = 0; k < 3; ++k) { // corner between side k-1 and side k
    const auto& [a, u] = lines[(k + 2) % 3];
    const auto& [b, w] = lines[k];
    Rational det = u.x * w.y - u.y * w.x, s = ((b.x - a.x) * w.y - (b.y - a.y) * w.x) / det;
    umbra.push_back({a.x + s * u.x, a.y + s * u.y});
  }
  REQUIRE(signed_area_2x(umbra) > 0);

  require_boundary(hull, ev, EventKind::light_boundary);
  require_boundary(umbra, ev, EventKind::umbra_boundary);
  for (const ReceiverEvent& e : ev.events) {
    INFO(to_string(e.support));
    CHECK(e.tags.empty()); // nothing degenerate here
    CHECK(e.shape == EventShape::segment);
    for (const EventEnd& end : e.ends) {
      CHECK(bounded_side(hull, xy(end.rational)) != BoundedSide::outside);
      CHECK(bounded_side(umbra, xy(end.rational)) != BoundedSide::inside);
    }
  }
  // The views on either side of each event and away from them agree with the exact viewer
  event_checks::SideResult sides = event_checks::check_sides(setup, ev);
  for (const std::string& f : sides.failures) FAIL_CHECK(f);
  CHECK(sides.checked == ev.events.size());
  event_checks::AwayResult away = event_checks::check_away(setup, ev, 200, 7);
  for (const std::string& f : away.failures) FAIL_CHECK(f);
  CHECK(away.checked > 100);
}

TEST_CASE("events: a triangle over two skew bars casts conic events with exact polylines", "[skeleton][events]") {
  // Two bars (thin triangles) with skew edges under a light: lines meeting a light edge and one
  // edge of each bar form reguli, whose traces on the floor are conics.
  std::string obj = "mtllib std.mtl\no light\nusemtl light\nv -1 -1 4\nv -1 1 4\nv 1 1 4\nv 1 -1 4\nf -4 -3 -2 -1\n"
                    "o bar1\nusemtl white\nv -3 -0.5 2\nv 3 0.25 2\nv 3 0.5 2.25\nf -3 -2 -1\n"
                    "o bar2\nusemtl white\nv -0.25 -3 1\nv 0.5 3 1.5\nv 0.75 3 1\nf -3 -2 -1\n"
                    "o floor\nusemtl white\nv -10 -10 0\nv 10 -10 0\nv 10 10 0\nv -10 10 0\nf -4 -3 -2 -1\n";
  Scene scene = test::load_ok(obj);
  EventSetup setup(scene);
  const double tolerance = 1e-6 * polygon_diameter(scene, 3);
  ReceiverEvents ev = setup.finder->between(0, 3, tolerance);
  int conics = 0;
  for (const ReceiverEvent& e : ev.events) {
    if (e.shape != EventShape::conic) continue;
    ++conics;
    CHECK(e.polyline.size() >= 2);
    CHECK(e.polyline.size() == e.polyline_parameters.size());
    CHECK(e.polyline_bound <= tolerance);
    CHECK(e.polyline.front() == e.ends[0].rational);
    CHECK(e.polyline.back() == e.ends[1].rational);
    for (const EventEnd& end : e.ends) {
      if (!end.rounded) {
        CHECK(lift(end.rational) == end.exact);
        continue;
      }
      double d =
          std::hypot(to_real(end.rational.x) - to_real(end.exact.x), to_real(end.rational.y) - to_real(end.exact.y),
                     to_real(end.rational.z) - to_real(end.exact.z));
      CHECK(d <= tolerance);
    }
  }
  CHECK(conics > 0);
  for (const std::string& f : event_checks::check_polylines(setup, ev)) FAIL_CHECK(f);
  event_checks::SideResult sides = event_checks::check_sides(setup, ev);
  for (const std::string& f : sides.failures) FAIL_CHECK(f);
  CHECK(sides.checked > 0);
  event_checks::AwayResult away = event_checks::check_away(setup, ev, 200, 11);
  for (const std::string& f : away.failures) FAIL_CHECK(f);
  CHECK(away.checked > 50);
}

TEST_CASE("events: on the corpus, views change across every event and nowhere else", "[skeleton][events]") {
  int scenes = 0;
  std::size_t events = 0, sides = 0, away = 0, unchanged = 0;
  // Under the sanitizers every fourth scene of at most 20 polygons (minutes otherwise)
  const std::vector<std::filesystem::path> files = test::corpus_obj_files();
  for (std::size_t i = 0; i < files.size(); i += test::sanitized_build ? 4 : 1) {
    const std::filesystem::path& file = files[i];
    LoadResult loaded = load_scene_file(file);
    if (!loaded.scene || loaded.scene->polygons.size() > (test::sanitized_build ? 20u : 70u)) continue;
    const Scene& scene = *loaded.scene;
    std::vector<int> sources = scene.emitters();
    if (sources.empty()) continue;
    INFO(file.filename().string());
    EventSetup setup(scene);
    ++scenes;
    for (int s : sources)
      for (int r = 0; r < static_cast<int>(scene.polygons.size()); ++r) {
        if (r == s) continue;
        INFO("source " << s << ", receiver " << r);
        ReceiverEvents ev = setup.finder->between(s, r, 1e-6 * polygon_diameter(scene, r));
        if (!ev.facing) continue;
        events += ev.events.size();
        for (const std::string& f : event_checks::check_polylines(setup, ev)) FAIL_CHECK(f);
        event_checks::SideResult side = event_checks::check_sides(setup, ev);
        for (const std::string& f : side.failures) FAIL_CHECK(f);
        sides += side.checked;
        unchanged += side.degenerate_unchanged;
        event_checks::AwayResult a =
            event_checks::check_away(setup, ev, test::sanitized_build ? 4 : 16, static_cast<unsigned>(s * 1000 + r));
        for (const std::string& f : a.failures) FAIL_CHECK(f);
        away += a.checked;
      }
  }
  INFO(scenes << " scenes, " << events << " events, " << sides << " side checks (" << unchanged
              << " degenerate with the same view on both sides), " << away << " pairs away");
  CHECK(unchanged * 10 < sides);
  CHECK(scenes >= (test::sanitized_build ? 5 : 20));
  CHECK(sides > (test::sanitized_build ? 20u : 100u));
  CHECK(away > (test::sanitized_build ? 20u : 100u));
}

} // namespace
} // namespace penumbra

namespace penumbra {
namespace {

/// An event as geometry alone: kind, shape and its two exact end points in order.
std::string curve_text(const ReceiverEvent& e) {
  std::ostringstream a, b;
  a << e.ends[0].exact;
  b << e.ends[1].exact;
  std::string x = a.str(), y = b.str();
  if (y < x) std::swap(x, y);
  std::string conic;
  for (const Rational& c : e.conic) conic += " " + to_string(c);
  return std::string(to_string(e.kind)) + " " + std::string(to_string(e.shape)) + conic + " " + x + " " + y;
}

TEST_CASE("events: the curves on a receiver do not depend on the order of the faces", "[skeleton][events]") {
  std::mt19937 rng(2026);
  int scenes = 0;
  std::size_t compared = 0;
  // Under the sanitizers every fourth scene of at most 20 polygons (minutes otherwise)
  const std::vector<std::filesystem::path> files = test::corpus_obj_files();
  for (std::size_t i = 0; i < files.size(); i += test::sanitized_build ? 4 : 1) {
    const std::filesystem::path& file = files[i];
    LoadResult loaded = load_scene_file(file);
    if (!loaded.scene || loaded.scene->polygons.size() > (test::sanitized_build ? 20u : 70u)) continue;
    const Scene& scene = *loaded.scene;
    if (scene.emitters().empty()) continue;
    const int n = static_cast<int>(scene.polygons.size());
    std::vector<int> order(static_cast<std::size_t>(n)); // polygon k of the shuffled scene is polygon order[k]
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> where(static_cast<std::size_t>(n));
    Scene shuffled = scene;
    for (int k = 0; k < n; ++k) {
      shuffled.polygons[static_cast<std::size_t>(k)] =
          scene.polygons[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
      shuffled.polygons[static_cast<std::size_t>(k)].number = k;
      shuffled.polygons[static_cast<std::size_t>(k)].part = 0;
      where[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = k;
    }
    EventSetup original(scene), moved(shuffled);
    ++scenes;
    INFO(file.filename().string());
    for (int s : scene.emitters())
      for (int r = 0; r < n; ++r) {
        if (r == s) continue;
        ReceiverEvents a = original.finder->between(s, r, 1e-6 * polygon_diameter(scene, r));
        ReceiverEvents b = moved.finder->between(where[static_cast<std::size_t>(s)], where[static_cast<std::size_t>(r)],
                                                 1e-6 * polygon_diameter(scene, r));
        std::multiset<std::string> x, y;
        for (const ReceiverEvent& e : a.events) x.insert(curve_text(e));
        for (const ReceiverEvent& e : b.events) y.insert(curve_text(e));
        INFO("source " << s << ", receiver " << r);
        CHECK(x == y);
        compared += x.size();
      }
  }
  INFO(scenes << " scenes, " << compared << " events compared");
  CHECK(scenes >= (test::sanitized_build ? 5 : 20));
  CHECK(compared > (test::sanitized_build ? 50u : 500u));
}

} // namespace
} // namespace penumbra

namespace penumbra {
namespace {

/// Whether the line p + t d meets the segment's line (coplanar, or through it).
bool meets_line(const StabbingLine& l, const Point_3& a, const Point_3& b) {
  return sgn(dot(cross(l.direction, b - a), a - l.point)) == 0;
}

TEST_CASE("events: the stabbing line at a point of an event meets all its generators", "[skeleton][events]") {
  // Paper sec. 5.3: a mesh vertex on an event records its line. Checked by incidence alone: the
  // line passes through the point, through every vertex generator, meets every edge generator's
  // line and lies in every plane generator.
  Scene scene = load_scene_file(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell_box.obj").scene.value();
  event_checks::EventSetup setup(scene);
  std::size_t checked = 0;
  for (int r : {0, 3, 4, 5, 8, 11}) {
    ReceiverEvents ev = setup.finder->between(1, r, 1e-6 * polygon_diameter(scene, r));
    for (const ReceiverEvent& e : ev.events)
      for (const Point_3& x : e.polyline) {
        if (e.crossing_polygon >= 0 || !e.coincident.empty()) continue; // merged: several lines
        std::optional<StabbingLine> l = stabbing_line(*setup.sk, setup.nodes, e, x);
        if (!l) continue;
        INFO(to_string(e.support) << " at " << to_string(x));
        CHECK(collinear(l->point, l->point + l->direction, x));
        for (const EventGenerator& g : e.generators) {
          if (g.kind == EventGenerator::Kind::vertex)
            CHECK(collinear(l->point, l->point + l->direction, setup.sk->point(g.index)));
          if (g.kind == EventGenerator::Kind::edge) {
            const SkeletonEdge& edge = setup.sk->edges()[static_cast<std::size_t>(g.index)];
            CHECK(meets_line(*l, setup.sk->point(edge.v0), setup.sk->point(edge.v1)));
          }
          if (g.kind == EventGenerator::Kind::plane) {
            const SkeletonFace& f = setup.sk->faces()[static_cast<std::size_t>(g.index)];
            CHECK(sgn(dot(f.normal, l->direction)) == 0);
            CHECK(sgn(dot(f.normal, l->point - f.origin)) == 0);
          }
        }
        ++checked;
      }
  }
  CHECK(checked > 200);
}

} // namespace
} // namespace penumbra
