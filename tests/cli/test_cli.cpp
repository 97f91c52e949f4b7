// The command line as a user meets it: help, version, exit codes (DESIGN.md sec. 5).
#include "support/run.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <map>

using namespace penumbra::test;

TEST_CASE("help and version", "[cli]") {
  RunResult help = run_cli("--help");
  CHECK(help.status == 0);
  for (const char* sub : {"check", "solve", "ff", "skeleton", "bench"}) CHECK(help.out.find(sub) != std::string::npos);
  RunResult version = run_cli("--version");
  CHECK(version.status == 0);
  CHECK(version.out.find("penumbra 0.") == 0);
  CHECK(run_cli("check --help").status == 0);
  CHECK(run_cli("solve --help").out.find("--precision") != std::string::npos);
}

TEST_CASE("usage errors exit 2", "[cli]") {
  CHECK(run_cli("").status == 2);
  CHECK(run_cli("frobnicate").status == 2);
  CHECK(run_cli("check").status == 2);
  CHECK(run_cli("check a.obj --no-such-option").status == 2);
  CHECK(run_cli("solve x.obj --method nonsense").status == 2);
}

TEST_CASE("skeleton --check: exit 0 when consistent, 3 with each violation named", "[cli][skeleton]") {
  std::string scene = source_path("degenerate_scenes/edge_on_plane.obj");
  RunResult good = run_cli("skeleton --check " + scene);
  CHECK(good.status == 0);
  CHECK(good.out.find("check    0 violations") != std::string::npos);
  // The same links with the predicates decided in double break (what exactness buys)
  RunResult loose = run_cli("skeleton --check --predicates inexact " + scene);
  CHECK(loose.status == 3);
  CHECK(loose.err.find("edge_on_plane.obj: vertex ") != std::string::npos);
  RunResult bad = run_cli("skeleton --predicates sloppy " + scene);
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--predicates") != std::string::npos);
  // Progress goes to stderr only for phases over a second, and never with --quiet
  RunResult quiet = run_cli("skeleton --quiet --json " + scene);
  CHECK(quiet.status == 0);
  CHECK(quiet.err.empty());
}

TEST_CASE("check on the Cornell box", "[cli][cornell]") {
  std::string scene = source_path("scenes/cornell_box.obj");
  RunResult text = run_cli("check " + scene);
  CHECK(text.status == 0);
  CHECK(text.out.find("errors     0") != std::string::npos);
  CHECK(text.out.find("overlap, coplanar, same facing") != std::string::npos);
  CHECK(text.out.find("[non_planar]") != std::string::npos);

  RunResult json = run_cli("check --json " + scene);
  REQUIRE(json.status == 0);
  auto j = nlohmann::json::parse(json.out);
  CHECK(j["errors"] == 0);
  CHECK(j["faces"] == 16);
  CHECK(j["polygons"] == 17);
  CHECK(j["split_faces"] == 1);
  CHECK(j["contacts"].size() == 9);
  CHECK(j["degeneracies"]["touching"] == 9);

  auto dir = std::filesystem::temp_directory_path() / ("penumbra-cli-" + std::to_string(::getpid()));
  RunResult out = run_cli("check --quiet --out " + dir.string() + " " + scene);
  CHECK(out.status == 0);
  CHECK(out.out.empty());
  auto report = nlohmann::json::parse(slurp(dir / "report.json"));
  CHECK(report["method"] == "check");
  CHECK(report["counts"]["polygons"] == 17);
  CHECK(report["degeneracies"]["touching"] == 9);
  std::filesystem::remove_all(dir);
}

TEST_CASE("events: the light's events on the Cornell box floor as JSON, and usage errors", "[cli][events]") {
  std::string scene = source_path("scenes/cornell_box.obj");
  RunResult r = run_cli("events " + scene + " --source 1 --receiver 0 --json");
  REQUIRE(r.status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["source"] == 1);
  CHECK(j["receiver"] == 0);
  CHECK(j["facing"] == true);
  const double tolerance = j["polyline_tolerance"];
  CHECK(tolerance > 0);
  std::map<std::string, int> kinds;
  int conics = 0;
  for (const auto& e : j["events"]) {
    ++kinds[e["kind"].get<std::string>()];
    CHECK(e["ends"].size() == 2);
    for (const auto& end : e["ends"]) {
      CHECK(!end["exact"].get<std::string>().empty());
      CHECK(end["at"][1] == 0.0); // on the floor's plane y = 0
    }
    CHECK(e["polyline_bound"].get<double>() <= tolerance);
    if (e["shape"] == "conic") {
      ++conics;
      CHECK(e["conic"].size() == 6);
      CHECK(e["polyline_vertices"].get<int>() >= 2);
    }
    CHECK(!e["generators"].empty());
  }
  CHECK(kinds["light_boundary"] > 0);
  CHECK(kinds["umbra_boundary"] > 0);
  CHECK(kinds["penumbra_interior"] > 0);
  CHECK(conics > 0);
  RunResult text = run_cli("events " + scene + " --source 1 --receiver 0");
  CHECK(text.status == 0);
  CHECK(text.out.find("source 1 -> receiver 0: ") == 0);

  RunResult no_polygon = run_cli("events " + scene + " --source 99 --receiver 0");
  CHECK(no_polygon.status == 2);
  CHECK(no_polygon.err.find("no polygon numbered 99") != std::string::npos);
  CHECK(run_cli("events " + scene + " --source 1 --receiver 1").status == 2);
  for (const char* bad : {"0", "-1", "2", "nan"}) {
    RunResult t = run_cli("events " + scene + " --source 1 --receiver 0 --polyline-tolerance " + bad);
    INFO(bad);
    CHECK(t.status == 2);
    CHECK(t.err.find("--polyline-tolerance") != std::string::npos);
  }
  CHECK(run_cli("events " + scene + " --receiver 0").status == 2);
  CHECK(run_cli("events /no/such/file.obj --source 1 --receiver 0").status == 2);
}
