#pragma once
// The baseline: classic hierarchical radiosity of Hanrahan, Salzman and Aupperle [HSA91], the
// method the paper compares against (Table 3). Each polygon is ear-clipped into root triangles,
// refined by 4-way midpoint splits; links carry a form factor (contour formula from the receiver's
// centroid, exact geometry) and a visibility factor estimated by shadow rays, where an exact shaft
// test says something can block at all; BF refinement, gather, push-pull, iterate.
// Ref: [HSA91]; paper sec. 7.3, Table 3.

#include "penumbra/io/report.hpp"
#include "penumbra/radiosity/solution.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace penumbra {

struct Hsa91Options {
  double eps = 0.02;          ///< BF threshold, relative: refine while ρ F B exceeds eps · B_ref
  double min_area = 1e-4;     ///< smallest element, as a fraction of the scene's total area
  int rays_per_link = 16;     ///< shadow rays per link whose shaft may be blocked
  double tolerance = 1e-3;    ///< stop when no element's radiosity changes by more than this · max (B - E), the reflected part
  int max_iterations = 30;
  int threads = 2;
  std::uint64_t seed = 1;
  bool shaft_culling = true;  ///< false: cast visibility rays for every pair (to measure what culling saves)
};

/// What the solver did, for report.json.
struct Hsa91Stats {
  int iterations = 0;
  std::uint64_t elements = 0, leaves = 0, links = 0;
  std::uint64_t rays = 0;
  std::uint64_t pairs_facing = 0, pairs_facing_away = 0, pairs_unoccluded = 0, pairs_maybe_occluded = 0;
  bool bounces_simulated = true;
  std::string bounce_reason;
  std::vector<std::pair<std::string, double>> timings;
  double last_change = 0; ///< the last iteration's largest relative change
};

struct Hsa91Result {
  SolutionMesh mesh;
  Hsa91Stats stats;
  std::vector<EffectDecision> effects;
  EnergyBalance energy; ///< powers in W, the mean of the three channels
  std::array<double, 3> emitted_rgb{}, absorbed_rgb{}, escaped_rgb{};
  /// A_a F_ab per ordered pair of polygon indices (a receives from b): Σ over a's leaves of
  /// area · F · V through their links and their ancestors' links. Reciprocity says A_a F_ab = A_b F_ba.
  std::map<std::pair<int, int>, double> area_form_factors;
};

/// Progress messages ("iteration 3: 1234 links, change 2.1e-3"), one line each.
using Progress = std::function<void(const std::string&)>;

/// Solve. Throws std::invalid_argument for absurd options (eps <= 0, min_area outside (0, 1),
/// rays_per_link < 1, tolerance <= 0, max_iterations < 1, threads < 1).
Hsa91Result solve_hsa91(const Scene& scene, const Hsa91Options& options, const Progress& progress = {});

} // namespace penumbra
