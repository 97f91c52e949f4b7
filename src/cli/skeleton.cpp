// penumbra skeleton SCENE [--json] [--check]: the Visibility Skeleton (paper sec. 2): its nodes, counted by
// type and degeneracy tag, and the links of every scene vertex (its EV arcs, per polygon), with bytes
// and seconds. --check runs the consistency checker (skeleton/check.hpp): exit 3 on a violation.
#include "commands.hpp"

#include "penumbra/scene/load.hpp"
#include "penumbra/skeleton/check.hpp"
#include "penumbra/skeleton/skeleton.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <iostream>

namespace penumbra::cli {

namespace {

struct SkeletonCliOptions {
  std::string scene, predicates = "exact";
  bool json = false, check = false, two_sided = false, quiet = false;
  int threads = 0;
};

/// What the command measured: the skeleton's parts, the vertex links, the checker's findings.
struct SkeletonRun {
  VertexLinkCheck links;
  std::vector<std::string> violations, gaps;
  std::size_t pair_links = 0; ///< polygon pairs (a null extremity counting as one) that some arc joins
  double load = 0, nodes = 0, arcs = 0, link_seconds = 0;
};

/// Bytes per item, rounded to the nearest byte (0 when there are none).
std::uint64_t per_item(std::size_t bytes, std::uint64_t items) {
  return items == 0 ? 0 : (static_cast<std::uint64_t>(bytes) + items / 2) / items;
}

SkeletonOptions skeleton_options(const SkeletonCliOptions& o) {
  if (o.predicates != "exact" && o.predicates != "inexact")
    throw InputError(FileLoc{"penumbra skeleton", 0, 0}, "bad_option",
                     "--predicates: '" + o.predicates + "' is not exact or inexact");
  if (o.threads < 0 || o.threads > 1024)
    throw InputError(FileLoc{"penumbra skeleton", 0, 0}, "bad_option",
                     "--threads: " + std::to_string(o.threads) + " is not between 0 (one per core) and 1024");
  SkeletonOptions options;
  options.predicates = o.predicates == "exact" ? Predicates::exact : Predicates::inexact;
  options.threads = static_cast<unsigned>(o.threads);
  if (!o.quiet) options.progress = [](const std::string& line) { std::cerr << line << '\n'; };
  return options;
}

/// Nodes, arcs, the vertex links and (with --check) the consistency checker.
SkeletonRun build_and_check(Skeleton& skeleton, bool check) {
  SkeletonRun run;
  const SkeletonNodes& nodes = skeleton.nodes();
  const SkeletonArcs& arcs = skeleton.arcs();
  run.nodes = skeleton.node_seconds();
  run.arcs = skeleton.arc_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  run.links = check_vertex_links(skeleton.point_viewer(), skeleton.options().threads, skeleton.options().progress);
  run.link_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.violations = check_nodes(nodes);
  if (check) {
    for (std::uint64_t k = 0; k < nodes.counts().inexact_failures; ++k)
      run.violations.push_back("a candidate line's trace in double failed (contradictory signs)");
    for (std::uint64_t k = 0; k < arcs.counts().inexact_failures; ++k)
      run.violations.push_back("an arc interval's line failed to trace in double (contradictory signs)");
    std::vector<std::string> exact = check_nodes_exact(skeleton.skeleton_scene(), nodes);
    run.violations.insert(run.violations.end(), exact.begin(), exact.end());
    std::vector<std::string> a = check_arcs(skeleton.skeleton_scene(), nodes, arcs, &run.gaps);
    run.violations.insert(run.violations.end(), a.begin(), a.end());
  }
  run.violations.insert(run.violations.end(), run.links.violations.begin(), run.links.violations.end());
  for (std::size_t p = 0; p < skeleton.skeleton_scene().faces().size(); ++p)
    for (const auto& [q, list] : arcs.polygon_links(static_cast<int>(p)))
      run.pair_links += q > static_cast<int>(p) || q < 0;
  return run;
}

void print_json(const SkeletonCliOptions& o, Skeleton& skeleton, const SkeletonRun& run) {
  const SkeletonScene& sk = skeleton.skeleton_scene();
  const SkeletonNodes& nodes = skeleton.nodes();
  const SkeletonArcs& arcs = skeleton.arcs();
  const NodeCounts& c = nodes.counts();
  const ArcCounts& ac = arcs.counts();
  nlohmann::ordered_json types = nlohmann::ordered_json::object(), tags = nlohmann::ordered_json::object();
  for (NodeType t : all_node_types) types[std::string(to_string(t))] = c[t];
  for (Degeneracy d : DegeneracyCounts::all()) tags[std::string(to_string(d))] = c.by_tag[d];
  nlohmann::ordered_json arc_types = nlohmann::ordered_json::object(), arc_tags = nlohmann::ordered_json::object(),
                         supports = nlohmann::ordered_json::object();
  for (ArcType t : all_arc_types) {
    arc_types[std::string(to_string(t))] = ac[t];
    supports[std::string(to_string(t))] = ac.supports[static_cast<std::size_t>(t)];
  }
  for (Degeneracy d : DegeneracyCounts::all()) arc_tags[std::string(to_string(d))] = ac.by_tag[d];
  nlohmann::ordered_json j;
  j["scene"] = o.scene;
  j["predicates"] = o.predicates;
  j["polygons"] = skeleton.scene().polygons.size();
  j["vertices"] = sk.vertices().size();
  j["edges"] = sk.edges().size();
  nlohmann::ordered_json hollow = nlohmann::ordered_json::array();
  for (int object : sk.hollow_objects()) hollow.push_back(skeleton.scene().objects[static_cast<std::size_t>(object)].name);
  j["hollow_objects"] = hollow;
  j["nodes"] = {{"total", c.total()}, {"by_type", types}, {"at_generator", c.at_generator}, {"lines_traced", c.lines_traced},
                {"filter", {{"faces", c.filter_faces}, {"exact", c.filter_exact}}}};
  j["arcs"] = {{"total", ac.total()},
               {"by_type", arc_types},
               {"degeneracies", arc_tags},
               {"supports", supports},
               {"degenerate_supports", ac.degenerate_supports},
               {"lines_traced", ac.lines_traced},
               {"filter", {{"faces", ac.filter_faces}, {"exact", ac.filter_exact}}},
               {"coincident_nodes", ac.coincident_nodes},
               {"polygon_pairs", run.pair_links},
               {"null_arcs", arcs.null_arcs().size()},
               {"bytes", arcs.bytes()}};
  j["point_links"] = {{"ev_arcs", run.links.arcs}, {"vertices", run.links.vertices}, {"polygon_links", run.links.links},
                      {"creases", skeleton.point_viewer().creases().size()}};
  if (o.check) {
    j["violations"] = run.violations;
    j["gaps"] = run.gaps;
  }
  j["degeneracies"] = tags;
  j["e4_infinite_families"] = c.e4_infinite_families;
  j["bytes"] = nodes.bytes() + arcs.bytes();
  j["node_bytes"] = nodes.bytes();
  j["bytes_per_node"] = per_item(nodes.bytes(), c.total());
  j["bytes_per_arc"] = per_item(arcs.bytes(), arcs.counts().total());
  const std::array<double, 4>& ph = nodes.phase_seconds();
  j["seconds"] = {{"load", run.load}, {"nodes", run.nodes}, {"vv", ph[0]},       {"face", ph[1]},
                  {"vee", ph[2]},     {"e4", ph[3]},        {"arcs", run.arcs}, {"vertex_links", run.link_seconds}};
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

void print_text(const SkeletonCliOptions& o, Skeleton& skeleton, const SkeletonRun& run) {
  const SkeletonScene& sk = skeleton.skeleton_scene();
  const NodeCounts& c = skeleton.nodes().counts();
  const SkeletonArcs& arcs = skeleton.arcs();
  const ArcCounts& ac = arcs.counts();
  std::cout << "penumbra skeleton: " << o.scene << '\n';
  std::cout << "  polygons " << skeleton.scene().polygons.size() << ", vertices " << sk.vertices().size() << ", edges "
            << sk.edges().size() << '\n';
  for (int object : sk.hollow_objects())
    std::cout << "  object '" << skeleton.scene().objects[static_cast<std::size_t>(object)].name
              << "' is a closed box around the scene facing outward: the skeleton faces it inward (a room)\n";
  std::cout << "  nodes    " << c.total() << ':';
  for (NodeType t : all_node_types) std::cout << ' ' << to_string(t) << ' ' << c[t];
  std::cout << "\n  arcs     " << ac.total() << ':';
  for (ArcType t : all_arc_types) std::cout << ' ' << to_string(t) << ' ' << ac[t];
  std::cout << " (" << run.pair_links << " polygon pairs, " << arcs.null_arcs().size() << " null both ways)";
  std::cout << "\n  links    " << run.links.arcs << " EV arcs in the links of " << run.links.vertices << " vertices to "
            << run.links.links << " (vertex, polygon) pairs; " << skeleton.point_viewer().creases().size()
            << " creases\n  degeneracies:";
  for (Degeneracy d : DegeneracyCounts::all())
    if (c.by_tag[d] > 0) std::cout << ' ' << to_string(d) << ' ' << c.by_tag[d];
  std::cout << "\n  E4 families with infinitely many lines " << c.e4_infinite_families << "; nodes landing at a generator "
            << c.at_generator << '\n';
  std::cout << "  bytes    " << skeleton.nodes().bytes() << " nodes ("
            << per_item(skeleton.nodes().bytes(), c.total()) << " a node), " << arcs.bytes() << " arcs ("
            << per_item(arcs.bytes(), arcs.counts().total()) << " an arc)\n  seconds  " << run.nodes
            << " nodes, " << run.arcs << " arcs, " << run.link_seconds << " vertex links (load " << run.load << ")\n";
  if (o.check)
    std::cout << "  check    " << run.violations.size() << " violations; " << run.gaps.size()
              << " gaps (catalogue findings where the node finder may be incomplete; --json lists them)\n";
}

int run_skeleton(const SkeletonCliOptions& o) {
  const SkeletonOptions options = skeleton_options(o);
  const auto t0 = std::chrono::steady_clock::now();
  Scene scene = load_scene(o.scene, LoadOptions{o.two_sided});
  Skeleton skeleton(scene, options);
  const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SkeletonRun run = build_and_check(skeleton, o.check);
  run.load = load;
  if (o.json)
    print_json(o, skeleton, run);
  else
    print_text(o, skeleton, run);
  if (o.check && !run.violations.empty()) {
    for (const std::string& v : run.violations) std::cerr << "penumbra skeleton --check: " << o.scene << ": " << v << '\n';
    return check_failed;
  }
  return ok;
}

} // namespace

void register_skeleton(CLI::App& app, Outcome& outcome) {
  static SkeletonCliOptions options;
  auto* cmd = app.add_subcommand("skeleton", "Build the Visibility Skeleton; counts nodes, arcs, degeneracies");
  cmd->add_option("SCENE", options.scene, "Scene file: OBJ (with MTL) or MGF")->required();
  cmd->add_flag("--json", options.json, "Machine-readable output");
  cmd->add_option("--predicates", options.predicates,
                  "exact, or inexact: the line traces of the nodes and arcs and the vertex links' predicates in double, to measure what exactness buys")
      ->capture_default_str();
  cmd->add_flag("--check", options.check, "Run the consistency checker (exit 3 on a violation)");
  cmd->add_option("--threads", options.threads, "Threads for the node loops, the arcs and the vertex links (0: one per core; the same output whatever the count)");
  cmd->add_flag("--quiet", options.quiet, "No progress on stderr");
  cmd->add_flag("--two-sided", options.two_sided, two_sided_help);
  cmd->callback([&outcome] { outcome.code = run_skeleton(options); });
}

} // namespace penumbra::cli
