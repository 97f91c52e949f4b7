// `penumbra reference` as a user meets it: JSON lines or one document, the same numbers for any
// thread count, export-reference's CSV accepted, and every kind of bad input named with exit 2.
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace penumbra::test;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("penumbra-reference-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path p = scratch(name);
  std::ofstream out(p, std::ios::binary);
  out << text;
  return p;
}

/// An emitter [0,1]² at z = 1 facing down (polygon 0) over a receiver [-1,2]² at z = 0 facing up
/// (polygon 1), and a receiver tilted by 3-4-5 (polygon 2) whose points are not doubles.
fs::path scene() {
  write("m.mtl", "newmtl light\nKd 0 0 0\nKe 1 1 1\nnewmtl white\nKd 0.5 0.5 0.5\n");
  return write("scene.obj", "mtllib m.mtl\nusemtl light\nv 0 0 1\nv 0 1 1\nv 1 1 1\nv 1 0 1\nf 1 2 3 4\n"
                            "usemtl white\nv -1 -1 0\nv 2 -1 0\nv 2 2 0\nv -1 2 0\nf 5 6 7 8\n"
                            "v 3 0 0\nv 3 1 0\nv 3.6 1 0.8\nv 3.6 0 0.8\nf 9 10 11 12\n");
}

std::string scene_arg() { return shell_quote(scene().string()); }

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

/// The output lines without their timings.
std::vector<nlohmann::json> untimed(const std::string& out) {
  std::vector<nlohmann::json> lines = json_lines(out);
  for (nlohmann::json& j : lines) j.erase("seconds");
  return lines;
}

} // namespace

TEST_CASE("reference prints one JSON line per point, the same for any thread count", "[reference][cli]") {
  fs::path points = write("points.csv", "x,y,z,nx,ny,nz\n0.5,0.5,0,0,0,1\n1.5,-0.5,0,0,0,1\n0.5,0.5,1,0,0,-1\n");
  const std::string args =
      "reference " + scene_arg() + " --points " + shell_quote(points.string()) + " --spp 300 --seed 9";
  RunResult one = run_cli(args + " --threads 1");
  RunResult two = run_cli(args + " --threads 2");
  INFO("stderr: " << one.err << two.err);
  REQUIRE(one.status == 0);
  REQUIRE(two.status == 0);
  std::vector<nlohmann::json> lines = json_lines(one.out);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0]["x"] == 0.5);
  CHECK(lines[0]["polygon"] == 1);
  CHECK(lines[0]["spp"] == 300);
  CHECK(lines[0]["radiance"].size() == 3);
  CHECK(lines[0]["stderr"][0].get<double>() > 0);
  CHECK(lines[0]["seconds"].is_number());
  CHECK(lines[2]["polygon"] == 0);
  CHECK(lines[2]["radiance"] == nlohmann::json::array({1.0, 1.0, 1.0})); // the emitter's own Ke
  CHECK(untimed(one.out) == untimed(two.out));
  CHECK(untimed(run_cli(args + " --threads 2 --seed 10").out) != untimed(one.out));

  // --json: one document with the options and the same points
  RunResult doc = run_cli(args + " --threads 2 --json");
  REQUIRE(doc.status == 0);
  nlohmann::json j = nlohmann::json::parse(doc.out);
  CHECK(j["schema_version"] == 1);
  CHECK(j["spp"] == 300);
  CHECK(j["seed"] == 9);
  REQUIRE(j["points"].size() == 3);
  j["points"][1].erase("seconds");
  CHECK(j["points"][1] == untimed(one.out)[1]);
}

TEST_CASE("reference reads export-reference's CSV, positions from its exact columns", "[reference][cli]") {
  // The point (31/10, 1/2, 2/15) of the tilted receiver (front normal (4/5, 0, -3/5)): its
  // rounded decimals lie off the polygon's plane, so only the exact columns place it on it
  fs::path points =
      write("exported.csv", "x,y,z,nx,ny,nz,r,g,b,polygon,exact_x,exact_y,exact_z\n"
                            "3.1000000000000001,0.5,0.13333333333333333,0.8,0,-0.6,0,0,0,2,31/10,1/2,2/15\n");
  RunResult r = run_cli("reference " + scene_arg() + " --points " + shell_quote(points.string()) + " --spp 10");
  INFO("stderr: " << r.err);
  REQUIRE(r.status == 0);
  std::vector<nlohmann::json> lines = json_lines(r.out);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0]["polygon"] == 2);
}

TEST_CASE("reference: bad input exits 2 naming the file, the line or the option", "[reference][cli]") {
  fs::path good = write("good.csv", "0.5,0.5,0,0,0,1\n");
  const std::string scene_and = "reference " + scene_arg() + " --points ";
  auto fails = [&](const std::string& args, const std::string& says) {
    RunResult r = run_cli(args);
    INFO(args << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(r.out.empty());
  };
  fails(scene_and + shell_quote(scratch("missing.csv").string()) + " --spp 10", "missing.csv");
  fs::path off = write("off.csv", "# x,y,z,nx,ny,nz\n0.5,0.5,0,0,0,1\n0.5,0.5,0.25,0,0,1\n");
  fails(scene_and + shell_quote(off.string()) + " --spp 10", "off.csv:3:1: error:");
  fs::path away = write("away.csv", "0.5,0.5,0,0,0,-1\n");
  fails(scene_and + shell_quote(away.string()) + " --spp 10", "away.csv:1:1: error:");
  fails(scene_and + shell_quote(good.string()) + " --spp 0", "--spp");
  fails(scene_and + shell_quote(good.string()) + " --spp 1000000001", "--spp");
  fails(scene_and + shell_quote(good.string()) + " --spp many", "--spp");
  fails(scene_and + shell_quote(good.string()) + " --spp 10 --threads 0", "--threads");
  fails(scene_and + shell_quote(good.string()) + " --spp 10 --threads 257", "--threads");
  fails("reference " + shell_quote(scratch("nothing.obj").string()) + " --points " + shell_quote(good.string()) +
            " --spp 10",
        "nothing.obj");
}
