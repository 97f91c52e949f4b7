// Subcommands whose modules have not landed yet: their options are declared as DESIGN.md sec. 5
// fixes them, so --help is already true, and running them says what is missing (exit 2).
#include "commands.hpp"

#include <iostream>

namespace penumbra::cli {

int not_built(const char* what, const char* issue) {
  std::cerr << "penumbra " << what << ": not built yet (" << issue << ")\n";
  return bad_input;
}

void register_solve(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("solve", "Solve a scene's radiosity; writes solution.ply, report.json, render.png");
  static struct {
    std::string scene, out = "penumbra-out", method = "hsa91", precision = "double", predicates = "exact", ff = "exact",
                       camera, size;
    double eps = 0.02;
    int max_iterations = 0, threads = 0;
    bool quiet = false;
  } options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "OBJ scene file")->required();
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_option("--method", opts->method, "vdhr (the paper's algorithm) or hsa91 (the baseline)")
      ->check(CLI::IsMember({"vdhr", "hsa91"}))
      ->capture_default_str();
  cmd->add_option("--eps", opts->eps, "Perceptual threshold (just noticeable difference)")->capture_default_str();
  cmd->add_option("--max-iterations", opts->max_iterations, "Stop after N iterations");
  cmd->add_option("--precision", opts->precision, "double or mpfr:BITS")->capture_default_str();
  cmd->add_option("--predicates", opts->predicates, "exact or inexact")
      ->check(CLI::IsMember({"exact", "inexact"}))
      ->capture_default_str();
  cmd->add_option("--ff", opts->ff, "exact or rays:N")->capture_default_str();
  cmd->add_option("--camera", opts->camera, "EX,EY,EZ,TX,TY,TZ,UX,UY,UZ,FOVY");
  cmd->add_option("--size", opts->size, "WxH");
  cmd->add_option("--threads", opts->threads, "Worker threads");
  cmd->add_flag("--quiet", opts->quiet, "No progress on stderr");
  cmd->callback([&outcome] { outcome.code = not_built("solve", "issue 7: the hsa91 baseline; the vdhr solver follows"); });
}

void register_ff(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("ff", "Point-to-polygon form factors, one JSON line per query point");
  static struct {
    std::string scene, at, normal, points, method = "exact", precision = "double";
    int source = -1;
    unsigned long seed = 0;
  } options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "OBJ scene file")->required();
  cmd->add_option("--source", opts->source, "Source polygon number")->required();
  cmd->add_option("--at", opts->at, "X,Y,Z of the receiving point");
  cmd->add_option("--normal", opts->normal, "NX,NY,NZ of the receiving point");
  cmd->add_option("--points", opts->points, "CSV file of x,y,z,nx,ny,nz rows");
  cmd->add_option("--method", opts->method, "exact, skeleton, unoccluded or rays:N")->capture_default_str();
  cmd->add_option("--precision", opts->precision, "double or mpfr:BITS")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the ray estimator");
  cmd->callback([&outcome] { outcome.code = not_built("ff", "issue 4: exact point-to-polygon form factors"); });
}

void register_skeleton(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("skeleton", "Build the Visibility Skeleton; counts nodes, arcs, degeneracies");
  static struct {
    std::string scene;
    bool json = false, check = false;
  } options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "OBJ scene file")->required();
  cmd->add_flag("--json", opts->json, "Machine-readable output");
  cmd->add_flag("--check", opts->check, "Run the consistency checker (exit 3 on a violation)");
  cmd->callback([&outcome] { outcome.code = not_built("skeleton", "issue 6: the exact Visibility Skeleton"); });
}

void register_bench(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: predicates, ff, skeleton, solve, ...");
  static struct {
    std::string name;
    bool json = false;
  } options;
  auto* opts = &options;
  cmd->add_option("NAME", opts->name, "Benchmark name")->required();
  cmd->add_flag("--json", opts->json, "Machine-readable output");
  cmd->callback([&outcome] { outcome.code = not_built("bench", "no benchmark has landed yet"); });
}

} // namespace penumbra::cli
