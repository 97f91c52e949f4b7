#include "penumbra/io/report.hpp"

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <fstream>
#include <stdexcept>

namespace penumbra {

namespace {
using Json = nlohmann::ordered_json;

/// Insert value at a dotted key ("skeleton.nodes.VV"), creating objects on the way.
void put_dotted(Json& root, const std::string& key, std::uint64_t value) {
  Json* node = &root;
  std::size_t start = 0;
  while (true) {
    std::size_t dot = key.find('.', start);
    std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    Json& child = (*node)[part];
    if (!child.is_object()) child = Json::object();
    node = &child;
    start = dot + 1;
  }
}
} // namespace

std::string to_json(const Report& r) {
  Json j = Json::object();
  j["schema_version"] = report_schema_version;
  j["scene"] = r.scene;
  j["method"] = r.method;
  Json options = Json::object();
  for (const auto& [k, v] : r.options) options[k] = v;
  j["options"] = options;
  Json timings = Json::object();
  for (const auto& [k, v] : r.timings) timings[k] = v;
  j["timings"] = timings;
  j["memory_peak_bytes"] = r.memory_peak_bytes;
  Json counts = Json::object();
  for (const auto& [k, v] : r.counts) put_dotted(counts, k, v);
  j["counts"] = counts;
  Json degeneracies = Json::object();
  for (Degeneracy d : DegeneracyCounts::all()) degeneracies[std::string(to_string(d))] = r.degeneracies[d];
  j["degeneracies"] = degeneracies;
  Json effects = Json::array();
  for (const EffectDecision& e : r.effects)
    effects.push_back({{"name", e.name}, {"simulated", e.simulated}, {"count", e.count}, {"reason", e.reason}});
  j["effects"] = effects;
  if (r.energy) {
    j["energy"] = {{"emitted_w", r.energy->emitted_w},
                   {"absorbed_w", r.energy->absorbed_w},
                   {"escaped_w", r.energy->escaped_w},
                   {"balance_w", r.energy->balance_w()}};
  } else {
    j["energy"] = nullptr;
  }
  if (r.tone_map)
    j["tone_map"] = {{"world_adaptation_cd_m2", r.tone_map->world_adaptation_cd_m2},
                     {"display_max_cd_m2", r.tone_map->display_max_cd_m2},
                     {"luminous_efficacy_lm_w", r.tone_map->luminous_efficacy_lm_w}};
  if (r.render)
    j["render"] = {{"camera",
                    {{"eye", r.render->eye},
                     {"target", r.render->target},
                     {"up", r.render->up},
                     {"fovy_degrees", r.render->fovy_degrees}}},
                   {"width", r.render->width},
                   {"height", r.render->height},
                   {"samples_per_axis", r.render->samples_per_axis}};
  j["warnings"] = r.warnings;
  // Scene paths and warnings carry the scene's bytes: invalid UTF-8 is replaced (U+FFFD), not thrown on
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_report(const Report& r, const std::filesystem::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write report " + path.string());
  out << to_json(r);
  if (!out) throw std::runtime_error("error writing report " + path.string());
}

std::uint64_t peak_memory_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::uint64_t>(u.ru_maxrss) * 1024u; // Linux reports kilobytes
}

} // namespace penumbra
