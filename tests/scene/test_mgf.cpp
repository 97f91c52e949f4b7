// MGF input (scene/mgf_loader.hpp): colour and units, transforms, includes, seams, two-sided
// materials, and the box room that loads to exactly the polygons of its OBJ twin
// (tests/data/mgf/make_twin.py derives the twin from MGF's rules with Python fractions).
#include <catch2/catch.hpp>

#include "penumbra/scene/load.hpp"
#include "penumbra/scene/mgf_colour.hpp"
#include "penumbra/scene/mgf_loader.hpp"
#include "penumbra/scene/obj_loader.hpp"
#include "support/run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace fs = std::filesystem;
using namespace penumbra;

namespace {

const fs::path mgf_dir = fs::path(PENUMBRA_SOURCE_DIR) / "tests" / "data" / "mgf";

/// Loads MGF text whose includes come from `files` (by path as the reader resolves it).
LoadResult load_text(const std::string& text, const std::map<std::string, std::string>& files = {},
                     const LoadOptions& options = {}) {
  return load_mgf_text(
      text, "test.mgf",
      [&](const std::string& path) -> std::optional<std::string> {
        auto it = files.find(path);
        if (it == files.end()) return std::nullopt;
        return it->second;
      },
      options);
}

std::string describe(const LoadResult& r) {
  std::string s = "diagnostics:";
  for (const Diagnostic& d : r.diagnostics) s += "\n  " + format(d);
  return s;
}

bool has(const LoadResult& r, Severity severity, const std::string& code, int line = -1) {
  return std::any_of(r.diagnostics.begin(), r.diagnostics.end(), [&](const Diagnostic& d) {
    return d.severity == severity && d.code == code && (line < 0 || d.loc.line == line);
  });
}

bool close_relative(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b));
}

/// A one-sided emitting square in the plane z = 0 facing +z, and a one-sided white material.
const std::string light_and_white = "m light =\n ed 100\n sides 1\nm white =\n rd 0.5\n sides 1\n"
                                    "v l0 =\n p 0 0 0\nv l1 =\n p 1 0 0\nv l2 =\n p 1 1 0\nv l3 =\n p 0 1 0\n";

} // namespace

TEST_CASE("MGF colours convert by CIE xy to the stated RGB primaries", "[scene][mgf]") {
  // White of luminance 1/2 is grey 1/2 in every channel (the white point is (1/3, 1/3))
  RgbExact grey = xyY_to_rgb(Chromaticity{}, Rational(1, 2));
  CHECK(grey[0] == Rational(1, 2));
  CHECK(grey[1] == Rational(1, 2));
  CHECK(grey[2] == Rational(1, 2));
  // Each primary's chromaticity gives that channel alone
  const Chromaticity primaries[3] = {{{64, 100}, {33, 100}}, {{29, 100}, {60, 100}}, {{15, 100}, {6, 100}}};
  for (std::size_t k = 0; k < 3; ++k) {
    RgbExact c = xyY_to_rgb(primaries[k], 1);
    for (std::size_t i = 0; i < 3; ++i) CHECK((i == k ? sgn(c[i]) > 0 : c[i] == 0));
  }
  // The three primaries at their own luminances add up to white (1, 1, 1): luminances sum to 1
  Rational y_sum = 0;
  for (std::size_t k = 0; k < 3; ++k) y_sum += 1 / xyY_to_rgb(primaries[k], 1)[k];
  CHECK(y_sum == 1);
  // A flat spectrum is (nearly) the equal-energy white; mixing white with white stays white
  std::vector<Rational> flat(5, Rational(1));
  std::optional<Chromaticity> e = spectrum_chromaticity(380, 780, flat);
  REQUIRE(e);
  CHECK(std::abs(to_real(e->x) - 1.0 / 3) < 1e-3);
  CHECK(std::abs(to_real(e->y) - 1.0 / 3) < 1e-3);
  std::vector<std::pair<Rational, Chromaticity>> parts = {{1, Chromaticity{}}, {3, Chromaticity{}}};
  std::optional<Chromaticity> mixed = mix_chromaticity(parts);
  REQUIRE(mixed);
  CHECK(mixed->x == Rational(1, 3));
  CHECK(mixed->y == Rational(1, 3));
  // A 6500 K black body lies near (0.3135, 0.3237) (CIE 15, Planckian locus)
  std::optional<Chromaticity> bb = black_body_chromaticity(6500);
  REQUIRE(bb);
  CHECK(std::abs(to_real(bb->x) - 0.3135) < 2e-3);
  CHECK(std::abs(to_real(bb->y) - 0.3237) < 2e-3);
}

TEST_CASE("MGF rd is the luminance of its colour and ed is lm/m^2 over 183.07 and pi", "[scene][mgf]") {
  LoadResult r = load_text("c grey =\n cxy 0.3333333333333333333333 0.33333333333333333333333\n" + light_and_white +
                           "m white\n c\n rd 0.25\nf l0 l1 l2 l3\nm light\nxf -t 0 0 1\nf l3 l2 l1 l0\nxf\n");
  INFO(describe(r));
  REQUIRE(r.scene);
  const Scene& s = *r.scene;
  REQUIRE(s.polygons.size() == 2);
  const Material& white = s.materials[static_cast<std::size_t>(s.polygons[0].material)];
  const Material& light = s.materials[static_cast<std::size_t>(s.polygons[1].material)];
  for (int k = 0; k < 3; ++k) {
    CHECK(white.kd[static_cast<std::size_t>(k)] == 0.25);
    CHECK(white.ke[static_cast<std::size_t>(k)] == 0);
    CHECK(close_relative(light.ke[static_cast<std::size_t>(k)], 100 / 183.07 / std::numbers::pi, 1e-15));
    CHECK(light.kd[static_cast<std::size_t>(k)] == 0);
  }
}

TEST_CASE("the MGF box room loads to exactly the polygons of its OBJ twin", "[scene][mgf]") {
  LoadResult m = load_scene_file(mgf_dir / "box_room.mgf");
  LoadResult o = load_scene_file(mgf_dir / "box_room_twin.obj");
  INFO("MGF " << describe(m) << "\nOBJ " << describe(o));
  REQUIRE(m.scene);
  REQUIRE(o.scene);
  CHECK(m.diagnostics.empty());
  CHECK(o.diagnostics.empty());
  const Scene &a = *m.scene, &b = *o.scene;
  CHECK(a.is_valid());
  CHECK(a.face_statements == 18);
  CHECK(a.vertices == b.vertices);
  REQUIRE(a.polygons.size() == b.polygons.size());
  for (std::size_t i = 0; i < a.polygons.size(); ++i) {
    const Polygon &p = a.polygons[i], &q = b.polygons[i];
    INFO("polygon " << i);
    CHECK(p.number == q.number);
    CHECK(p.part == q.part);
    CHECK(p.vertices == q.vertices);
    CHECK(p.normal == q.normal);
    CHECK(a.objects[static_cast<std::size_t>(p.object)].name == b.objects[static_cast<std::size_t>(q.object)].name);
    const Material &ma = a.materials[static_cast<std::size_t>(p.material)],
                   &mb = b.materials[static_cast<std::size_t>(q.material)];
    CHECK(ma.name == mb.name);
    for (std::size_t k = 0; k < 3; ++k) {
      CHECK(close_relative(ma.kd[k], mb.kd[k], 1e-12));
      CHECK(close_relative(ma.ke[k], mb.ke[k], 1e-12));
    }
  }
  // Faces are numbered in reading order, includes expanded in place: box.mgf's faces are 7..16
  CHECK(a.polygons[7].loc.file == (mgf_dir / "box.mgf").lexically_normal().string());
  CHECK(a.polygons[17].loc.file == (mgf_dir / "box_room.mgf").string());
}

// A coarse solve (eps 0.1, 4 iterations: about 2 s each) is enough to compare every count and value
TEST_CASE("the MGF box room solves to the report of its OBJ twin", "[scene][mgf][cli]") {
  auto solve = [](const std::string& scene, const std::string& out) {
    fs::path dir = fs::temp_directory_path() / ("penumbra-mgf-" + std::to_string(::getpid())) / out;
    fs::remove_all(dir);
    test::RunResult run = test::run_cli("solve " + test::shell_quote((mgf_dir / scene).string()) + " --out " +
                                        test::shell_quote(dir.string()) + " --method hsa91 --size 16x16 --eps 0.1 --max-iterations 4 --quiet");
    INFO(run.err);
    REQUIRE(run.status == 0);
    nlohmann::json j = nlohmann::json::parse(test::slurp(dir / "report.json"));
    fs::remove_all(dir);
    for (const char* key : {"timings", "memory_peak_bytes", "scene"}) j.erase(key);
    return j;
  };
  nlohmann::json m = solve("box_room.mgf", "mgf"), o = solve("box_room_twin.obj", "obj");
  CHECK(m.dump(1) == o.dump(1));
}

TEST_CASE("MGF xf: quarter turns are exact, other angles are rational points of the circle", "[scene][mgf]") {
  SECTION("a rotation by 30 degrees") {
    LoadResult r = load_text(light_and_white + "m light\nxf -rz 30\nf l0 l1 l2 l3\nxf\n");
    INFO(describe(r));
    REQUIRE(r.scene);
    CHECK(has(r, Severity::warning, "inexact_geometry", 16));
    // l1 = (1, 0, 0) lands on (cos a, sin a, 0) with cos^2 + sin^2 = 1 exactly and a within 1.2e-7 of 30 degrees
    const Polygon& p = r.scene->polygons[0];
    const Point_3& q = r.scene->vertices[static_cast<std::size_t>(p.vertices[1])];
    CHECK(q.x * q.x + q.y * q.y == 1);
    CHECK(q.z == 0);
    CHECK(std::abs(std::atan2(to_real(q.y), to_real(q.x)) - std::numbers::pi / 6) < 1.2e-7);
  }
  SECTION("-450 degrees is a quarter turn clockwise, exactly, without a warning") {
    LoadResult r = load_text(light_and_white + "m light\nxf -rz -450\nf l0 l1 l2 l3\nxf\n");
    INFO(describe(r));
    REQUIRE(r.scene);
    CHECK(!has(r, Severity::warning, "inexact_geometry"));
    const Point_3& q = r.scene->vertices[static_cast<std::size_t>(r.scene->polygons[0].vertices[1])];
    CHECK(q == Point_3{0, -1, 0});
  }
  SECTION("a mirror keeps the face's front on the mirrored side") {
    LoadResult r = load_text(light_and_white + "m light\nxf -mz -t 0 0 2\nf l0 l1 l2 l3\nxf\n");
    INFO(describe(r));
    REQUIRE(r.scene);
    CHECK(sgn(r.scene->polygons[0].normal.z) < 0);
  }
}

TEST_CASE("MGF includes: relative to the includer, numbered in place, cycles refused", "[scene][mgf]") {
  std::map<std::string, std::string> files = {
      {"sub/a.mgf", "f l0 l1 l2 l3\ni b.mgf -t 0 0 1\n"}, // b.mgf next to a.mgf
      {"sub/b.mgf", "f l0 l1 l2 l3\n"},
      {"loop.mgf", "i loop2.mgf\n"},
      {"loop2.mgf", "\n\ni loop.mgf\n"},
  };
  SECTION("nesting") {
    LoadResult r = load_text(light_and_white + "m light\ni sub/a.mgf -t 0 0 3\nf l3 l2 l1 l0\n", files);
    INFO(describe(r));
    REQUIRE(r.scene);
    const Scene& s = *r.scene;
    REQUIRE(s.polygons.size() == 3);
    CHECK(s.polygons[0].loc.file == "sub/a.mgf");
    CHECK(s.polygons[1].loc.file == "sub/b.mgf");
    CHECK(s.polygons[2].loc.file == "test.mgf");
    // b's face is moved by its own include (z + 1), then a's (z + 3)
    CHECK(s.vertices[static_cast<std::size_t>(s.polygons[1].vertices[0])].z == 4);
  }
  SECTION("a cycle is refused where it closes") {
    LoadResult r = load_text(light_and_white + "m light\nf l0 l1 l2 l3\ni loop.mgf\n", files);
    INFO(describe(r));
    CHECK(!r.scene);
    REQUIRE(has(r, Severity::error, "include_cycle", 3)); // loop2.mgf's line 3
    CHECK(r.error_count() == 1);
  }
  SECTION("a missing include") {
    LoadResult r = load_text(light_and_white + "m light\nf l0 l1 l2 l3\ni nowhere.mgf\n", files);
    CHECK(has(r, Severity::error, "missing_include", 17));
  }
}

TEST_CASE("an MGF face with a seam to a hole is cut exactly into triangles", "[scene][mgf]") {
  // A 4 x 4 square with a 2 x 2 hole, the hole walked clockwise, joined by a seam o1-i1
  std::string text = light_and_white + "v o0 =\n p 0 0 0\nv o1 =\n p 4 0 0\nv o2 =\n p 4 4 0\nv o3 =\n p 0 4 0\n"
                                       "v i0 =\n p 1 1 0\nv i1 =\n p 3 1 0\nv i2 =\n p 3 3 0\nv i3 =\n p 1 3 0\n"
                                       "m light\nf o0 o1 i1 i0 i3 i2 i1 o1 o2 o3\n";
  LoadResult r = load_text(text);
  INFO(describe(r));
  REQUIRE(r.scene);
  CHECK(has(r, Severity::warning, "seam_split"));
  const Scene& s = *r.scene;
  CHECK(s.is_valid());
  Rational twice_area = 0;
  for (const Polygon& p : s.polygons) {
    CHECK(p.number == 0);
    CHECK(sgn(p.normal.z) > 0);
    twice_area += p.normal.z;
  }
  CHECK(twice_area == 2 * (16 - 4));
  SECTION("a seam whose loops cross is refused") {
    LoadResult bad = load_text(light_and_white + "v x0 =\n p 2 -1 0\nv x1 =\n p 2 5 0\n"
                                                 "v o0 =\n p 0 0 0\nv o1 =\n p 4 0 0\nv o2 =\n p 4 4 0\n"
                                                 "m light\nf o0 o1 x1 x0 o1 o2\n");
    INFO(describe(bad));
    CHECK(has(bad, Severity::error, "self_intersecting"));
  }
}

TEST_CASE("MGF sides 2 stays one-sided with a warning, two_sided adds each reverse", "[scene][mgf]") {
  std::string text = "m light =\n ed 100\nm white =\n rd 0.5\n"
                     "v l0 =\n p 0 0 0\nv l1 =\n p 1 0 0\nv l2 =\n p 1 1 0\nv l3 =\n p 0 1 0\n"
                     "m light\nf l0 l1 l2 l3\nm white\nxf -t 0 0 1\nf l3 l2 l1 l0\nxf\n";
  LoadResult one = load_text(text);
  INFO(describe(one));
  REQUIRE(one.scene);
  REQUIRE(has(one, Severity::warning, "two_sided_material", 14));
  CHECK(one.scene->polygons.size() == 2);
  auto it = std::find_if(one.diagnostics.begin(), one.diagnostics.end(),
                         [](const Diagnostic& d) { return d.code == "two_sided_material"; });
  CHECK(it->message.rfind("2 materials are two-sided", 0) == 0);

  LoadResult two = load_text(text, {}, LoadOptions{true});
  INFO(describe(two));
  REQUIRE(two.scene);
  CHECK(!has(two, Severity::warning, "two_sided_material"));
  const Scene& s = *two.scene;
  CHECK(s.is_valid());
  REQUIRE(s.polygons.size() == 4);
  CHECK(s.face_statements == 4);
  for (std::size_t i = 0; i < 2; ++i) {
    const Polygon &front = s.polygons[i], &back = s.polygons[i + 2];
    CHECK(back.number == static_cast<int>(i) + 2);
    std::vector<int> reversed(front.vertices.rbegin(), front.vertices.rend());
    CHECK(back.vertices == reversed);
    CHECK(back.normal == -front.normal);
    CHECK(back.material == front.material);
  }
}

TEST_CASE("two-sided OBJ loading adds the reverse of every face", "[scene][mgf]") {
  LoadResult one = load_scene_file(mgf_dir / "box_room_twin.obj");
  LoadResult two = load_scene_file(mgf_dir / "box_room_twin.obj", LoadOptions{true});
  REQUIRE(one.scene);
  REQUIRE(two.scene);
  const Scene &s = *one.scene, &t = *two.scene;
  CHECK(t.is_valid());
  REQUIRE(t.polygons.size() == 2 * s.polygons.size());
  CHECK(t.face_statements == 2 * s.face_statements);
  for (std::size_t i = 0; i < s.polygons.size(); ++i) {
    CHECK(t.polygons[i].vertices == s.polygons[i].vertices);
    const Polygon& back = t.polygons[i + s.polygons.size()];
    CHECK(back.number == s.face_statements + static_cast<int>(i));
    CHECK(back.normal == -s.polygons[i].normal);
  }
}

TEST_CASE("penumbra check and solve read .mgf and take --two-sided", "[scene][mgf][cli]") {
  std::string scene = test::shell_quote((mgf_dir / "box_room.mgf").string());
  test::RunResult run = test::run_cli("check --json " + scene);
  INFO(run.err);
  REQUIRE(run.status == 0);
  nlohmann::json j = nlohmann::json::parse(run.out);
  CHECK(j["polygons"] == 18);
  run = test::run_cli("check --json --two-sided " + scene);
  REQUIRE(run.status == 0);
  CHECK(nlohmann::json::parse(run.out)["polygons"] == 18); // box_room.mgf's materials are all 'sides 1'
  run = test::run_cli("skeleton --two-sided " + test::shell_quote((mgf_dir / "box.mgf").string()));
  CHECK(run.status == 2); // box.mgf alone has no emitter
  CHECK(run.err.find("[no_emitter]") != std::string::npos);
}
