// Exact contact detection (paper sec. 7.1): touching boxes, coplanar overlaps, a box on a floor.
#include "penumbra/scene/check.hpp"
#include "penumbra/scene/contacts.hpp"

#include "support/generators.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <map>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

/// An axis-aligned box as OBJ text, faces outward; `bottom` false leaves the bottom face out.
std::string box(const std::string& name, const Point_3& lo, const Point_3& hi, bool bottom = true) {
  std::ostringstream os;
  os << "o " << name << "\nusemtl white\n";
  auto v = [&](bool x, bool y, bool z) {
    os << "v " << to_string(x ? hi.x : lo.x) << ' ' << to_string(y ? hi.y : lo.y) << ' ' << to_string(z ? hi.z : lo.z) << '\n';
  };
  // 8 corners, index = 1 + x + 2y + 4z relative to this block
  for (int k = 0; k < 8; ++k) v(k & 1, k & 2, k & 4);
  const char* faces[] = {"-8 -6 -5 -7" /*z lo*/, "-4 -3 -1 -2" /*z hi*/, "-8 -4 -2 -6" /*x lo*/,
                         "-7 -5 -1 -3" /*x hi*/, "-6 -2 -1 -5" /*y hi*/, "-8 -7 -3 -4" /*y lo*/};
  for (int f = 0; f < 6; ++f)
    if (bottom || f != 5) os << "f " << faces[f] << '\n';
  return os.str();
}

/// A floor quad in the plane y = 0 facing up.
std::string floor_quad(const Rational& lo, const Rational& hi) {
  std::string a = to_string(lo), b = to_string(hi);
  return "o floor\nusemtl white\nv " + a + " 0 " + a + "\nv " + a + " 0 " + b + "\nv " + b + " 0 " + b + "\nv " + b +
         " 0 " + a + "\nf -4 -3 -2 -1\n";
}

std::string with_light(const std::string& body) { return "mtllib std.mtl\n" + body + far_light(); }

/// Contacts as (number a, number b) -> kind, for comparisons that do not depend on indices.
std::multimap<std::pair<int, int>, std::string> summary(const Scene& s, const std::vector<Contact>& cs) {
  std::multimap<std::pair<int, int>, std::string> m;
  for (const Contact& c : cs)
    m.insert({{s.polygons[static_cast<std::size_t>(c.a)].number, s.polygons[static_cast<std::size_t>(c.b)].number},
              to_string(c.kind)});
  return m;
}

} // namespace

TEST_CASE("a closed box's faces are checked valid and outward", "[scene][contacts]") {
  Scene s = load_ok(with_light(box("b", {0, 0, 0}, {1, 1, 1})));
  // Each face's normal points away from the centre (1/2, 1/2, 1/2)
  for (const Polygon& p : s.polygons) {
    if (p.object != 0) continue;
    std::vector<Point_3> pts = s.points_of(p);
    CHECK(sgn(dot(p.normal, pts[0] - Point_3{Rational(1, 2), Rational(1, 2), Rational(1, 2)})) > 0);
  }
  CHECK(find_contacts(s).empty());
}

TEST_CASE("boxes stacked face to face overlap with opposite facing", "[scene][contacts]") {
  Scene s = load_ok(with_light(box("lower", {0, 0, 0}, {2, 1, 2}) + box("upper", {0, 1, 0}, {2, 3, 2})));
  std::vector<Contact> cs = find_contacts(s);
  // lower's top (face 4) against upper's bottom (face 6+5 = 11): the full 2 x 2 square
  const Contact* overlap = nullptr;
  for (const Contact& c : cs)
    if (c.kind == ContactKind::overlap) overlap = &c;
  REQUIRE(overlap != nullptr);
  CHECK(s.polygons[static_cast<std::size_t>(overlap->a)].number == 4);
  CHECK(s.polygons[static_cast<std::size_t>(overlap->b)].number == 11);
  CHECK(overlap->coplanar);
  CHECK_FALSE(overlap->same_facing);
  CHECK(overlap->overlap_area == Approx(4.0).epsilon(1e-15));
  // The side faces meet edge to edge: lower's 4 sides touch upper's 4 sides (same plane, shared
  // top/bottom edge) and each touches the other box's top or bottom along an edge.
  for (const Contact& c : cs) CHECK(c.kind != ContactKind::crossing);
}

TEST_CASE("coplanar overlapping quads", "[scene][contacts]") {
  Scene s = load_ok(with_light("o a\nusemtl white\nv 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nf 1 2 3 4\n"
                               "o b\nusemtl white\nv 1 1 0\nv 3 1 0\nv 3 3 0\nv 1 3 0\nf 5 6 7 8\n"));
  std::vector<Contact> cs = find_contacts(s);
  REQUIRE(cs.size() == 1);
  CHECK(cs[0].kind == ContactKind::overlap);
  CHECK(cs[0].same_facing);
  CHECK(cs[0].overlap_area == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("coplanar quads sharing an edge, a corner, or nothing", "[scene][contacts]") {
  std::string a = "o a\nusemtl white\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  SECTION("edge") {
    Scene s = load_ok(with_light(a + "o b\nusemtl white\nv 1 0.5 0\nv 2 0.5 0\nv 2 2 0\nv 1 2 0\nf 5 6 7 8\n"));
    std::vector<Contact> cs = find_contacts(s);
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].kind == ContactKind::segment);
    // The witness is the common part of the two edges, x = 1 for y in [1/2, 1], not a's whole edge
    REQUIRE(cs[0].locus.size() == 2);
    std::vector<Point_3> ends = cs[0].locus;
    std::sort(ends.begin(), ends.end(), [](const Point_3& p, const Point_3& q) { return p.y < q.y; });
    CHECK(ends[0] == Point_3{1, Rational(1, 2), 0});
    CHECK(ends[1] == Point_3{1, 1, 0});
  }
  SECTION("corner") {
    Scene s = load_ok(with_light(a + "o b\nusemtl white\nv 1 1 0\nv 2 1 0\nv 2 2 0\nv 1 2 0\nf 5 6 7 8\n"));
    std::vector<Contact> cs = find_contacts(s);
    REQUIRE(cs.size() == 1);
    CHECK(cs[0].kind == ContactKind::point);
  }
  SECTION("apart by 1e-9") {
    Scene s = load_ok(with_light(a + "o b\nusemtl white\nv 1.000000001 0 0\nv 2 0 0\nv 2 1 0\nv 1.000000001 1 0\nf 5 6 7 8\n"));
    CHECK(find_contacts(s).empty());
  }
}

TEST_CASE("a box without a bottom resting on a floor touches it along four segments", "[scene][contacts]") {
  Scene s = load_ok(with_light(floor_quad(-5, 5) + box("b", {0, 0, 0}, {1, 1, 1}, false)));
  std::vector<Contact> cs = find_contacts(s);
  REQUIRE(cs.size() == 4);
  for (const Contact& c : cs) {
    CHECK(c.kind == ContactKind::segment);
    CHECK(s.polygons[static_cast<std::size_t>(c.a)].number == 0); // the floor
    CHECK_FALSE(c.coplanar);
    REQUIRE(c.locus.size() == 2);
    CHECK(sgn(c.locus[0].y) == 0);
    CHECK(sgn(c.locus[1].y) == 0);
  }
}

TEST_CASE("a closed box resting on a floor: one overlap and four segments", "[scene][contacts]") {
  Scene s = load_ok(with_light(floor_quad(-5, 5) + box("b", {0, 0, 0}, {1, 1, 1})));
  std::vector<Contact> cs = find_contacts(s);
  REQUIRE(cs.size() == 5);
  int overlaps = 0, segments = 0;
  for (const Contact& c : cs) {
    overlaps += c.kind == ContactKind::overlap;
    segments += c.kind == ContactKind::segment;
  }
  CHECK(overlaps == 1);
  CHECK(segments == 4);
}

TEST_CASE("a tetrahedron standing on a vertex touches the floor at a point", "[scene][contacts]") {
  Scene s = load_ok(with_light(floor_quad(-5, 5) + "o t\nusemtl white\nv 0 0 0\nv 1 1 0\nv -1 1 1\nv -1 1 -1\n"
                                                   "f -4 -3 -2\nf -4 -2 -1\nf -4 -1 -3\nf -3 -1 -2\n"));
  std::vector<Contact> cs = find_contacts(s);
  REQUIRE(cs.size() == 3); // the three faces through the bottom vertex
  for (const Contact& c : cs) {
    CHECK(c.kind == ContactKind::point);
    REQUIRE(c.locus.size() == 1);
    CHECK(c.locus[0] == Point_3{0, 0, 0});
  }
}

TEST_CASE("interpenetrating quads are a crossing, with a warning", "[scene][contacts]") {
  std::string obj = with_light("o a\nusemtl white\nv -1 0 -1\nv -1 0 1\nv 1 0 1\nv 1 0 -1\nf 1 2 3 4\n"
                               "o b\nusemtl white\nv 0 -1 -1\nv 0 1 -1\nv 0 1 1\nv 0 -1 1\nf 5 6 7 8\n");
  SceneCheck c = check_scene(load_text(obj));
  REQUIRE(c.contacts.size() == 1);
  CHECK(c.contacts[0].kind == ContactKind::crossing);
  CHECK(has_code(c.diagnostics, "interpenetration"));
  CHECK(c.degeneracies[Degeneracy::touching] == 0);
}

TEST_CASE("a T-junction inside one object is a contact", "[scene][contacts]") {
  // Quad b's edge runs through the interior of quad a's top edge: no shared vertex
  Scene s = load_ok(with_light("o room\nusemtl white\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n"
                               "v 0.5 1 0\nv 1.5 1 0\nv 1.5 2 0\nv 0.5 2 0\nf 5 6 7 8\n"));
  std::vector<Contact> cs = find_contacts(s);
  REQUIRE(cs.size() == 1);
  CHECK(cs[0].kind == ContactKind::segment);
}

TEST_CASE("contacts are invariant under exact motions", "[scene][contacts][prop]") {
  rc::prop("box on floor and stacked boxes", [] {
    auto t = *penumbra::test::exact_transform();
    // Build the scene from transformed corners; a mirror reverses each face to keep it outward
    std::vector<Point_3> pts;
    std::vector<std::vector<int>> faces;
    auto quad = [&](Point_3 a, Point_3 b, Point_3 c, Point_3 d) {
      int base = static_cast<int>(pts.size());
      for (const Point_3& p : {a, b, c, d}) pts.push_back(t(p));
      faces.push_back(t.is_mirror() ? std::vector<int>{base + 3, base + 2, base + 1, base}
                                    : std::vector<int>{base, base + 1, base + 2, base + 3});
    };
    quad({-4, 0, -4}, {-4, 0, 4}, {4, 0, 4}, {4, 0, -4});   // floor, up
    quad({0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0});       // box side z = 0, facing -z
    quad({1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});       // side x = 1, facing +x
    quad({0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0});       // top, up
    quad({0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1});       // a lid resting on the top, down
    std::ostringstream os;
    os << "mtllib std.mtl\nusemtl white\n";
    for (const Point_3& p : pts) os << "v " << to_string(p.x) << ' ' << to_string(p.y) << ' ' << to_string(p.z) << '\n';
    const char* objects[] = {"floor", "box", "box", "box", "lid"};
    for (std::size_t f = 0; f < faces.size(); ++f) {
      os << "o " << objects[f] << "\nf";
      for (int v : faces[f]) os << ' ' << v + 1;
      os << '\n';
    }
    os << far_light();
    LoadResult r = load_text(os.str());
    RC_ASSERT(r.scene.has_value());
    auto got = summary(*r.scene, find_contacts(*r.scene));
    // Hand-derived: floor~side z=0 and floor~side x=1 along segments; the top and the lid overlap
    // (coplanar, opposite facing); the lid meets the two sides along their top edges.
    std::multimap<std::pair<int, int>, std::string> expected = {
        {{0, 1}, "segment"}, {{0, 2}, "segment"}, {{3, 4}, "overlap"}, {{1, 4}, "segment"}, {{2, 4}, "segment"}};
    RC_ASSERT(got == expected);
  });
}
