// `penumbra solve` as a user meets it: the four output files, the report's fields, and bad options.
#include "penumbra/io/png_writer.hpp"
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

using namespace penumbra::test;
namespace fs = std::filesystem;

TEST_CASE("solve writes solution.ply, report.json, render.png on the Cornell box", "[cli][solve][cornell]") {
  fs::path out = fs::temp_directory_path() / ("penumbra-solve-test-" + std::to_string(::getpid()));
  RunResult r = run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --out " + shell_quote(out.string()) +
                        " --min-area 0.003 --size 64x48 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"solution.ply", "report.json", "render.png", "render_mesh.png"}) CHECK(fs::exists(out / f));
  nlohmann::json j = nlohmann::json::parse(slurp(out / "report.json"));
  CHECK(j["method"] == "hsa91");
  CHECK(j["counts"]["leaf_triangles"].get<int>() > 17);
  CHECK(j["counts"]["iterations"].get<int>() >= 2);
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
      {"--precision mpfr:128", "--precision"},
      {"--method vdhr", "not built yet"},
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
}
