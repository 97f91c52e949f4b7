#pragma once
// report.json (DESIGN.md sec. 6): what a run did, how long each phase took, what it counted,
// which degeneracies it met and which effects it simulated or skipped. Written by every command
// that solves or checks, so a user can compare runs field by field.

#include "penumbra/exact/degeneracy.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

/// One effect the solver decided on: simulated, or skipped with the reason.
struct EffectDecision {
  std::string name; ///< e.g. "visibility emitter 3 -> polygon 7"
  bool simulated = false;
  std::uint64_t count = 0; ///< how many transfers the decision covers
  std::string reason;
};

struct EnergyBalance {
  double emitted_w = 0, absorbed_w = 0, escaped_w = 0;
  double balance_w() const { return emitted_w - absorbed_w - escaped_w; }
};

/// The tone map the outputs used (Ward's operator, paper sec. 6.1), so that a later comparison can
/// judge differences at the same adaptation.
struct ToneMapRecord {
  double world_adaptation_cd_m2 = 0; ///< L_wa
  double display_max_cd_m2 = 0;      ///< L_dmax
  double luminous_efficacy_lm_w = 0; ///< K
};

/// The camera and image of render.png and render.pfm, so that a viewer can show the same view
/// (`penumbra view`) and a renderer can reproduce it.
struct RenderRecord {
  std::array<double, 3> eye{}, target{}, up{};
  double fovy_degrees = 0;
  int width = 0, height = 0;
  int samples_per_axis = 0; ///< n × n samples a pixel
};

/// Raised when a key of report.json changes meaning.
inline constexpr int report_schema_version = 1;

struct Report {
  std::string scene;
  std::string method;
  std::vector<std::pair<std::string, std::string>> options; ///< as given, in order
  std::vector<std::pair<std::string, double>> timings;      ///< phase -> seconds, in order
  std::uint64_t memory_peak_bytes = 0;
  std::vector<std::pair<std::string, std::uint64_t>> counts; ///< dotted keys nest: "skeleton.nodes.VV"
  DegeneracyCounts degeneracies;
  std::vector<EffectDecision> effects;
  std::optional<EnergyBalance> energy;
  std::optional<ToneMapRecord> tone_map;
  std::optional<RenderRecord> render;
  std::vector<std::string> warnings;

  void add_timing(std::string phase, double seconds) { timings.emplace_back(std::move(phase), seconds); }
  void add_count(std::string key, std::uint64_t n) { counts.emplace_back(std::move(key), n); }
};

/// The report as pretty-printed JSON. Deterministic: same report, same bytes; keys in the order
/// DESIGN.md lists them, counts nested by their dotted keys in insertion order.
std::string to_json(const Report& r);

/// Write to_json(r) to path (creating parent folders). Throws std::runtime_error naming the path.
void write_report(const Report& r, const std::filesystem::path& path);

/// Peak resident set size of this process so far, in bytes (getrusage).
std::uint64_t peak_memory_bytes();

} // namespace penumbra
