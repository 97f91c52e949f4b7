// penumbra bench solve: both solvers on a scene (default: the Cornell box) in one run: vdhr (the
// paper's, exact views at vertices, and with --predicates inexact: what exactness costs) and the
// hsa91 baseline with exact shaft culling and without it (what skipping visibility work where
// nothing can block saves).
#include "bench.hpp"
#include "commands.hpp"
#include "penumbra/progress.hpp"

#include "penumbra/io/report.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/radiosity/hsa91.hpp"
#include "penumbra/radiosity/vdhr.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <sstream>

namespace penumbra::cli {

namespace {

/// One solve as the bench reports it, whichever method ran.
struct Run {
  std::string name;
  double seconds = 0;
  int iterations = 0;
  std::uint64_t vertices = 0, leaves = 0, polygon_links = 0, point_links = 0, views = 0, rays = 0;
  std::uint64_t pairs_unoccluded = 0, pairs_facing = 0, memory_after = 0;
  bool converged = false;
  EnergyBalance energy;
};

/// Progress lines on stderr unless --quiet.
ProgressSink bench_progress(const BenchOptions& o) {
  if (o.quiet) return {};
  return [](const std::string& line) { std::cerr << line << '\n'; };
}

Run run_hsa91(const Scene& scene, const BenchOptions& o, bool culling) {
  Run run;
  run.name = culling ? "hsa91, exact shaft culling" : "hsa91, rays for every pair";
  Hsa91Options options;
  options.seed = o.seed;
  options.shaft_culling = culling;
  auto t0 = std::chrono::steady_clock::now();
  Hsa91Result r = solve_hsa91(scene, options, bench_progress(o));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.iterations = r.stats.iterations;
  run.vertices = r.mesh.positions.size();
  run.leaves = r.stats.leaves;
  run.polygon_links = r.stats.links;
  run.rays = r.stats.rays;
  run.pairs_unoccluded = r.stats.pairs_unoccluded;
  run.pairs_facing = r.stats.pairs_facing;
  run.converged = r.stats.last_change < options.tolerance;
  run.energy = r.energy;
  run.memory_after = peak_memory_bytes();
  return run;
}

Run run_vdhr(const Scene& scene, const BenchOptions& o, bool inexact) {
  Run run;
  run.name = inexact ? "vdhr, --predicates inexact" : "vdhr, exact views at vertices";
  VdhrOptions options;
  options.inexact = inexact;
  auto t0 = std::chrono::steady_clock::now();
  VdhrResult r = solve_vdhr(scene, options, bench_progress(o));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const VdhrStats& s = r.stats;
  run.iterations = s.iterations;
  run.vertices = s.vertices;
  run.leaves = s.leaves;
  run.polygon_links = s.polygon_polygon_links;
  run.point_links = s.point_polygon_links;
  run.views = s.views;
  run.pairs_unoccluded = s.pairs_unoccluded;
  run.pairs_facing = s.pairs_facing;
  run.converged = s.converged;
  run.energy = r.energy;
  run.memory_after = peak_memory_bytes();
  return run;
}

} // namespace

int bench_solve(const BenchOptions& o) {
  Scene scene = o.scene.empty() ? cornell_box() : load_scene(o.scene);
  // vdhr first: peak memory is the process's, so each run's figure is the peak up to its end
  std::vector<Run> runs{run_vdhr(scene, o, false), run_vdhr(scene, o, true), run_hsa91(scene, o, true), run_hsa91(scene, o, false)};
  std::ostringstream csv;
  csv << "run,seconds,iterations,converged,vertices,leaves,polygon_links,point_links,views,rays,pairs_unoccluded,"
         "peak_memory_bytes,emitted_w,absorbed_w,escaped_w\n";
  for (const Run& r : runs)
    csv << '"' << r.name << "\"," << r.seconds << ',' << r.iterations << ',' << r.converged << ',' << r.vertices << ','
        << r.leaves << ',' << r.polygon_links << ',' << r.point_links << ',' << r.views << ',' << r.rays << ','
        << r.pairs_unoccluded << ',' << r.memory_after << ',' << r.energy.emitted_w << ',' << r.energy.absorbed_w << ','
        << r.energy.escaped_w << '\n';
  write_text_file(o.out + "/bench_solve.csv", csv.str());
  const Run &vdhr = runs[0], &inexact = runs[1], &culled = runs[2], &all_rays = runs[3];
  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = scene.path;
    for (const Run& r : runs)
      j["runs"].push_back({{"run", r.name}, {"seconds", r.seconds}, {"iterations", r.iterations}, {"converged", r.converged},
                           {"vertices", r.vertices}, {"leaves", r.leaves}, {"polygon_polygon_links", r.polygon_links},
                           {"point_polygon_links", r.point_links}, {"views", r.views}, {"rays", r.rays},
                           {"pairs_unoccluded", r.pairs_unoccluded}, {"peak_memory_bytes", r.memory_after}});
    j["time_ratio_without_to_with_culling"] = all_rays.seconds / culled.seconds;
    j["time_ratio_vdhr_to_hsa91"] = vdhr.seconds / culled.seconds;
    j["time_ratio_vdhr_exact_to_inexact"] = vdhr.seconds / inexact.seconds;
    std::cout << j.dump(2) << '\n';
    return ok;
  }
  std::cout << "penumbra bench solve: " << scene.path << " (" << scene.polygons.size() << " polygons), default options\n\n"
            << "| run | seconds | iterations | converged | vertices | leaves | polygon links | point links | views | rays | "
               "unoccluded pairs | peak memory MiB |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Run& r : runs)
    std::cout << "| " << r.name << " | " << r.seconds << " | " << r.iterations << " | " << (r.converged ? "yes" : "no") << " | "
              << r.vertices << " | " << r.leaves << " | " << r.polygon_links << " | " << r.point_links << " | " << r.views
              << " | " << r.rays << " | " << r.pairs_unoccluded << " of " << r.pairs_facing << " | "
              << r.memory_after / (1024 * 1024) << " |\n";
  std::cout << "\ntime vdhr / hsa91: " << vdhr.seconds / culled.seconds << "; vdhr exact / inexact: "
            << vdhr.seconds / inexact.seconds << "; hsa91 without culling / with: "
            << all_rays.seconds / culled.seconds << "; rays saved: " << all_rays.rays - culled.rays << "\nwrote " << o.out
            << "/bench_solve.csv\n";
  return ok;
}

} // namespace penumbra::cli
