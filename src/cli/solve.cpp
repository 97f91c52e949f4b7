// penumbra solve SCENE [--out DIR] [--method vdhr|hsa91] ...: solve, then write DIR/solution.ply,
// DIR/solution.glb, DIR/report.json, DIR/render.png, DIR/render.pfm and DIR/render_mesh.png
// (DESIGN.md sec. 5, 6).
#include "commands.hpp"
#include "output.hpp"

#include "penumbra/formfactor/contour.hpp"
#include "penumbra/io/report.hpp"
#include "penumbra/radiosity/hsa91.hpp"
#include "penumbra/radiosity/vdhr.hpp"
#include "penumbra/scene/load.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace penumbra::cli {

namespace {

struct SolveOptions {
  std::string scene, out = "penumbra-out", method = "vdhr", precision = "double", predicates = "exact", ff = "exact",
                     camera, size = "512x512";
  double eps = 0.02, min_area = 1e-4, tolerance = 1e-3;
  int max_iterations = 30, threads = 2, rays = 16;
  std::uint64_t seed = 1;
  bool quiet = false, two_sided = false, no_maxima = false, no_discontinuities = false;
};

[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  throw InputError(FileLoc{"penumbra solve", 0, 0}, "bad_option", option + ": " + message);
}

/// Options that every method shares, checked before any work.
void check_common(const SolveOptions& o) {
  if (!(o.eps > 0) || !std::isfinite(o.eps)) bad_option("--eps", "must be a positive number");
  if (!(o.min_area > 0 && o.min_area < 1)) bad_option("--min-area", "must lie in (0, 1): a fraction of the scene's area");
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance)) bad_option("--tolerance", "must be a positive number");
  if (o.max_iterations < 1) bad_option("--max-iterations", "must be at least 1");
  if (o.threads < 1 || o.threads > 256) bad_option("--threads", "must lie in 1..256");
}

void check_hsa91(const SolveOptions& o) {
  if (o.precision != "double") bad_option("--precision", "hsa91 evaluates in double only");
  if (o.predicates != "exact") bad_option("--predicates", "inexact predicates apply to the skeleton and vdhr, not to hsa91");
  if (o.no_maxima) bad_option("--no-maxima", "light maxima are vdhr's (paper sec. 6.2.1); hsa91 inserts none");
  if (o.no_discontinuities)
    bad_option("--no-discontinuities", "discontinuities are vdhr's (paper sec. 6.2); hsa91 subdivides regularly");
  if (o.ff != "exact") bad_option("--ff", "hsa91 uses the contour formula with ray-cast visibility; only 'exact' is accepted");
  if (o.rays < 1 || o.rays > 1000000) bad_option("--rays", "must lie in 1..1000000");
}

/// N of --ff rays:N, if the text is that with N in 1..10^6.
std::optional<int> ff_rays(const std::string& ff) {
  if (ff.rfind("rays:", 0) != 0) return std::nullopt;
  const std::string digits = ff.substr(5);
  if (digits.empty() || digits.size() > 7 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  const int n = std::stoi(digits);
  if (n < 1 || n > 1000000) return std::nullopt;
  return n;
}

void check_vdhr(const SolveOptions& o, bool rays_given) {
  if (rays_given) bad_option("--rays", "shadow rays per link are hsa91's (--method hsa91); vdhr, the default, computes exact views");
  std::optional<Precision> precision = parse_precision(o.precision);
  if (!precision) bad_option("--precision", "'" + o.precision + "' is not double or mpfr:BITS (BITS in 16..100000)");
  if (!precision->is_double() && o.ff != "exact") bad_option("--precision", "the ray estimates of --ff rays:N are in double only");
  if (o.predicates != "exact" && o.predicates != "inexact")
    bad_option("--predicates", "'" + o.predicates + "' is not exact or inexact");
  if (o.predicates == "inexact" && o.ff != "exact")
    bad_option("--predicates", "inexact predicates and --ff rays:N both replace the exact views: give one");
  if (o.predicates == "inexact" && !precision->is_double())
    bad_option("--precision", "MPFR form factors of views rounded to double would measure nothing: not with --predicates inexact");
  if (o.ff != "exact" && !ff_rays(o.ff))
    bad_option("--ff", "'" + o.ff + "' is not 'exact' or rays:N with N in 1..1000000");
}

/// Solve with hsa91; fill the report's counts and effects.
SolutionMesh solve_hsa91_into(const Scene& scene, const SolveOptions& o, const Progress& progress, Report& report) {
  Hsa91Options so;
  so.eps = o.eps;
  so.min_area = o.min_area;
  so.tolerance = o.tolerance;
  so.max_iterations = o.max_iterations;
  so.threads = o.threads;
  so.rays_per_link = o.rays;
  so.seed = o.seed;
  Hsa91Result result = solve_hsa91(scene, so, progress);
  for (const auto& [phase, seconds] : result.stats.timings) report.add_timing(phase, seconds);
  report.add_count("polygons", scene.polygons.size());
  report.add_count("elements", result.stats.elements);
  report.add_count("leaf_triangles", result.stats.leaves);
  report.add_count("vertices", result.mesh.positions.size());
  report.add_count("polygon_polygon_links", result.stats.links);
  report.add_count("point_polygon_links", 0);
  report.add_count("iterations", static_cast<std::uint64_t>(result.stats.iterations));
  report.add_count("visibility_rays", result.stats.rays);
  report.add_count("pairs.facing", result.stats.pairs_facing);
  report.add_count("pairs.facing_away", result.stats.pairs_facing_away);
  report.add_count("pairs.unoccluded", result.stats.pairs_unoccluded);
  report.add_count("pairs.maybe_occluded", result.stats.pairs_maybe_occluded);
  report.effects = result.effects;
  report.energy = result.energy;
  return std::move(result.mesh);
}

/// Solve with vdhr; fill the report's counts, degeneracies, effects and stopping reason.
SolutionMesh solve_vdhr_into(const Scene& scene, const SolveOptions& o, const Progress& progress, Report& report) {
  VdhrOptions vo;
  vo.eps = o.eps;
  vo.min_area = o.min_area;
  vo.tolerance = o.tolerance;
  vo.max_iterations = o.max_iterations;
  vo.threads = o.threads;
  vo.ff_rays = ff_rays(o.ff).value_or(0);
  vo.inexact = o.predicates == "inexact";
  vo.maxima = !o.no_maxima;
  vo.discontinuities = !o.no_discontinuities;
  vo.mpfr_bits = parse_precision(o.precision).value_or(Precision{}).mpfr_bits;
  vo.seed = o.seed;
  VdhrResult result = solve_vdhr(scene, vo, progress);
  const VdhrStats& s = result.stats;
  for (const auto& [phase, seconds] : s.timings) report.add_timing(phase, seconds);
  report.add_count("polygons", scene.polygons.size());
  report.add_count("leaf_triangles", s.leaves);
  report.add_count("vertices", s.vertices);
  report.add_count("polygon_polygon_links", s.polygon_polygon_links);
  report.add_count("point_polygon_links", s.point_polygon_links);
  report.add_count("iterations", static_cast<std::uint64_t>(s.iterations));
  report.add_count("converged", s.converged ? 1 : 0);
  report.add_count("views.computed", s.views);
  report.add_count("views.unoccluded", s.views_unoccluded);
  report.add_count("views.region_vertices", s.view_vertices);
  report.add_count("views.list_polygons", s.view_candidates);
  report.add_count("views.blocking_polygons", s.view_blockers);
  report.add_count("refinements.receiver", s.receiver_refinements);
  report.add_count("refinements.source", s.source_refinements);
  report.add_count("pairs.facing", s.pairs_facing);
  report.add_count("pairs.facing_away", s.pairs_facing_away);
  report.add_count("pairs.unoccluded", s.pairs_unoccluded);
  report.add_count("pairs.maybe_occluded", s.pairs_maybe_occluded);
  report.add_count("pairs.black_receiver", s.pairs_black_receiver);
  report.add_count("pairs.hidden", s.pairs_hidden);
  report.add_count("maxima", s.maxima);
  report.add_count("events.pairs", s.event_pairs);
  report.add_count("events.pairs_failed", s.event_pairs_failed);
  report.add_count("discontinuities.segments", s.discontinuity_segments);
  report.add_count("discontinuities.coincident", s.coincident_discontinuity_segments);
  report.add_count("discontinuities.skipped", s.discontinuity_segments_skipped);
  report.add_count("skeleton.nodes", s.skeleton_nodes);
  report.add_count("contact_segments", s.contact_segments);
  if (vo.mpfr_bits > 0) {
    report.add_count("views.mpfr", s.views_mpfr);
    report.add_count("views.double_only", s.views_double_only);
  }
  if (vo.inexact) {
    report.add_count("views.inexact", s.views_inexact);
    report.add_count("views.inexact_failed", s.views_inexact_failed);
  }
  if (vo.ff_rays > 0) {
    report.add_count("views.by_rays", s.views_by_rays);
    report.add_count("visibility_rays", s.rays);
  }
  report.degeneracies = s.degeneracies;
  report.effects = result.effects;
  report.effects.push_back({"convergence", s.converged, static_cast<std::uint64_t>(s.iterations), s.stop_reason});
  report.energy = result.energy;
  return std::move(result.mesh);
}

int run_solve(const SolveOptions& o, bool rays_given) {
  // Check the options before any work
  check_common(o);
  if (o.method == "vdhr") check_vdhr(o, rays_given);
  else check_hsa91(o);
  RenderRequest render = parse_render_request(o.camera, o.size, "penumbra solve");

  Report report;
  report.scene = o.scene;
  report.method = o.method;
  report.options = {{"eps", std::to_string(o.eps)},         {"min_area", std::to_string(o.min_area)},
                    {"tolerance", std::to_string(o.tolerance)}, {"max_iterations", std::to_string(o.max_iterations)},
                    {"threads", std::to_string(o.threads)},      {"size", o.size}};
  if (o.method == "hsa91") {
    report.options.push_back({"rays_per_link", std::to_string(o.rays)});
    report.options.push_back({"seed", std::to_string(o.seed)});
  } else if (o.ff != "exact") {
    report.options.push_back({"ff", o.ff});
    report.options.push_back({"seed", std::to_string(o.seed)});
  }
  if (o.precision != "double") report.options.push_back({"precision", o.precision});
  if (o.no_maxima) report.options.push_back({"maxima", "false"});
  if (o.no_discontinuities) report.options.push_back({"discontinuities", "false"});
  if (o.predicates != "exact") report.options.push_back({"predicates", o.predicates});
  if (o.two_sided) report.options.push_back({"two_sided", "true"});
  auto t0 = std::chrono::steady_clock::now();
  Scene scene = load_scene(o.scene, LoadOptions{o.two_sided});
  report.add_timing("load", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  for (const Diagnostic& w : scene.warnings) {
    report.warnings.push_back(format(w));
    if (!o.quiet) std::cerr << format(w) << '\n';
  }
  // The scene's own camera, unless --camera overrides it; a malformed one is bad input
  SceneFileCamera file_camera = scene_file_camera(std::filesystem::path(o.scene));
  if (!file_camera.diagnostics.empty()) throw InputError(file_camera.diagnostics);
  if (!render.camera) render.camera = file_camera.camera;
  make_output_folder("solve", o.out); // before the solve, which can take minutes

  Progress progress;
  if (!o.quiet) progress = [](const std::string& line) { std::cerr << line << '\n'; };
  SolutionMesh mesh = o.method == "vdhr" ? solve_vdhr_into(scene, o, progress, report) : solve_hsa91_into(scene, o, progress, report);
  write_outputs(o.out, scene, mesh, render, report, o.quiet);
  return ok;
}

} // namespace

void register_solve(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("solve", "Solve a scene's radiosity; writes solution.ply, solution.glb, report.json, render.png, render.pfm");
  static SolveOptions options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "Scene file: OBJ (with MTL) or MGF")->required();
  cmd->add_option("--out", opts->out, "Output folder")->capture_default_str();
  cmd->add_option("--method", opts->method, "vdhr (the paper's algorithm, the default) or hsa91 (the baseline)")
      ->check(CLI::IsMember({"vdhr", "hsa91"}))
      ->capture_default_str();
  cmd->add_option("--eps", opts->eps, "Refinement threshold: relative BF error (hsa91), perceptual (vdhr)")->capture_default_str();
  cmd->add_option("--min-area", opts->min_area, "Smallest element, as a fraction of the scene's area")->capture_default_str();
  cmd->add_option("--tolerance", opts->tolerance, "Stop when radiosity changes by less than this, relative")->capture_default_str();
  cmd->add_option("--max-iterations", opts->max_iterations, "Stop after N iterations")->capture_default_str();
  static CLI::Option* rays_option = nullptr;
  rays_option = cmd->add_option("--rays", opts->rays, "Shadow rays per link that may be occluded (hsa91)")->capture_default_str();
  cmd->add_option("--precision", opts->precision, "double or mpfr:BITS")->capture_default_str();
  cmd->add_option("--predicates", opts->predicates, "exact or inexact")
      ->check(CLI::IsMember({"exact", "inexact"}))
      ->capture_default_str();
  cmd->add_option("--ff", opts->ff, "exact or rays:N")->capture_default_str();
  cmd->add_option("--camera", opts->camera, "EX,EY,EZ,TX,TY,TZ,UX,UY,UZ,FOVY (default: the scene file's `# camera:` comment, else one that frames the scene)");
  cmd->add_option("--size", opts->size, "WxH of render.png and render.pfm")->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Worker threads")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the visibility rays (hsa91, vdhr --ff rays:N)")->capture_default_str();
  cmd->add_flag("--quiet", opts->quiet, "No progress on stderr");
  cmd->add_flag("--no-discontinuities", opts->no_discontinuities,
                "vdhr: keep every subdivision regular, never cut along the visibility events (to show what they buy)");
  cmd->add_flag("--no-maxima", opts->no_maxima,
                "vdhr: do not insert the light maxima before the first refinement (to show what they buy)");
  cmd->add_flag("--two-sided", opts->two_sided, two_sided_help);
  cmd->callback([&outcome, opts] { outcome.code = run_solve(*opts, rays_option->count() > 0); });
}

} // namespace penumbra::cli
