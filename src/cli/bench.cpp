// penumbra bench NAME [--json] [--out DIR] [--points N] [--seed S] (NAME: predicates, ff, views, solve, mesh, skeleton): benchmarks that print a table,
// write CSV (and an SVG plot) into DIR, and measure ratios within one run (machines are noisy).
#include "bench.hpp"
#include "commands.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/furnished_room.hpp"
#include "penumbra/scene/load.hpp"

#include <filesystem>
#include <iostream>

namespace penumbra::cli {

std::vector<std::pair<std::string, Scene>> bench_scenes(const BenchOptions& o) {
  std::vector<std::pair<std::string, Scene>> scenes;
  if (o.scene.empty()) {
    scenes.emplace_back("cornell_box", cornell_box());
    scenes.emplace_back("furnished_room", furnished_room());
  } else {
    scenes.emplace_back(o.scene, load_scene(o.scene));
  }
  return scenes;
}

void register_bench(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: predicates, ff, views, solve, mesh, skeleton");
  static BenchOptions options;
  auto* opts = &options;
  cmd->add_option("NAME", opts->name, "Benchmark name: predicates, ff, views, solve, mesh or skeleton")->required();
  cmd->add_flag("--json", opts->json, "Print the results as JSON instead of a table");
  cmd->add_flag("--quiet", opts->quiet, "No progress on stderr");
  cmd->add_option("--out", opts->out, "Folder for the CSV files and plots")->capture_default_str();
  auto* points = cmd->add_option("--points", opts->points, "Receiver points (bench views: per source, default 1000)")
                     ->check(CLI::Range(1, 1000000))
                     ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the point and ray sampling")->capture_default_str();
  cmd->add_option("--scene", opts->scene, "Scene (default: the Cornell box)")->capture_default_str();
  cmd->add_option("--copies", opts->copies, "bench skeleton: furnished rooms, comma-separated counts")->capture_default_str();
  cmd->callback([&outcome, opts, points] {
    if (opts->name == "ff") {
      make_output_folder("bench", opts->out);
      outcome.code = bench_ff(*opts);
    } else if (opts->name == "views") {
      make_output_folder("bench", opts->out);
      if (points->count() == 0) opts->points = 1000;
      outcome.code = bench_views(*opts);
    } else if (opts->name == "solve") {
      make_output_folder("bench", opts->out);
      outcome.code = bench_solve(*opts);
    } else if (opts->name == "mesh") {
      make_output_folder("bench", opts->out);
      outcome.code = bench_mesh(*opts);
    } else if (opts->name == "skeleton") {
      make_output_folder("bench", opts->out);
      outcome.code = bench_skeleton(*opts);
    } else if (opts->name == "predicates") {
      outcome.code = bench_predicates(*opts);
    } else {
      std::cerr << "penumbra bench: unknown benchmark '" << opts->name << "' (known: predicates, ff, views, solve, mesh, skeleton)\n";
      outcome.code = bad_input;
    }
  });
}

} // namespace penumbra::cli
