// penumbra bench solve: the hsa91 baseline on a scene (default: the Cornell box), with exact shaft
// culling and without it, in one run: what skipping visibility work where nothing can block saves.
#include "bench.hpp"
#include "commands.hpp"

#include "penumbra/io/report.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/radiosity/hsa91.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>
#include <sstream>

namespace penumbra::cli {

int bench_solve(const BenchOptions& o) {
  Scene scene = o.scene.empty() ? cornell_box() : load_scene(o.scene);
  struct Run {
    std::string name;
    bool culling;
    double seconds = 0;
    Hsa91Stats stats;
    EnergyBalance energy;
  };
  std::vector<Run> runs(2);
  runs[0].name = "hsa91, exact shaft culling";
  runs[0].culling = true;
  runs[1].name = "hsa91, rays for every pair";
  runs[1].culling = false;
  for (Run& run : runs) {
    Hsa91Options options;
    options.seed = o.seed;
    options.shaft_culling = run.culling;
    auto t0 = std::chrono::steady_clock::now();
    Hsa91Result r = solve_hsa91(scene, options);
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    run.stats = r.stats;
    run.energy = r.energy;
  }
  std::uint64_t memory = peak_memory_bytes();
  std::ostringstream csv;
  csv << "run,seconds,iterations,elements,leaves,links,rays,pairs_unoccluded,pairs_maybe_occluded,emitted_w,absorbed_w,escaped_w\n";
  for (const Run& r : runs)
    csv << '"' << r.name << "\"," << r.seconds << ',' << r.stats.iterations << ',' << r.stats.elements << ',' << r.stats.leaves
        << ',' << r.stats.links << ',' << r.stats.rays << ',' << r.stats.pairs_unoccluded << ',' << r.stats.pairs_maybe_occluded
        << ',' << r.energy.emitted_w << ',' << r.energy.absorbed_w << ',' << r.energy.escaped_w << '\n';
  write_text_file(o.out + "/bench_solve.csv", csv.str());
  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = scene.path;
    j["memory_peak_bytes"] = memory;
    for (const Run& r : runs)
      j["runs"].push_back({{"run", r.name}, {"seconds", r.seconds}, {"iterations", r.stats.iterations},
                           {"elements", r.stats.elements}, {"leaves", r.stats.leaves}, {"links", r.stats.links},
                           {"rays", r.stats.rays}, {"pairs_unoccluded", r.stats.pairs_unoccluded},
                           {"pairs_maybe_occluded", r.stats.pairs_maybe_occluded}});
    j["time_ratio_without_to_with_culling"] = runs[1].seconds / runs[0].seconds;
    std::cout << j.dump(2) << '\n';
    return ok;
  }
  std::cout << "penumbra bench solve: " << scene.path << " (" << scene.polygons.size() << " polygons), peak memory "
            << memory / (1024 * 1024) << " MiB\n\n| run | seconds | iterations | elements | leaves | links | rays | unoccluded pairs |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Run& r : runs)
    std::cout << "| " << r.name << " | " << r.seconds << " | " << r.stats.iterations << " | " << r.stats.elements << " | "
              << r.stats.leaves << " | " << r.stats.links << " | " << r.stats.rays << " | " << r.stats.pairs_unoccluded << " of "
              << r.stats.pairs_facing << " |\n";
  std::cout << "\ntime without culling / with: " << runs[1].seconds / runs[0].seconds << "; rays saved: "
            << runs[1].stats.rays - runs[0].stats.rays << "\nwrote " << o.out << "/bench_solve.csv\n";
  return ok;
}

} // namespace penumbra::cli
