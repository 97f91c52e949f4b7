// `penumbra solve` as a user meets it: the four output files, the report's fields, and bad options.
#include "penumbra/io/png_writer.hpp"
#include "support/build_kind.hpp"
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace penumbra::test;
namespace fs = std::filesystem;

TEST_CASE("solve --method hsa91 writes solution.ply, report.json, render.png on the Cornell box", "[cli][solve][cornell]") {
  fs::path out = fs::temp_directory_path() / ("penumbra-solve-test-" + std::to_string(::getpid()));
  RunResult r = run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --method hsa91 --out " + shell_quote(out.string()) +
                        " --min-area 0.003 --size 64x48 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"solution.ply", "report.json", "render.png", "render_mesh.png"}) CHECK(fs::exists(out / f));
  nlohmann::json j = nlohmann::json::parse(slurp(out / "report.json"));
  CHECK(j["method"] == "hsa91");
  CHECK(j["counts"]["leaf_triangles"].get<int>() > 17);
  CHECK(j["counts"]["iterations"].get<int>() >= 2);
  // The camera and size of render.png: the Cornell box data page's camera (render/camera.hpp)
  CHECK(j["render"]["camera"]["eye"] == nlohmann::json::array({278.0, 273.0, -800.0}));
  CHECK(j["render"]["camera"]["target"] == nlohmann::json::array({278.0, 273.0, 0.0}));
  CHECK(j["render"]["camera"]["up"] == nlohmann::json::array({0.0, 1.0, 0.0}));
  CHECK(j["render"]["camera"]["fovy_degrees"].get<double>() == Approx(2 * std::atan(12.5 / 35) * 180 / std::numbers::pi));
  CHECK(j["render"]["width"] == 64);
  CHECK(j["render"]["height"] == 48);
  // Emitted power: π Ke A of the light, mean over channels: π · 11 · 13650
  CHECK(j["energy"]["emitted_w"].get<double>() == Approx(3.141592653589793 * 11 * 13650).epsilon(1e-9));
  double balance = j["energy"]["emitted_w"].get<double>() - j["energy"]["absorbed_w"].get<double>() -
                   j["energy"]["escaped_w"].get<double>();
  CHECK(std::abs(balance) < 0.05 * j["energy"]["emitted_w"].get<double>());
  bool skipped_rays = false;
  for (const nlohmann::json& e : j["effects"])
    if (e["name"] == "visibility rays" && !e["simulated"].get<bool>()) skipped_rays = e["count"].get<int>() > 0;
  CHECK(skipped_rays); // some Cornell pairs have nothing between them (exact shaft test)
  penumbra::Image8 img = penumbra::read_png(out / "render.png");
  CHECK(img.width == 64);
  CHECK(img.height == 48);
  fs::remove_all(out);
}

TEST_CASE("solve without --method runs vdhr, the paper's solver", "[cli][solve][vdhr]") {
  fs::path out = fs::temp_directory_path() / ("penumbra-solve-default-" + std::to_string(::getpid()));
  RunResult r = run_cli("solve " + shell_quote(source_path("scenes/furnace_box.obj")) + " --out " + shell_quote(out.string()) +
                        " --min-area 0.05 --max-iterations 1 --size 16x16 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  nlohmann::json j = nlohmann::json::parse(slurp(out / "report.json"));
  CHECK(j["method"] == "vdhr");
  CHECK(j["counts"]["views"]["computed"].get<int>() > 0); // exact views at the vertices, not rays
  CHECK(j["counts"].find("visibility_rays") == j["counts"].end());
  // hsa91's option is refused without --method hsa91, with a hint
  RunResult rays = run_cli("solve " + shell_quote(source_path("scenes/furnace_box.obj")) + " --rays 4 --quiet --out " +
                           shell_quote(out.string()));
  CHECK(rays.status == 2);
  CHECK(rays.err.find("--method hsa91") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("solve --method vdhr writes the outputs and a report of its links, views and convergence", "[cli][solve][vdhr][cornell]") {
  fs::path out = fs::temp_directory_path() / ("penumbra-vdhr-test-" + std::to_string(::getpid()));
  RunResult r = run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --method vdhr --out " +
                        shell_quote(out.string()) + " --min-area 0.01 --eps 0.05 --max-iterations 2 --size 64x48 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"solution.ply", "solution.glb", "report.json", "render.png", "render_mesh.png"}) CHECK(fs::exists(out / f));
  nlohmann::json j = nlohmann::json::parse(slurp(out / "report.json"));
  CHECK(j["method"] == "vdhr");
  const nlohmann::json& c = j["counts"];
  CHECK(c["point_polygon_links"].get<int>() > 0);
  CHECK(c["polygon_polygon_links"].get<int>() > 0);
  CHECK(c["vertices"].get<int>() > 66); // the original vertices, then the grid's
  CHECK(c["views"]["computed"].get<int>() >= c["views"]["unoccluded"].get<int>());
  CHECK(c["iterations"].get<int>() == 2);
  // Emitted power: π Ke A of the light, mean over channels: π · 11 · 13650
  CHECK(j["energy"]["emitted_w"].get<double>() == Approx(3.141592653589793 * 11 * 13650).epsilon(1e-9));
  bool said = false;
  for (const nlohmann::json& e : j["effects"]) said = said || e["name"] == "convergence";
  CHECK(said);
  fs::remove_all(out);
}

TEST_CASE("solve --method vdhr: the same report on a rerun and with --threads 1, apart from timings and memory",
          "[cli][solve][vdhr][cornell]") {
  auto report = [](int threads, const std::string& tag) {
    fs::path out = fs::temp_directory_path() / ("penumbra-vdhr-det-" + tag + "-" + std::to_string(::getpid()));
    RunResult r = run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --method vdhr --out " +
                          shell_quote(out.string()) + " --min-area 0.01 --eps 0.05 --size 32x24 --quiet" +
                          (sanitized_build ? " --max-iterations 1" : " --max-iterations 2") +
                          " --threads " + std::to_string(threads));
    INFO(r.err);
    REQUIRE(r.status == 0);
    nlohmann::json j = nlohmann::json::parse(slurp(out / "report.json"));
    std::string ply = slurp(out / "solution.ply");
    fs::remove_all(out);
    j.erase("timings");
    j.erase("memory_peak_bytes");
    j.erase("options"); // holds the thread count
    return std::make_pair(j, ply);
  };
  auto two = report(2, "a"), again = report(2, "b"), one = report(1, "c");
  CHECK(two.first == again.first);
  CHECK(two.first == one.first);
  CHECK(two.second == one.second); // the solution itself, byte for byte
}

TEST_CASE("solve refuses absurd options with exit 2", "[cli][solve]") {
  std::string scene = shell_quote(source_path("scenes/cornell_box.obj"));
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--eps -1", "--eps"},
      {"--eps 0", "--eps"},
      {"--min-area 2", "--min-area"},
      {"--max-iterations 0", "--max-iterations"},
      {"--size 0x0", "--size"},
      {"--size 12", "--size"},
      {"--camera 0,0,0,0,0,1,0,0,0,40", "--camera"},
      {"--camera 1,2,3", "--camera"},
      {"--threads 0", "--threads"},
      {"--rays 0", "--rays"},
      {"--method hsa91 --precision mpfr:128", "--precision"},
      {"--method vdhr --rays 4", "--rays"},
      {"--method vdhr --precision mpfr:8", "--precision"},
      {"--method vdhr --precision quad", "--precision"},
      {"--ff rays:16 --precision mpfr:64", "--precision"},
      {"--method vdhr --ff rays:0", "--ff"},
      {"--ff bogus", "--ff"},
      {"--method hsa91 --ff rays:16", "--ff"},
      {"--method vdhr --predicates sloppy", "--predicates"},
      {"--predicates inexact --ff rays:16", "--predicates"},
      {"--predicates inexact --precision mpfr:128", "--precision"},
      {"--method hsa91 --predicates inexact", "--predicates"},
      {"--method hsa91 --no-maxima", "--no-maxima"},
      {"--method hsa91 --no-discontinuities", "--no-discontinuities"},
      {"--method vdhr --tolerance 0", "--tolerance"},
  };
  for (const Case& c : cases) {
    RunResult r = run_cli("solve " + scene + " --quiet --out /nonexistent-dir-never-written " + c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
  }
  CHECK_FALSE(fs::exists("/nonexistent-dir-never-written"));
  RunResult missing = run_cli("solve /no/such.obj");
  CHECK(missing.status == 2);
  // An output folder that cannot be made (a file is in the way) is refused before any work
  RunResult blocked = run_cli("solve " + scene + " --quiet --out " + shell_quote(source_path("scenes/cornell_box.obj") + "/out"));
  INFO(blocked.err);
  CHECK(blocked.status == 2);
  CHECK(blocked.err.find("--out: cannot create the folder") != std::string::npos);
}

TEST_CASE("a scene's camera comment frames render.png, --camera overrides it, a malformed one is exit 2 at its line",
          "[cli][solve][camera]") {
  const fs::path dir = fs::temp_directory_path() / ("penumbra-camera-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(source_path("scenes/furnace_box.mtl"), dir / "furnace_box.mtl");
  const std::string furnace = slurp(source_path("scenes/furnace_box.obj"));
  // Two views inside the furnace box [0, 1]^3 (the smallest scene: a solve takes a fraction of a second)
  const std::string cam_a = "0.5,0.5,0.1,0.5,0.5,1,0,1,0,60", cam_b = "0.2,0.8,0.2,0.8,0.2,0.8,0,1,0,70";
  std::ofstream(dir / "with_camera.obj", std::ios::binary) << "# camera: " << cam_a << "\n" << furnace;
  // The malformed comment on the line after the last of the file
  const int bad_line = static_cast<int>(std::count(furnace.begin(), furnace.end(), '\n')) + 1;
  std::ofstream(dir / "bad_camera.obj", std::ios::binary) << furnace << "# camera: 1,2,3\n";

  // A quick solve (coarse elements, one iteration): only the camera matters here
  auto render_png = [&](const fs::path& scene, const std::string& camera, const std::string& name) {
    const fs::path out = dir / name;
    RunResult r = run_cli("solve " + shell_quote(scene.string()) + " --out " + shell_quote(out.string()) +
                          " --method hsa91 --min-area 0.02 --max-iterations 1 --size 32x32 --quiet" +
                          (camera.empty() ? "" : " --camera " + camera));
    INFO(r.err);
    REQUIRE(r.status == 0);
    return slurp(out / "render.png");
  };
  const std::string file_camera = render_png(dir / "with_camera.obj", "", "file");
  CHECK(file_camera == render_png(source_path("scenes/furnace_box.obj"), cam_a, "flag_a"));
  const std::string overridden = render_png(dir / "with_camera.obj", cam_b, "override");
  CHECK(overridden == render_png(source_path("scenes/furnace_box.obj"), cam_b, "flag_b"));
  CHECK(overridden != file_camera);

  // Bad input: check and solve both name the file and line, exit 2, and solve writes nothing
  const std::string where = (dir / "bad_camera.obj").string() + ":" + std::to_string(bad_line) + ":1:";
  RunResult check = run_cli("check " + shell_quote((dir / "bad_camera.obj").string()));
  INFO(check.err);
  CHECK(check.status == 2);
  CHECK(check.err.find(where) != std::string::npos);
  CHECK(check.err.find("[bad_camera]") != std::string::npos);
  RunResult solve = run_cli("solve " + shell_quote((dir / "bad_camera.obj").string()) + " --quiet --out " +
                            shell_quote((dir / "never").string()));
  INFO(solve.err);
  CHECK(solve.status == 2);
  CHECK(solve.err.find(where) != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "never"));
  fs::remove_all(dir);
}
