// solution.glb's writer on a hand-made mesh, read back by the tests' own GLB reader: container
// layout and padding (glTF 2.0 sec. 4.4), one node per object, runs of faces as primitives, bounds,
// attributes and per-face extras, all derived by hand.
#include "penumbra/io/gltf_writer.hpp"
#include "penumbra/io/png_writer.hpp"

#include "support/glb_reader.hpp"
#include "support/run.hpp"

#include <catch2/catch.hpp>

using namespace penumbra;
using penumbra::test::parse_glb;

namespace {

// A 2 x 1 square in z = 0 (object a, two faces) and a triangle (object b) between them in face
// order, so a has two runs; object c has no face
struct Fixture {
  std::vector<PlyVertex> vertices;
  std::vector<PlyTriangle> triangles;
  GltfObjects objects{{"a", "b", "c"}, {0, 1, 0}};
  Fixture() {
    const float p[7][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {5, -1, 3}, {6, -1, 3}, {5, 0, 4}};
    for (int i = 0; i < 7; ++i) {
      PlyVertex v;
      v.position = {p[i][0], p[i][1], p[i][2]};
      v.radiance = {0.125f * static_cast<float>(i), 2.5f, 1000.0f};
      v.colour = {static_cast<std::uint8_t>(i == 2 ? 188 : 0), 0, static_cast<std::uint8_t>(i == 0 ? 0 : 255)};
      vertices.push_back(v);
    }
    triangles = {PlyTriangle{{0, 1, 2}, 7, 0}, PlyTriangle{{4, 5, 6}, 3, 2}, PlyTriangle{{0, 2, 3}, 7, 1}};
  }
};

using Vec3 = std::array<float, 3>;

} // namespace

TEST_CASE("decode_srgb inverts encode_srgb on every 8-bit value", "[io][gltf]") {
  CHECK(decode_srgb(0) == 0.0);
  CHECK(decode_srgb(255) == 1.0);
  CHECK(decode_srgb(188) == Approx(0.502886).epsilon(1e-5)); // ((188/255 + 0.055) / 1.055)^2.4
  CHECK(decode_srgb(10) == Approx(10 / 255.0 / 12.92));      // the linear segment
  for (int c = 0; c < 256; ++c) CHECK(encode_srgb(decode_srgb(static_cast<std::uint8_t>(c))) == c);
}

TEST_CASE("a GLB's header, chunks, padding and buffer agree with the glTF 2.0 container layout", "[io][gltf]") {
  Fixture f;
  const std::string bytes = glb_bytes(f.vertices, f.triangles, f.objects);
  CHECK(bytes == glb_bytes(f.vertices, f.triangles, f.objects));
  CHECK(bytes.size() % 4 == 0);
  test::Glb g = parse_glb(bytes);
  CHECK(g.version == 2);
  CHECK(g.json_chunk_length % 4 == 0);
  CHECK(g.json_text.substr(g.json_text.find_last_of('}') + 1).find_first_not_of(' ') == std::string::npos);
  // 7 vertices x 3 attributes x 12 bytes, then 3 faces x 3 indices x 4 bytes
  CHECK(g.bin_chunk_length == 7 * 36 + 9 * 4);
  CHECK(g.json["buffers"].size() == 1);
  CHECK(g.json["buffers"][0]["byteLength"] == g.bin_chunk_length);
  CHECK(g.json["asset"]["version"] == "2.0");
  CHECK(g.json["asset"]["generator"] == "penumbra");
  CHECK(g.json["extensionsUsed"] == nlohmann::json::array({"KHR_materials_unlit"}));
  CHECK(g.json["materials"][0]["extensions"].contains("KHR_materials_unlit"));
  for (const auto& view : g.json["bufferViews"]) CHECK(view.value("byteOffset", 0) % 4 == 0);
  for (const auto& acc : g.json["accessors"]) CHECK(acc.value("byteOffset", 0) % 4 == 0);
}

TEST_CASE("a GLB has a node per object with faces, a primitive per run, bounds, attributes and extras", "[io][gltf]") {
  Fixture f;
  test::Glb g = parse_glb(glb_bytes(f.vertices, f.triangles, f.objects));
  const nlohmann::json& j = g.json;
  REQUIRE(j["nodes"].size() == 2);
  CHECK(j["scenes"][j["scene"].get<int>()]["nodes"] == nlohmann::json::array({0, 1}));
  CHECK(j["nodes"][0]["name"] == "a");
  CHECK(j["nodes"][1]["name"] == "b");
  const nlohmann::json& a = j["meshes"][j["nodes"][0]["mesh"].get<int>()]["primitives"];
  const nlohmann::json& b = j["meshes"][j["nodes"][1]["mesh"].get<int>()]["primitives"];
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 1);

  // Per primitive: global vertex numbers (first = byteOffset / 12), bounds, extras
  struct Expect {
    const nlohmann::json* primitive;
    std::vector<std::uint32_t> global;
    Vec3 lo, hi;
    int level, polygon;
  } expect[] = {{&a[0], {0, 1, 2}, {0, 0, 0}, {2, 1, 0}, 0, 7},
                {&a[1], {0, 2, 3}, {0, 0, 0}, {2, 1, 0}, 1, 7},
                {&b[0], {4, 5, 6}, {5, -1, 3}, {6, 0, 4}, 2, 3}};
  for (const Expect& e : expect) {
    const nlohmann::json& p = *e.primitive;
    CHECK(p["mode"] == 4);
    CHECK(p["material"] == 0);
    const std::size_t pos = p["attributes"]["POSITION"].get<std::size_t>();
    const std::size_t first = j["accessors"][pos]["byteOffset"].get<std::size_t>() / 12;
    std::vector<std::uint32_t> global;
    for (std::uint32_t i : g.uints(p["indices"].get<std::size_t>()))
      global.push_back(static_cast<std::uint32_t>(first + i));
    CHECK(global == e.global);
    CHECK(j["accessors"][pos]["min"].get<Vec3>() == e.lo);
    CHECK(j["accessors"][pos]["max"].get<Vec3>() == e.hi);
    CHECK(p["extras"]["level"] == nlohmann::json::array({e.level}));
    CHECK(p["extras"]["polygon"] == nlohmann::json::array({e.polygon}));
    // The attributes of the primitive's vertices are the PLY vertex's
    const auto positions = g.vec3(pos), colours = g.vec3(p["attributes"]["COLOR_0"].get<std::size_t>()),
               radiance = g.vec3(p["attributes"]["_RADIANCE"].get<std::size_t>());
    REQUIRE(positions.size() == colours.size());
    REQUIRE(positions.size() == radiance.size());
    for (std::size_t v = 0; v < positions.size(); ++v) {
      CHECK(positions[v] == f.vertices[first + v].position);
      CHECK(radiance[v] == f.vertices[first + v].radiance);
    }
  }
  // COLOR_0 is linear: vertex 2 has sRGB (188, 0, 255)
  const auto colours = g.vec3(a[0]["attributes"]["COLOR_0"].get<std::size_t>());
  CHECK(colours[2][0] == Approx(0.502886).epsilon(1e-5));
  CHECK(colours[2][1] == 0.0f);
  CHECK(colours[2][2] == 1.0f);
}

TEST_CASE("a GLB without faces has no buffer and no node, a name not UTF-8 is repaired, bad indices are refused",
          "[io][gltf]") {
  test::Glb empty = parse_glb(glb_bytes({}, {}, GltfObjects{{"a"}, {}}));
  CHECK(empty.bin.empty());
  CHECK(empty.length % 4 == 0);
  CHECK_FALSE(empty.json.contains("buffers"));
  CHECK_FALSE(empty.json.contains("nodes"));
  CHECK(empty.json["asset"]["version"] == "2.0");

  Fixture f;
  f.objects.names[0] = "caf\xe9"; // Latin-1
  CHECK(parse_glb(glb_bytes(f.vertices, f.triangles, f.objects)).json["nodes"][0]["name"] == "caf\xef\xbf\xbd");
  CHECK_THROWS_AS(glb_bytes(f.vertices, f.triangles, GltfObjects{{"a"}, {0, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(glb_bytes(f.vertices, f.triangles, GltfObjects{{"a"}, {0, 1, 0}}), std::invalid_argument);
  f.triangles[1].vertices[2] = 7;
  CHECK_THROWS_AS(glb_bytes(f.vertices, f.triangles, f.objects), std::invalid_argument);
}

TEST_CASE("scene_objects gives each triangle the object of its polygon number, split faces included, the emitters",
          "[io][gltf]") {
  Scene scene;
  scene.objects = {Object{"x", {}}, Object{"y", {}}};
  scene.materials = {Material{"white", {0.5, 0.5, 0.5}, {0, 0, 0}, {}}, Material{"lamp", {0, 0, 0}, {0, 0, 1}, {}}};
  for (auto [number, part, object, material] : {std::array{0, 0, 1, 0}, std::array{1, 0, 0, 0},
                                                std::array{2, 0, 1, 1}, std::array{2, 1, 1, 1}}) {
    Polygon p;
    p.number = number;
    p.part = part;
    p.object = object;
    p.material = material;
    scene.polygons.push_back(p);
  }
  std::vector<PlyTriangle> triangles{{{0, 1, 2}, 2, 0}, {{0, 1, 2}, 0, 0}, {{0, 1, 2}, 1, 3}};
  GltfObjects o = scene_objects(scene, triangles);
  CHECK(o.names == std::vector<std::string>{"x", "y"});
  CHECK(o.triangle_object == std::vector<int>{1, 1, 0});
  CHECK(o.emitter_polygons == std::vector<int>{2}); // once, though its face was split in two
  triangles.push_back({{0, 1, 2}, 5, 0});
  CHECK_THROWS_AS(scene_objects(scene, triangles), std::invalid_argument);
}
