// penumbra compare REFERENCE OTHER [--tolerance T] [--max-distance D] [--adaptation L] [--json]
// [--out DIR]: the luminance error of OTHER at REFERENCE's points (DESIGN.md sec. 5;
// io/comparison.hpp). Exit 4 when --tolerance is given and the median error exceeds it.
#include "commands.hpp"

#include "penumbra/io/comparison.hpp"
#include "penumbra/io/solution_dir.hpp"
#include "penumbra/radiosity/tone_map.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace penumbra::cli {

namespace {

struct CompareCliOptions {
  std::string reference, other, out;
  std::optional<double> tolerance, max_distance, adaptation; ///< empty when not given
  bool json = false;
};

/// One input, and the world adaptation its report gives (solution directories only).
struct Input {
  RadianceData data;
  std::optional<double> adaptation;
};

bool starts_with_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[4] = {};
  in.read(head, 4);
  return in.gcount() == 4 && std::string(head, 4) == "ply\n";
}

/// A solution directory, a PLY (by extension or by its first line) or a CSV of samples.
Input read_input(const std::string& path) {
  namespace fs = std::filesystem;
  Input in;
  in.data.name = path;
  std::error_code ec;
  if (is_solution_dir(path)) {
    SolutionDir dir = read_solution_dir(path);
    in.data.name = (fs::path(path) / "solution.ply").string();
    in.data.mesh = std::move(dir.mesh);
    in.adaptation = dir.world_adaptation_cd_m2;
  } else if (fs::is_directory(path, ec)) {
    throw InputError(FileLoc{path, 0, 0}, "not_a_solution", "is a directory without solution.ply");
  } else if (!fs::exists(path, ec)) {
    throw InputError(FileLoc{path, 0, 0}, "unreadable_file", "no such file");
  } else if (fs::path(path).extension() == ".ply" || starts_with_ply(path)) {
    in.data.mesh = read_radiance_ply(path);
  } else {
    in.data.samples = read_samples_csv(path);
  }
  return in;
}

/// L_wa of a mesh without a report: Ward's log-average over all its triangles (lights included,
/// since a PLY does not say which they are).
double mesh_adaptation(const RadianceMesh& m) {
  SolutionMesh s;
  s.positions = m.positions;
  s.radiance.reserve(m.radiance.size());
  for (const auto& r : m.radiance) s.radiance.push_back({r[0], r[1], r[2]});
  for (const auto& t : m.triangles)
    s.triangles.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
  s.triangle_emitter.assign(s.triangles.size(), false);
  return world_adaptation_luminance(s);
}

void print_text(const CompareCliOptions& o, const Comparison& c, std::optional<double> adaptation) {
  std::cout << "compare " << o.reference << " (reference) and " << o.other << "\n"
            << "points: " << c.points << ", unmatched: " << c.unmatched << " (match distance " << c.max_distance
            << ")\n"
            << "relative luminance error: median " << c.median << ", p90 " << c.p90 << ", max " << c.max << "\n"
            << "luminance RMSE: " << c.rmse << " W/(m2 sr)\n";
  if (c.above_jnd)
    std::cout << "above a just-noticeable difference: " << *c.above_jnd << " of the points (Ward, world adaptation "
              << *adaptation << " cd/m2)\n";
  else
    std::cout << "above a just-noticeable difference: not computed (give --adaptation for a CSV reference)\n";
}

int run_compare(const CompareCliOptions& o) {
  // Check the options before any work
  if (o.tolerance && !(*o.tolerance >= 0 && std::isfinite(*o.tolerance)))
    bad_option("compare", "--tolerance", "must be a non-negative number");
  if (o.max_distance && !(*o.max_distance > 0 && std::isfinite(*o.max_distance)))
    bad_option("compare", "--max-distance", "must be a positive number");
  if (o.adaptation && !(*o.adaptation > 0 && std::isfinite(*o.adaptation)))
    bad_option("compare", "--adaptation", "must be a positive luminance in cd/m2");
  const Input reference = read_input(o.reference), other = read_input(o.other);

  // The just-noticeable difference: 2% of the display range after Ward's scale factor
  std::optional<double> adaptation = reference.adaptation;
  if (o.adaptation)
    adaptation = o.adaptation;
  else if (!adaptation && reference.data.mesh)
    adaptation = mesh_adaptation(*reference.data.mesh);
  CompareOptions options;
  options.max_distance = o.max_distance;
  if (adaptation) {
    const ToneMap tone(*adaptation);
    options.jnd_luminance = 0.02 / (tone.scale_factor() * tone.options().luminous_efficacy);
  }
  const Comparison c = compare_radiance(reference.data, other.data, options);

  if (o.json)
    std::cout << comparison_json(c);
  else
    print_text(o, c, adaptation);
  if (!o.out.empty()) {
    make_output_folder("compare", o.out);
    const std::string path = (std::filesystem::path(o.out) / "compare.ply").string();
    write_error_ply(path, reference.data, c, o.tolerance && *o.tolerance > 0 ? *o.tolerance : 0.1);
    if (!o.json) std::cout << "wrote " << path << "\n";
  }
  return o.tolerance && c.median > *o.tolerance ? over_tolerance : ok;
}

} // namespace

void register_compare(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("compare", "Luminance error of OTHER at REFERENCE's points; exit 4 over --tolerance");
  static CompareCliOptions options;
  auto* opts = &options;
  cmd->add_option("REFERENCE", opts->reference, "Solution folder, PLY with vertex r g b, or CSV x,y,z,r,g,b")
      ->required();
  cmd->add_option("OTHER", opts->other, "The same kinds of input, evaluated at REFERENCE's points")->required();
  cmd->add_option("--tolerance", opts->tolerance, "Exit 4 if the median relative error exceeds this (a fraction)");
  cmd->add_option("--max-distance", opts->max_distance, "Farthest match (default 1e-4 of REFERENCE's diameter)");
  cmd->add_option("--adaptation", opts->adaptation,
                  "World adaptation luminance (cd/m2) for the JND (default: REFERENCE's report)");
  cmd->add_flag("--json", opts->json, "One JSON object on stdout");
  cmd->add_option("--out", opts->out, "Folder for compare.ply, REFERENCE coloured by error");
  cmd->callback([&outcome, opts] { outcome.code = run_compare(*opts); });
}

} // namespace penumbra::cli
