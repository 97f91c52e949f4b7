// solution.glb as `penumbra solve` writes it for the Cornell box: read back by the tests' own GLB
// reader and compared with solution.ply (read by the PLY reader) and the OBJ file's objects, then
// checked by the Khronos glTF validator.
#include "penumbra/io/gltf_writer.hpp"
#include "penumbra/io/ply_reader.hpp"
#include "penumbra/io/png_writer.hpp"

#include "support/glb_reader.hpp"
#include "support/run.hpp"
#include "support/solved_cornell.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

using namespace penumbra::test;
namespace fs = std::filesystem;

namespace {

/// The Cornell box solved coarsely, with solution.glb.
fs::path solve_cornell(const std::string& name) {
  fs::path out = solve_cornell_coarse("glb-" + name);
  REQUIRE(fs::exists(out / "solution.glb"));
  return out;
}

/// The names of an OBJ file's `o` statements, each once, in the order they first appear.
std::vector<std::string> obj_object_names(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("o ", 0) == 0 && std::find(names.begin(), names.end(), line.substr(2)) == names.end())
      names.push_back(line.substr(2));
  return names;
}

/// Display value per W/(m² sr) of Ward's operator from report.json's tone_map (paper sec. 6.1):
/// K · (1 / L_dmax) · [(1.219 + (L_dmax / 2)^0.4) / (1.219 + L_wa^0.4)]^2.5.
double ward_display_per_radiance(const nlohmann::json& tone) {
  const double l_dmax = tone["display_max_cd_m2"].get<double>(), l_wa = tone["world_adaptation_cd_m2"].get<double>();
  const double ratio = (1.219 + std::pow(l_dmax / 2, 0.4)) / (1.219 + std::pow(l_wa, 0.4));
  return tone["luminous_efficacy_lm_w"].get<double>() * std::pow(ratio, 2.5) / l_dmax;
}

/// The numbers (ordinals of `f` lines) of an OBJ file's faces whose material emits (a `Ke` line with
/// a non-zero value in the MTL file beside it).
std::vector<int> obj_emitting_faces(const std::string& obj, const std::string& mtl) {
  std::vector<std::string> emitting;
  std::ifstream m(mtl);
  std::string current;
  for (std::string line; std::getline(m, line);) {
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "newmtl") in >> current;
    double r = 0, g = 0, b = 0;
    if (key == "Ke" && (in >> r >> g >> b) && (r > 0 || g > 0 || b > 0)) emitting.push_back(current);
  }
  std::vector<int> faces;
  std::ifstream o(obj);
  int face = 0;
  for (std::string line; std::getline(o, line);) {
    if (line.rfind("usemtl ", 0) == 0) current = line.substr(7);
    if (line.rfind("f ", 0) == 0) {
      if (std::find(emitting.begin(), emitting.end(), current) != emitting.end()) faces.push_back(face);
      ++face;
    }
  }
  return faces;
}

using Face = std::tuple<std::array<std::uint32_t, 3>, int, int>; ///< vertices, level, polygon

} // namespace

TEST_CASE("solution.glb holds solution.ply's vertices, radiance, colours and levels, a node per OBJ object",
          "[cli][solve][gltf]") {
  const fs::path out = solve_cornell("read");
  const penumbra::RadianceMesh ply = penumbra::read_radiance_ply((out / "solution.ply").string());
  const Glb g = parse_glb(slurp(out / "solution.glb"));
  const nlohmann::json& j = g.json;
  const double scale = ward_display_per_radiance(nlohmann::json::parse(slurp(out / "report.json"))["tone_map"]);
  REQUIRE(ply.has_polygons());
  REQUIRE(ply.triangle_level.size() == ply.triangles.size());

  // One node per object of the OBJ file, in its order, each with a mesh
  std::vector<std::string> nodes;
  for (const auto& n : j["nodes"]) nodes.push_back(n["name"].get<std::string>());
  CHECK(nodes == obj_object_names(source_path("scenes/cornell_box.obj")));
  // The emitting polygons, for a viewer to draw lights in front of coplanar surfaces
  const std::vector<int> emitters =
      obj_emitting_faces(source_path("scenes/cornell_box.obj"), source_path("scenes/cornell_box.mtl"));
  CHECK(emitters.size() == 1);
  CHECK(j["scenes"][0]["extras"]["emitter_polygons"].get<std::vector<int>>() == emitters);

  // Every primitive's vertices are PLY vertices (first = byteOffset / 12), its faces PLY faces
  std::vector<bool> covered(ply.positions.size(), false);
  std::vector<Face> faces;
  for (const auto& n : j["nodes"])
    for (const auto& p : j["meshes"][n["mesh"].get<std::size_t>()]["primitives"]) {
      const std::size_t pos = p["attributes"]["POSITION"].get<std::size_t>();
      const std::size_t first = j["accessors"][pos]["byteOffset"].get<std::size_t>() / 12;
      const auto positions = g.vec3(pos), colours = g.vec3(p["attributes"]["COLOR_0"].get<std::size_t>()),
                 radiance = g.vec3(p["attributes"]["_RADIANCE"].get<std::size_t>());
      REQUIRE(first + positions.size() <= ply.positions.size());
      for (std::size_t v = 0; v < positions.size(); ++v) {
        covered[first + v] = true;
        for (std::size_t c = 0; c < 3; ++c) {
          CHECK(double(positions[v][c]) == ply.positions[first + v][c]);
          CHECK(double(radiance[v][c]) == ply.radiance[first + v][c]);
          CHECK(colours[v][c] >= 0.0f);
          CHECK(colours[v][c] <= 1.0f);
          // The tone-mapped colour, linear: Ward's one scale factor, clamped, to 8-bit sRGB precision
          const int expected = penumbra::encode_srgb(std::min(1.0, scale * ply.radiance[first + v][c]));
          CHECK(std::abs(penumbra::encode_srgb(colours[v][c]) - expected) <= 1);
        }
      }
      const auto indices = g.uints(p["indices"].get<std::size_t>());
      const auto& level = p["extras"]["level"];
      const auto& polygon = p["extras"]["polygon"];
      REQUIRE(indices.size() == 3 * level.size());
      REQUIRE(level.size() == polygon.size());
      for (std::size_t t = 0; t < level.size(); ++t) {
        std::array<std::uint32_t, 3> v{};
        for (std::size_t k = 0; k < 3; ++k) v[k] = static_cast<std::uint32_t>(first + indices[3 * t + k]);
        faces.emplace_back(v, level[t].get<int>(), polygon[t].get<int>());
      }
    }
  CHECK(std::count(covered.begin(), covered.end(), false) == 0);

  // The same faces with the same levels and polygons, and some subdivided
  std::vector<Face> expected;
  for (std::size_t t = 0; t < ply.triangles.size(); ++t)
    expected.emplace_back(ply.triangles[t], ply.triangle_level[t], ply.triangle_polygon[t]);
  std::sort(faces.begin(), faces.end());
  std::sort(expected.begin(), expected.end());
  CHECK(faces == expected);
  CHECK(*std::max_element(ply.triangle_level.begin(), ply.triangle_level.end()) > 0);
  fs::remove_all(out);
}

#ifdef PENUMBRA_GLTF_VALIDATOR
TEST_CASE("solution.glb of the Cornell box, and one without faces, pass the Khronos glTF validator",
          "[cli][solve][gltf][validator]") {
  const fs::path out = solve_cornell("validator");
  const fs::path empty = out / "empty.glb";
  std::ofstream(empty, std::ios::binary) << penumbra::glb_bytes({}, {}, penumbra::GltfObjects{});
  for (const fs::path& file : {out / "solution.glb", empty}) {
    RunResult v = run_shell(shell_quote(PENUMBRA_NODE) + " " + shell_quote(source_path("tests/io/validate_gltf.js")) +
                            " " + shell_quote(PENUMBRA_GLTF_VALIDATOR) + " " + shell_quote(file.string()));
    INFO(file.string() << "\n" << v.out << v.err);
    CHECK(v.status == 0);
    CHECK(v.out.find(": 0 errors, 0 warnings,") != std::string::npos);
  }
  fs::remove_all(out);
}
#endif
