// `penumbra ff` and `penumbra bench ff` as a user meets them: values against closed forms, the
// methods agreeing, JSON lines, and every kind of bad argument named with exit code 2.
#include "formfactor/closed_forms.hpp"
#include "support/build_kind.hpp"
#include "support/run.hpp"

#include "penumbra/scene/furnished_room.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace penumbra::test;
namespace fs = std::filesystem;

namespace {

/// A scratch folder for files a test writes.
fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("penumbra-ff-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Source [0,2]×[0,1] at z = 1 facing down (polygon 0), and optionally a blocker [1/4,3/4]² at z = 1/2.
fs::path rectangle_scene(bool blocker) {
  fs::path obj = scratch(blocker ? "blocked.obj" : "open.obj");
  write(obj.parent_path() / "m.mtl", "newmtl light\nKd 0 0 0\nKe 1 1 1\nnewmtl white\nKd 0.5 0.5 0.5\n");
  std::string text = "mtllib m.mtl\nusemtl light\nv 0 0 1\nv 0 1 1\nv 2 1 1\nv 2 0 1\nf 1 2 3 4\n";
  if (blocker) text += "usemtl white\nv 0.25 0.25 0.5\nv 0.75 0.25 0.5\nv 0.75 0.75 0.5\nv 0.25 0.75 0.5\nf 5 6 7 8\n";
  write(obj, text);
  return obj;
}

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

nlohmann::json ff_one(const std::string& args) {
  RunResult r = run_cli("ff " + args);
  INFO("stderr: " << r.err);
  REQUIRE(r.status == 0);
  std::vector<nlohmann::json> lines = json_lines(r.out);
  REQUIRE(lines.size() == 1);
  return lines[0];
}

} // namespace

TEST_CASE("ff: a point under a rectangle's corner matches Howell's closed form", "[cli][ff]") {
  fs::path obj = rectangle_scene(false);
  // Element at the origin, normal +z, rectangle [0,2]x[0,1] at height 1: A = 2, B = 1
  double expected = parallel_corner(2.0, 1.0);
  for (const char* method : {"exact", "unoccluded"}) {
    nlohmann::json j = ff_one(shell_quote(obj.string()) + " --source 0 --at 0,0,0 --normal 0,0,1 --method " + method);
    CHECK(j["method"] == method);
    CHECK(j["ff"].get<double>() == Approx(expected).epsilon(1e-12));
    CHECK(j["seconds"].get<double>() >= 0);
  }
  nlohmann::json exact = ff_one(shell_quote(obj.string()) + " --source 0 --at 0,0,0 --normal 0,0,1");
  CHECK(exact["region_vertices"] == 4);
  CHECK(exact["vertex_kinds"]["source_vertex"] == 4);
  CHECK(exact["blockers"] == 0);
  // The normal need not be unit
  CHECK(ff_one(shell_quote(obj.string()) + " --source 0 --at 0,0,0 --normal 0,0,7")["ff"].get<double>() ==
        Approx(expected).epsilon(1e-12));
}

TEST_CASE("ff: a centred blocker removes its shadow, computed by hand", "[cli][ff]") {
  fs::path obj = rectangle_scene(true);
  // From (1/2,1/2,0) the blocker [1/4,3/4]² at z = 1/2 projects onto z = 1 as [0,1]² (scale 2 about
  // the point): visible = [0,2]×[0,1] minus [0,1]×[0,1] = [1,2]×[0,1]
  double expected = parallel_rectangle(0.5, 0.5, 1, 2, 0, 1, 1);
  nlohmann::json j = ff_one(shell_quote(obj.string()) + " --source 0 --at 0.5,0.5,0 --normal 0,0,1");
  CHECK(j["ff"].get<double>() == Approx(expected).epsilon(1e-12));
  CHECK(j["blockers"] == 1);
  double open = parallel_rectangle(0.5, 0.5, 0, 2, 0, 1, 1);
  CHECK(ff_one(shell_quote(obj.string()) + " --source 0 --at 0.5,0.5,0 --normal 0,0,1 --method unoccluded")["ff"]
            .get<double>() == Approx(open).epsilon(1e-12));
  // Rays converge on the exact value (10^5 stratified samples: error well below 1%)
  nlohmann::json rays = ff_one(shell_quote(obj.string()) + " --source 0 --at 0.5,0.5,0 --normal 0,0,1 --method rays:100000 --seed 5");
  CHECK(rays["ff"].get<double>() == Approx(expected).epsilon(1e-2));
  CHECK(rays["rays"] == 100000);
  CHECK(rays["blocked"].get<int>() > 0);
}

TEST_CASE("ff: MPFR precision reports its digits and its difference from double", "[cli][ff]") {
  fs::path obj = rectangle_scene(true);
  nlohmann::json d = ff_one(shell_quote(obj.string()) + " --source 0 --at 0.5,0.5,0 --normal 0,0,1");
  nlohmann::json m = ff_one(shell_quote(obj.string()) + " --source 0 --at 0.5,0.5,0 --normal 0,0,1 --precision mpfr:256");
  CHECK(m["precision"] == "mpfr:256");
  CHECK(m["ff_digits"].get<std::string>().size() > 60);
  CHECK(std::abs(m["difference_from_double"].get<double>()) < 1e-15);
  CHECK(m["ff"].get<double>() == Approx(d["ff"].get<double>()).epsilon(1e-14));
}

TEST_CASE("ff: --points answers one JSON line per row, in order", "[cli][ff]") {
  fs::path obj = rectangle_scene(false);
  fs::path csv = scratch("points.csv");
  write(csv, "x,y,z,nx,ny,nz\n0,0,0,0,0,1\n# a comment\n\n2,1,0,0,0,1\n1,0.5,-1,0,0,1\n");
  RunResult r = run_cli("ff " + shell_quote(obj.string()) + " --source 0 --points " + shell_quote(csv.string()));
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::vector<nlohmann::json> lines = json_lines(r.out);
  REQUIRE(lines.size() == 3);
  // By symmetry, the opposite corner sees the same form factor; the point at z = -1 sees the
  // rectangle at distance 2: four corner rectangles of (1, 1/2) at height 2
  CHECK(lines[0]["ff"].get<double>() == Approx(parallel_corner(2.0, 1.0)).epsilon(1e-12));
  CHECK(lines[1]["ff"].get<double>() == Approx(parallel_corner(2.0, 1.0)).epsilon(1e-12));
  CHECK(lines[2]["ff"].get<double>() == Approx(4 * parallel_corner(0.5, 0.25)).epsilon(1e-12));
}

TEST_CASE("ff: bad arguments name the problem and exit 2", "[cli][ff]") {
  fs::path obj = rectangle_scene(false);
  std::string scene = shell_quote(obj.string());
  fs::path bad_csv = scratch("bad.csv");
  write(bad_csv, "0,0,0,0,0,1\n1,2,3,0,0\n4,5,6,0,0,0\n7,8,nan,0,0,1\n");
  fs::path empty_csv = scratch("empty.csv");
  write(empty_csv, "# nothing\n");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--source 7 --at 0,0,0 --normal 0,0,1", "no polygon numbered 7"},
      {"--source 0 --at 0,0 --normal 0,0,1", "--at"},
      {"--source 0 --at 0,0,x --normal 0,0,1", "not a decimal number"},
      {"--source 0 --at 0,0,inf --normal 0,0,1", "infinite"},
      {"--source 0 --at 0,0,1e400 --normal 0,0,1", "beyond the range of a double"},
      {"--source 0 --at 0,0,0 --normal 0,0,0", "the normal is zero"},
      {"--source 0 --at 0,0,0", "--at and --normal go together"},
      {"--source 0", "give either --at and --normal, or --points"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --points " + shell_quote(bad_csv.string()), "give either"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --method rays:0", "--method"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --method bogus", "--method"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --precision mpfr:1", "--precision"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --precision quad", "--precision"},
      {"--source 0 --at 0,0,0 --normal 0,0,1 --method rays:10 --precision mpfr:128", "double only"},
      {"--source 0 --points " + shell_quote(bad_csv.string()), bad_csv.string() + ":2:1: error"},
      {"--source 0 --points " + shell_quote(bad_csv.string()), bad_csv.string() + ":3:1: error: the normal"},
      {"--source 0 --points " + shell_quote(bad_csv.string()), bad_csv.string() + ":4:1: error"},
      {"--source 0 --points " + shell_quote(empty_csv.string()), "no point rows"},
      {"--source 0 --points /no/such/file.csv", "cannot read"},
      {"--source x --at 0,0,0 --normal 0,0,1", "--source"},
  };
  for (const Case& c : cases) {
    RunResult r = run_cli("ff " + scene + " " + c.args);
    INFO("ff " << c.args << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(c.message) != std::string::npos);
  }
  RunResult missing = run_cli("ff /no/such/scene.obj --source 0 --at 0,0,0 --normal 0,0,1");
  CHECK(missing.status == 2);
  CHECK(missing.err.find("[unreadable_file]") != std::string::npos);
}

TEST_CASE("ff --method skeleton agrees with --method exact", "[cli][ff][skeleton]") {
  // The Cornell box: a floor point in the tall block's penumbra, one in full light, a floor corner: the
  // skeleton's region and the exact clipping region give the same form factor.
  std::string scene = source_path("scenes/cornell_box.obj");
  for (const char* at : {"--at 350,0,250 --normal 0,1,0", "--at 400,0,100 --normal 0,1,0", "--at 556,0,559.2 --normal -1,0,0"}) {
    RunResult exact = run_cli("ff " + scene + " --source 1 " + at + " --method exact");
    RunResult skel = run_cli("ff " + scene + " --source 1 " + at + " --method skeleton");
    INFO(at << "\n" << exact.err << skel.err);
    REQUIRE(exact.status == 0);
    REQUIRE(skel.status == 0);
    nlohmann::json a = nlohmann::json::parse(exact.out), b = nlohmann::json::parse(skel.out);
    CHECK(b["method"] == "skeleton");
    CHECK(b["ff"].get<double>() == Approx(a["ff"].get<double>()).margin(1e-12));
    CHECK(b["region_vertices"] == a["region_vertices"]);
    CHECK(b.contains("arcs"));
  }
}

TEST_CASE("bench ff writes its table, CSV and plot, rays converge", "[cli][ff][bench]") {
  fs::path out = scratch("bench");
  RunResult r = run_cli("bench ff --points 6 --json --out " + shell_quote(out.string()));
  INFO(r.err);
  REQUIRE(r.status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["receivers"] == 6);
  CHECK(fs::exists(out / "bench_ff.csv"));
  CHECK(fs::exists(out / "bench_ff_error_vs_time.svg"));
  std::map<std::string, double> error;
  for (const nlohmann::json& m : j["methods"]) error[m["method"].get<std::string>()] = m["mean_rel_error"].get<double>();
  CHECK(error.at("rays:4") > error.at("rays:10000"));
  CHECK(error.at("rays:10000") < 0.01);
  CHECK(j["max_abs_difference_double_vs_mpfr256"].get<double>() < 1e-15);
  CHECK(run_cli("bench nonsense").status == 2);
}

TEST_CASE("bench skeleton: replicated rooms, no violations, exact copies", "[cli][skeleton][bench]") {
  fs::path out = scratch("bench_skeleton");
  // The furnished room's two copies take close to the CLI runner's 60 s limit on a busy machine (and
  // minutes under ASan): the bench replicates a small closed scene here; docs/results.md has the rooms
  std::string unit = " --scene " + shell_quote(source_path("degenerate_scenes/box_in_box.obj"));
  RunResult r = run_cli("bench skeleton --copies 1,2 --json --out " + shell_quote(out.string()) + unit);
  INFO(r.err);
  REQUIRE(r.status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.size() == 2u);
  CHECK(fs::exists(out / "bench_skeleton.csv"));
  CHECK(fs::exists(out / "bench_skeleton_memory.svg"));
  // Two disjoint copies: exactly twice the polygons, vertices and edges
  for (const char* k : {"polygons", "vertices", "edges"}) CHECK(j[1][k].get<int>() == 2 * j[0][k].get<int>());
  // The embedded room is the file
  CHECK(std::string(penumbra::furnished_room_obj_text()) == slurp(source_path("scenes/furnished_room.obj")));
  CHECK(std::string(penumbra::furnished_room_mtl_text()) == slurp(source_path("scenes/furnished_room.mtl")));
  penumbra::Scene four = penumbra::replicate(penumbra::furnished_room(), 4, penumbra::Vector_3{5, 0, 0});
  CHECK(four.is_valid());
  CHECK(four.polygons.size() == 4 * penumbra::furnished_room().polygons.size());
  for (const nlohmann::json& row : j) {
    CHECK(row["violations"] == 0);
    CHECK(row["ev_arcs"].get<int>() > 0);
    CHECK(row["arcs"]["total"].get<int>() > 0);
    // Inexact nodes against exact ones: |A \ B| - |B \ A| = |A| - |B| for multisets
    const nlohmann::json& in = row["inexact"];
    CHECK(in["nodes_missing"].get<long>() - in["nodes_extra"].get<long>() ==
          row["nodes"].get<long>() - in["nodes"].get<long>());
    CHECK(in["node_seconds"].get<double>() > 0);
  }
  // One copy: the same nodes as `penumbra skeleton` finds in the file
  RunResult sk = run_cli("skeleton --json " + shell_quote(source_path("degenerate_scenes/box_in_box.obj")));
  REQUIRE(sk.status == 0);
  nlohmann::json skj = nlohmann::json::parse(sk.out);
  CHECK(skj["nodes"]["total"] == j[0]["nodes"]);
  CHECK(skj["arcs"]["total"] == j[0]["arcs"]["total"]);
  CHECK(skj["arcs"]["by_type"]["EV"] == j[0]["arcs"]["EV"]);
  for (const char* bad : {"0", "1,x", "", "65"}) {
    RunResult b = run_cli(std::string("bench skeleton --copies '") + bad + "' --out " + shell_quote(out.string()));
    INFO(bad << ": " << b.err);
    CHECK(b.status == 2);
    CHECK(b.err.find("--copies") != std::string::npos);
  }
}

TEST_CASE("bench predicates: every family on both scenes, the filter never wrong", "[cli][bench][predicates]") {
  // The bench exits 1 if a filtered sign differs from the exact one; each row's calls are the
  // scene's own queries: orientation is every (vertex, face) pair, plucker_side every edge pair
  RunResult r = run_cli("bench predicates --json --quiet");
  REQUIRE(r.status == 0);
  CHECK(r.err.empty());
  std::istringstream lines(r.out);
  std::map<std::string, nlohmann::json> rows;
  for (std::string line; std::getline(lines, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    rows[j["scene"].get<std::string>() + "/" + j["family"].get<std::string>()] = j;
  }
  CHECK(rows.size() == 8);
  // The Cornell box: 28 vertices and 17 faces, 41 edges
  CHECK(rows["cornell_box/orientation"]["calls"] == 28 * 17);
  CHECK(rows["cornell_box/plucker_side"]["calls"] == 41 * 40 / 2);
  for (const auto& [name, j] : rows) {
    INFO(name);
    CHECK(j["exact_ns"].get<double>() >= 0);
    CHECK(j["inexact_wrong"].get<long>() >= 0);
    if (j["filtered_ns"].is_null()) continue;
    CHECK(j["filter_undecided"].get<double>() >= 0);
    CHECK(j["filter_undecided"].get<double>() <= 1);
  }
  CHECK(rows["cornell_box/tangency"]["filtered_ns"].is_null()); // no filter for tangency
  CHECK(run_cli("bench predicates --scene /no/such/scene.obj").status == 2);
}
