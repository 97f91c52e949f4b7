// penumbra reference SCENE --points FILE.csv --spp N [--seed S] [--threads T] [--json]
// Path-traced radiance at points, with its standard error: the independent ground truth
// (DESIGN.md sec. 5; render/path_tracer.hpp). One JSON object per point, one line each, or with
// --json one document.
#include "commands.hpp"

#include "penumbra/io/points_csv.hpp"
#include "penumbra/render/path_tracer.hpp"
#include "penumbra/scene/load.hpp"
#include "penumbra/scene/point_location.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

namespace penumbra::cli {

namespace {

struct ReferenceOptions {
  std::string scene, points;
  std::int64_t spp = 0;
  std::uint64_t seed = 0;
  int threads = 2;
  bool json = false, two_sided = false;
};

constexpr std::int64_t max_spp = 1000000000;
constexpr int max_threads = 256;

nlohmann::ordered_json rgb(const Rgb& c) { return nlohmann::ordered_json::array({c[0], c[1], c[2]}); }

/// The polygon each point lies on, by index into Scene::polygons. Throws InputError naming the
/// CSV row of every point on no polygon, or only on polygons facing away from its normal.
std::vector<RadianceQuery> locate(const Scene& scene, const std::vector<CsvPoint>& rows) {
  std::vector<RadianceQuery> queries;
  std::vector<Diagnostic> problems;
  for (const CsvPoint& row : rows) {
    const PointLocation at = locate_point(scene, row.p, row.n);
    switch (at.kind) {
    case PointLocation::Kind::on_front:
      queries.push_back({row.p, at.polygon});
      continue;
    case PointLocation::Kind::facing_away:
      problems.push_back({Severity::error, "point_facing_away", row.loc,
                          "the point " + to_string(row.p) +
                              " lies only on polygons whose front faces away from its normal (nx, ny, nz)"});
      break;
    case PointLocation::Kind::off_surface:
      problems.push_back({Severity::error, "point_off_surface", row.loc,
                          "the point " + to_string(row.p) + " lies on no polygon of the scene (exactly)"});
      break;
    }
    if (problems.size() >= 20) break;
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return queries;
}

nlohmann::ordered_json describe(const Scene& scene, const RadianceQuery& q, const RadianceEstimate& e) {
  nlohmann::ordered_json j;
  j["x"] = to_real(q.p.x);
  j["y"] = to_real(q.p.y);
  j["z"] = to_real(q.p.z);
  j["polygon"] = scene.polygons[static_cast<std::size_t>(q.polygon)].number;
  j["radiance"] = rgb(e.mean);
  j["stderr"] = rgb(e.std_error);
  j["spp"] = e.paths;
  j["seconds"] = e.seconds;
  return j;
}

int run_reference(const ReferenceOptions& o) {
  // Check the options before loading anything
  if (o.spp < 1 || o.spp > max_spp)
    bad_option("reference", "--spp", std::to_string(o.spp) + " is not in 1..10^9 (paths per point)");
  if (o.threads < 1 || o.threads > max_threads)
    bad_option("reference", "--threads", std::to_string(o.threads) + " is not in 1..256");

  // Load, locate the points, trace
  const auto start = std::chrono::steady_clock::now();
  const std::vector<CsvPoint> rows = read_points_csv(o.points);
  Scene scene = load_scene(o.scene, LoadOptions{o.two_sided});
  const std::vector<RadianceQuery> queries = locate(scene, rows);
  const PathTracer tracer(scene);
  const std::vector<RadianceEstimate> estimates = tracer.radiance(queries, o.spp, o.seed, o.threads);

  // Write, in the order of the file
  if (!o.json) {
    for (std::size_t k = 0; k < queries.size(); ++k)
      std::cout << describe(scene, queries[k], estimates[k]).dump() << '\n';
    return ok;
  }
  nlohmann::ordered_json doc;
  doc["schema_version"] = 1;
  doc["scene"] = o.scene;
  doc["points_file"] = o.points;
  doc["spp"] = o.spp;
  doc["seed"] = o.seed;
  doc["threads"] = o.threads;
  doc["estimator"] = "path tracing: next-event estimation on emitters by power and cosine-weighted bounces, "
                     "combined by MIS (power heuristic); Russian roulette from the third bounce";
  doc["points"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < queries.size(); ++k) doc["points"].push_back(describe(scene, queries[k], estimates[k]));
  doc["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << doc.dump(2) << '\n';
  return ok;
}

} // namespace

void register_reference(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("reference", "Path-traced radiance at points with its standard error (ground truth)");
  static ReferenceOptions options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "Scene file: OBJ (with MTL) or MGF")->required();
  cmd->add_option("--points", opts->points,
                  "CSV file of x,y,z,nx,ny,nz rows, or the CSV penumbra export-reference writes; each point must lie "
                  "exactly on a polygon whose front faces its normal")
      ->required();
  cmd->add_option("--spp", opts->spp, "Paths per point, 1..10^9")->required();
  cmd->add_option("--seed", opts->seed, "Seed; point k uses a seed derived from it and k")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads sharing the points, 1..256 (results do not depend on it)")
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "One JSON document (schema_version, options, points) instead of JSON lines");
  cmd->add_flag("--two-sided", opts->two_sided, two_sided_help);
  cmd->callback([&outcome, opts] { outcome.code = run_reference(*opts); });
}

} // namespace penumbra::cli
