// `penumbra export-reference`, `penumbra compare` and render.pfm as a user meets them, on small
// Cornell box solves (a few seconds each, shared by the test cases).
#include "penumbra/io/pfm.hpp"
#include "penumbra/io/ply_reader.hpp"
#include "penumbra/io/png_writer.hpp"
#include "penumbra/radiosity/tone_map.hpp"
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>

using namespace penumbra::test;
namespace fs = std::filesystem;

namespace {

fs::path work_dir() {
  static const fs::path dir = fs::temp_directory_path() / ("penumbra-compare-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// The Cornell box solved with hsa91 at this ε (fixed seed, coarse enough to be quick), once per run.
fs::path cornell_solution(const std::string& eps) {
  static std::map<std::string, fs::path> done;
  auto it = done.find(eps);
  if (it != done.end()) return it->second;
  const fs::path out = work_dir() / ("cornell-eps-" + eps);
  RunResult r =
      run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --out " + shell_quote(out.string()) +
              " --method hsa91 --eps " + eps + " --min-area 0.001 --max-iterations 6 --seed 3 --size 48x36 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  return done[eps] = out;
}

nlohmann::json compare_json(const fs::path& a, const fs::path& b, const std::string& extra = "") {
  RunResult r = run_cli("compare " + shell_quote(a.string()) + " " + shell_quote(b.string()) + " --json " + extra);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

} // namespace

TEST_CASE("compare of a solution with itself is 0 everywhere", "[cli][compare]") {
  const fs::path dir = cornell_solution("0.02");
  nlohmann::json j = compare_json(dir, dir);
  CHECK(j["schema_version"] == 1);
  CHECK(j["median"].get<double>() == 0);
  CHECK(j["p90"].get<double>() == 0);
  CHECK(j["max"].get<double>() == 0);
  CHECK(j["rmse"].get<double>() == 0);
  CHECK(j["above_jnd"].get<double>() == 0);
  CHECK(j["unmatched"].get<int>() == 0);
  CHECK(j["points"].get<int>() > 100);
  RunResult text = run_cli("compare " + shell_quote(dir.string()) + " " + shell_quote(dir.string()));
  CHECK(text.status == 0);
  CHECK(text.out.find("median 0, p90 0, max 0") != std::string::npos);
}

TEST_CASE("compare against coarser solves: the error falls as eps falls", "[cli][compare]") {
  const fs::path fine = cornell_solution("0.005"), mid = cornell_solution("0.02"), coarse = cornell_solution("0.08");
  const nlohmann::json to_mid = compare_json(fine, mid), to_coarse = compare_json(fine, coarse);
  INFO("mid " << to_mid.dump() << "\ncoarse " << to_coarse.dump());
  CHECK(to_mid["unmatched"].get<int>() == 0);
  CHECK(to_coarse["unmatched"].get<int>() == 0);
  CHECK(to_mid["median"].get<double>() > 0);
  CHECK(to_mid["median"].get<double>() < to_coarse["median"].get<double>());
  CHECK(to_mid["rmse"].get<double>() < to_coarse["rmse"].get<double>());

  // --tolerance gates: exit 4 above it, 0 at or below
  const std::string pair = shell_quote(fine.string()) + " " + shell_quote(coarse.string());
  const double median = to_coarse["median"].get<double>();
  CHECK(run_cli("compare " + pair + " --tolerance " + std::to_string(median / 2)).status == 4);
  CHECK(run_cli("compare " + pair + " --tolerance " + std::to_string(median * 2)).status == 0);
  // --out writes the reference coloured by error
  const fs::path out = work_dir() / "compare-out";
  CHECK(run_cli("compare " + pair + " --out " + shell_quote(out.string())).status == 0);
  const penumbra::RadianceMesh coloured = penumbra::read_radiance_ply((out / "compare.ply").string());
  CHECK(coloured.triangles.size() == penumbra::read_radiance_ply((fine / "solution.ply").string()).triangles.size());
}

TEST_CASE("export-reference writes the points, and compare reads them back", "[cli][compare][reference]") {
  const fs::path dir = cornell_solution("0.02");
  const fs::path csv = work_dir() / "ref.csv", json = work_dir() / "ref.json";
  RunResult r = run_cli("export-reference " + shell_quote(dir.string()) + " --points 500 --seed 4 --out " +
                        shell_quote(csv.string()));
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string text = slurp(csv);
  CHECK(text.substr(0, text.find('\n')) == "x,y,z,nx,ny,nz,r,g,b,polygon,exact_x,exact_y,exact_z");
  REQUIRE(run_cli("export-reference " + shell_quote(dir.string()) + " --points 500 --seed 4 --out " +
                  shell_quote(json.string()))
              .status == 0);
  nlohmann::json j = nlohmann::json::parse(slurp(json));
  CHECK(j["method"] == "hsa91");
  CHECK(j["tolerance"].is_number());
  CHECK(static_cast<long>(j["points"].size()) == std::count(text.begin(), text.end(), '\n') - 1);
  std::size_t vertices = 0;
  for (const auto& p : j["points"]) vertices += p["original_vertex"].get<bool>();
  CHECK(j["points"].size() == 500 + vertices);

  // The export against its solution, both ways: the same radiance at the same points
  nlohmann::json back = compare_json(csv, dir);
  CHECK(back["unmatched"].get<int>() == 0);
  CHECK(back["max"].get<double>() < 1e-9);
  CHECK(back["above_jnd"].is_null()); // no adaptation for a CSV reference unless given
  CHECK(compare_json(csv, dir, "--adaptation 20")["above_jnd"].get<double>() == 0);
  CHECK(compare_json(dir, csv)["points"].get<int>() > 0);
}

TEST_CASE("compare of hand-made CSVs prints the figures computed by hand", "[cli][compare]") {
  // Reference Y = 2 at ten points; other 2 (1 + k/100): errors k/100, k = 0..9
  std::string ref = "x,y,z,r,g,b\n", other = "x,y,z,r,g,b\n";
  for (int k = 0; k < 10; ++k) {
    const std::string v = (2 * k < 10 ? "2.0" : "2.") + std::to_string(2 * k); // 2 + 0.02 k
    ref += std::to_string(k) + ",0,0,2,2,2\n";
    other += std::to_string(k) + ",0,0," + v + "," + v + "," + v + "\n";
  }
  write(work_dir() / "hand_ref.csv", ref);
  write(work_dir() / "hand_other.csv", other);
  // Adaptation 50 cd/m2 makes Ward's ratio 1 (L_wa = L_dmax / 2), sf = 1/100 per cd/m2, so the
  // JND is ΔY = 0.02 / (0.01 · 179) = 0.01117: the differences 0.02k exceed it for k >= 1
  nlohmann::json j = compare_json(work_dir() / "hand_ref.csv", work_dir() / "hand_other.csv", "--adaptation 50");
  CHECK(j["points"].get<int>() == 10);
  CHECK(j["median"].get<double>() == Approx(0.04));
  CHECK(j["p90"].get<double>() == Approx(0.08));
  CHECK(j["max"].get<double>() == Approx(0.09));
  CHECK(j["rmse"].get<double>() == Approx(std::sqrt(4 * 285e-4 / 10)));
  CHECK(j["above_jnd"].get<double>() == Approx(0.9));
}

TEST_CASE("compare refuses bad input with exit 2 naming file and line", "[cli][compare]") {
  const fs::path d = work_dir();
  write(d / "noradiance.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n0 0 0\n");
  write(d / "nan.csv", "x,y,z,r,g,b\n0,0,0,1,1,1\n0,0,0,NaN,1,1\n");
  write(d / "short.csv", "x,y,z,r,g,b\n0,0,0,1,1,1\n0,0,0,1\n");
  write(d / "good.csv", "x,y,z,r,g,b\n0,0,0,1,1,1\n");
  const std::string good = shell_quote((d / "good.csv").string());
  struct Case {
    std::string file, where;
  } cases[] = {
      {(d / "noradiance.ply").string(), "noradiance.ply:3:"},
      {(d / "nan.csv").string(), "nan.csv:3:"},
      {(d / "short.csv").string(), "short.csv:3:"},
      {(d / "missing.csv").string(), "missing.csv: error"},
  };
  for (const Case& c : cases) {
    for (const std::string& args : {shell_quote(c.file) + " " + good, good + " " + shell_quote(c.file)}) {
      RunResult r = run_cli("compare " + args);
      INFO(args << "\n" << r.err);
      CHECK(r.status == 2);
      CHECK(r.err.find(c.where) != std::string::npos);
    }
  }
  // Two solutions of different scenes: the Cornell box and the furnace box
  const fs::path furnace = d / "furnace";
  REQUIRE(run_cli("solve " + shell_quote(source_path("scenes/furnace_box.obj")) + " --out " +
                  shell_quote(furnace.string()) + " --method hsa91 --eps 0.1 --max-iterations 2 --size 8x8 --quiet")
              .status == 0);
  RunResult r =
      run_cli("compare " + shell_quote(cornell_solution("0.02").string()) + " " + shell_quote(furnace.string()));
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("furnace/solution.ply") != std::string::npos);
  CHECK(r.err.find("not a solution of the same scene") != std::string::npos);
  CHECK(run_cli("compare " + good + " " + good + " --tolerance -1").status == 2);
  CHECK(run_cli("export-reference " + shell_quote(furnace.string()) + " --points 3 --out x.txt").status == 2);
}

TEST_CASE("solve writes render.pfm: the linear radiance behind render.png", "[cli][solve][pfm]") {
  const fs::path dir = cornell_solution("0.02");
  const penumbra::FloatImage pfm = penumbra::read_pfm(dir / "render.pfm");
  const penumbra::Image8 png = penumbra::read_png(dir / "render.png");
  REQUIRE(pfm.width == 48);
  REQUIRE(pfm.height == 36);
  REQUIRE(png.width == pfm.width);
  REQUIRE(png.height == pfm.height);
  nlohmann::json report = nlohmann::json::parse(slurp(dir / "report.json"));
  const penumbra::ToneMap tone(report["tone_map"]["world_adaptation_cd_m2"].get<double>());
  int worst = 0;
  bool lit = false;
  for (int y = 0; y < pfm.height; ++y)
    for (int x = 0; x < pfm.width; ++x) {
      const auto& p = pfm.at(x, y);
      const penumbra::Rgb shown = tone.display({p[0], p[1], p[2]});
      for (std::size_t c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(int(penumbra::encode_srgb(shown[c])) - int(png.pixel(x, y)[c])));
        lit = lit || p[c] > 0;
      }
    }
  CHECK(worst <= 1);
  CHECK(lit);
  // solution.ply carries each face's hierarchy level, some subdivided
  const penumbra::RadianceMesh mesh = penumbra::read_radiance_ply((dir / "solution.ply").string());
  REQUIRE(mesh.triangle_level.size() == mesh.triangles.size());
  CHECK(*std::max_element(mesh.triangle_level.begin(), mesh.triangle_level.end()) > 0);
}
