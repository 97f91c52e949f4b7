// penumbra bench skeleton [--copies 1,2,4] [--scene FILE] [--out DIR] [--json]: the Visibility
// Skeleton over a scene family of growing size, the furnished room (scenes/furnished_room.obj, or
// FILE) replicated side by side, one unit apart (paper sec. 2.1: "a room replicated 2, 4 and 8 times", memory growth roughly linear). For
// each size: the nodes (time by phase, heap bytes) and every vertex's links (time, heap bytes),
// and the consistency checker's violations; then the links again with the predicates in double
// (`--predicates inexact`): time, violations, and regions that differ from the exact ones; and the
// nodes and arcs with their line traces in double: time, heap, violations, nodes unlike the exact ones. Memory is the growth of the heap while the structure
// is built and held (the bench allocates nothing else meanwhile), as `bench mesh` measures it.
#include "bench.hpp"
#include "commands.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/scene/furnished_room.hpp"
#include "penumbra/skeleton/check.hpp"
#include "penumbra/skeleton/skeleton.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <map>
#include <optional>
#include <tuple>
#include <stdexcept>
#include <iostream>
#include <sstream>

namespace penumbra::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Row {
  int copies = 0;
  std::size_t polygons = 0, vertices = 0, edges = 0, nodes = 0, arcs = 0, links = 0, violations = 0;
  std::array<double, 4> node_phase{};
  double node_seconds = 0, link_seconds = 0, inexact_link_seconds = 0;
  std::size_t inexact_violations = 0, inexact_differing = 0; ///< checker violations; (vertex, polygon) regions unlike the exact ones
  std::size_t global_arcs = 0, gaps = 0; ///< arcs of the global skeleton; checker gaps (skeleton/check.hpp)
  std::array<std::uint64_t, arc_type_count> arc_types{};
  double arc_seconds = 0;
  long node_bytes = 0, link_bytes = 0, arc_bytes = 0;
  /// The nodes and arcs with their line traces in double: counts, time, heap, the exact checker's
  /// violations (nodes re-traced exactly, arcs, failed traces) and gaps, and nodes unlike the exact
  /// ones (missing from or extra to the exact set, by type and generators)
  std::size_t inexact_nodes = 0, inexact_arcs = 0, inexact_skeleton_violations = 0, inexact_gaps = 0;
  std::size_t nodes_missing = 0, nodes_extra = 0;
  double inexact_node_seconds = 0, inexact_arc_seconds = 0;
  long inexact_node_bytes = 0, inexact_arc_bytes = 0;
};

/// Nodes of `a` with no node of the same type and generators in `b` (multiset difference).
std::size_t nodes_not_in(const SkeletonNodes& a, const SkeletonNodes& b) {
  using Key = std::tuple<NodeType, std::vector<int>, std::vector<int>, std::vector<int>>;
  std::map<Key, int> have;
  for (const Node& n : b.nodes()) ++have[Key{n.type, n.vertices, n.edges, n.faces}];
  std::size_t out = 0;
  for (const Node& n : a.nodes()) {
    int& k = have[Key{n.type, n.vertices, n.edges, n.faces}];
    if (k > 0)
      --k;
    else
      ++out;
  }
  return out;
}

std::vector<int> parse_copies(const std::string& text) {
  std::vector<int> out;
  std::istringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    int k = 0;
    try {
      std::size_t used = 0;
      k = std::stoi(part, &used);
      if (used != part.size()) k = 0;
    } catch (const std::exception&) {
      k = 0;
    }
    if (k < 1 || k > 64)
      throw InputError(FileLoc{"penumbra bench skeleton", 0, 0}, "bad_option",
                       "--copies: '" + text + "' is not a comma-separated list of counts in 1..64");
    out.push_back(k);
  }
  if (out.empty())
    throw InputError(FileLoc{"penumbra bench skeleton", 0, 0}, "bad_option", "--copies: give at least one count");
  return out;
}

/// The nodes, the global arcs and every vertex's links of one size, exactly, with the checker's
/// violations; the links are kept for the comparison with the inexact ones.
std::vector<PointView> measure_exact(Row& r, Skeleton& skeleton) {
  const SkeletonScene& sk = skeleton.skeleton_scene();
  r.node_bytes = heap_growth([&] { skeleton.nodes(); });
  const SkeletonNodes& nodes = skeleton.nodes();
  r.node_seconds = skeleton.node_seconds();
  r.node_phase = nodes.phase_seconds();
  r.nodes = nodes.counts().total();

  r.arc_bytes = heap_growth([&] { skeleton.arcs(); });
  const SkeletonArcs& global = skeleton.arcs();
  r.arc_seconds = skeleton.arc_seconds();
  r.global_arcs = global.counts().total();
  r.arc_types = global.counts().by_type;
  std::vector<std::string> gaps;
  r.violations += check_arcs(sk, nodes, global, &gaps).size();
  r.gaps = gaps.size();

  PointViewer& viewer = skeleton.point_viewer();
  std::vector<PointView> views(sk.vertices().size());
  const auto t2 = Clock::now();
  r.link_bytes = heap_growth([&] {
    PhaseProgress meter(&skeleton.options().progress, "vertex links", views.size(), "vertices");
    parallel_for(views.size(), resolve_threads(skeleton.options().threads), [&](std::size_t v, unsigned) {
      views[v] = viewer.view(sk.point(static_cast<int>(v)));
      meter.advance();
    });
  });
  r.link_seconds = std::chrono::duration<double>(Clock::now() - t2).count();
  for (const PointView& v : views) {
    r.arcs += v.arcs.size();
    r.links += v.arcs_of.size();
    r.violations += check_point_view(viewer, v).size();
  }
  r.violations += check_nodes(nodes).size();
  return views;
}

/// The nodes and arcs with their line traces in double, checked by the exact checker and compared
/// with the exact nodes.
void measure_inexact_skeleton(Row& r, const Scene& scene, const SkeletonNodes& exact_nodes,
                              const SkeletonOptions& exact_options) {
  SkeletonOptions options = exact_options;
  options.predicates = Predicates::inexact;
  Skeleton inexact(scene, options);
  r.inexact_node_bytes = heap_growth([&] { inexact.nodes(); });
  r.inexact_arc_bytes = heap_growth([&] { inexact.arcs(); });
  const SkeletonNodes& inodes = inexact.nodes();
  const SkeletonArcs& iarcs = inexact.arcs();
  r.inexact_node_seconds = inexact.node_seconds();
  r.inexact_arc_seconds = inexact.arc_seconds();
  r.inexact_nodes = inodes.counts().total();
  r.inexact_arcs = iarcs.counts().total();
  const SkeletonScene& sk = inexact.skeleton_scene();
  std::vector<std::string> igaps;
  r.inexact_skeleton_violations = check_nodes(inodes).size() + check_nodes_exact(sk, inodes).size() +
                                  check_arcs(sk, inodes, iarcs, &igaps).size() + inodes.counts().inexact_failures +
                                  iarcs.counts().inexact_failures;
  r.inexact_gaps = igaps.size();
  r.nodes_missing = nodes_not_in(exact_nodes, inodes);
  r.nodes_extra = nodes_not_in(inodes, exact_nodes);
}

/// The same links with the predicates in double: time, checker violations, and the (vertex,
/// polygon) regions that differ from the exact ones.
void measure_inexact_links(Row& r, Skeleton& skeleton, const std::vector<PointView>& views) {
  const SkeletonScene& sk = skeleton.skeleton_scene();
  const std::size_t polygons = skeleton.scene().polygons.size();
  PointViewer& viewer = skeleton.point_viewer();
  PointViewer inexact(sk, Predicates::inexact);
  auto t4 = Clock::now();
  std::vector<std::optional<PointView>> inexact_views(sk.vertices().size());
  parallel_for(inexact_views.size(), resolve_threads(skeleton.options().threads), [&](std::size_t v, unsigned) {
    try {
      inexact_views[v] = inexact.view(sk.point(static_cast<int>(v)));
    } catch (const std::logic_error&) {
      // the view itself failed: one violation
    }
  });
  auto t5 = Clock::now();
  r.inexact_link_seconds = std::chrono::duration<double>(t5 - t4).count();
  for (std::size_t v = 0; v < inexact_views.size(); ++v) {
    if (!inexact_views[v]) {
      ++r.inexact_violations;
      r.inexact_differing += polygons;
      continue;
    }
    r.inexact_violations += check_point_view(inexact, *inexact_views[v]).size();
    for (std::size_t q = 0; q < polygons; ++q) {
      std::vector<ChainSegment> want = canonical_chain(viewer.visible_region(views[v], static_cast<int>(q)).point_loops());
      try {
        if (canonical_chain(inexact.visible_region(*inexact_views[v], static_cast<int>(q)).point_loops()) != want)
          ++r.inexact_differing;
      } catch (const std::logic_error&) {
        ++r.inexact_differing;
      }
    }
  }
}

void write_csv(const std::vector<Row>& rows, const std::string& out) {
std::ostringstream csv;
csv << "copies,polygons,vertices,edges,nodes,node_seconds,vv_seconds,face_seconds,vee_seconds,e4_seconds,node_bytes,"
       "global_arcs,arcs_ev,arcs_eee,arcs_fv,arcs_fe,arc_seconds,arc_bytes,gaps,ev_arcs,vertex_polygon_links,link_seconds,link_bytes,violations,inexact_link_seconds,inexact_violations,"
       "inexact_differing_regions,inexact_nodes,nodes_missing,nodes_extra,inexact_node_seconds,inexact_node_bytes,"
       "inexact_arcs,inexact_arc_seconds,inexact_arc_bytes,inexact_skeleton_violations,inexact_gaps\n";
for (const Row& r : rows)
  csv << r.copies << ',' << r.polygons << ',' << r.vertices << ',' << r.edges << ',' << r.nodes << ','
      << r.node_seconds << ',' << r.node_phase[0] << ',' << r.node_phase[1] << ',' << r.node_phase[2] << ','
      << r.node_phase[3] << ',' << r.node_bytes << ',' << r.global_arcs << ',' << r.arc_types[0] << ','
      << r.arc_types[1] << ',' << r.arc_types[2] << ',' << r.arc_types[3] << ',' << r.arc_seconds << ','
      << r.arc_bytes << ',' << r.gaps << ',' << r.arcs << ',' << r.links << ',' << r.link_seconds << ','
      << r.link_bytes << ',' << r.violations << ',' << r.inexact_link_seconds << ',' << r.inexact_violations << ','
      << r.inexact_differing << ',' << r.inexact_nodes << ',' << r.nodes_missing << ',' << r.nodes_extra << ','
      << r.inexact_node_seconds << ',' << r.inexact_node_bytes << ',' << r.inexact_arcs << ','
      << r.inexact_arc_seconds << ',' << r.inexact_arc_bytes << ',' << r.inexact_skeleton_violations << ','
      << r.inexact_gaps << '\n';
write_text_file(out + "/bench_skeleton.csv", csv.str());
}

void write_memory_plot(const std::vector<Row>& rows, const std::string& out) {
LogLogPlot plot;
plot.title = "Visibility Skeleton of replicated furnished rooms: memory";
plot.x_label = "rooms";
plot.y_label = "heap bytes";
PlotSeries node_series{"nodes", {}, {}, true}, link_series{"vertex links (EV arcs)", {}, {}, true},
    arc_series{"arcs (pair trees)", {}, {}, true};
for (const Row& r : rows) {
  arc_series.x.push_back(r.copies);
  arc_series.y.push_back(static_cast<double>(r.arc_bytes));
  node_series.x.push_back(r.copies);
  node_series.y.push_back(static_cast<double>(r.node_bytes));
  link_series.x.push_back(r.copies);
  link_series.y.push_back(static_cast<double>(r.link_bytes));
}
plot.series = {node_series, arc_series, link_series};
write_text_file(out + "/bench_skeleton_memory.svg", plot.to_svg());

}

void print_json(const std::vector<Row>& rows) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const Row& r : rows)
      j.push_back({{"copies", r.copies},
                   {"polygons", r.polygons},
                   {"vertices", r.vertices},
                   {"edges", r.edges},
                   {"nodes", r.nodes},
                   {"node_seconds", r.node_seconds},
                   {"node_phase_seconds", {{"vv", r.node_phase[0]}, {"face", r.node_phase[1]}, {"vee", r.node_phase[2]}, {"e4", r.node_phase[3]}}},
                   {"node_bytes", r.node_bytes},
                   {"arcs", {{"total", r.global_arcs}, {"EV", r.arc_types[0]}, {"EEE", r.arc_types[1]}, {"Fv", r.arc_types[2]},
                             {"FE", r.arc_types[3]}, {"seconds", r.arc_seconds}, {"bytes", r.arc_bytes}, {"gaps", r.gaps}}},
                   {"ev_arcs", r.arcs},
                   {"vertex_polygon_links", r.links},
                   {"link_seconds", r.link_seconds},
                   {"link_bytes", r.link_bytes},
                   {"violations", r.violations},
                   {"inexact", {{"link_seconds", r.inexact_link_seconds},
                                {"violations", r.inexact_violations},
                                {"differing_regions", r.inexact_differing},
                                {"nodes", r.inexact_nodes},
                                {"nodes_missing", r.nodes_missing},
                                {"nodes_extra", r.nodes_extra},
                                {"node_seconds", r.inexact_node_seconds},
                                {"node_bytes", r.inexact_node_bytes},
                                {"arcs", r.inexact_arcs},
                                {"arc_seconds", r.inexact_arc_seconds},
                                {"arc_bytes", r.inexact_arc_bytes},
                                {"skeleton_violations", r.inexact_skeleton_violations},
                                {"gaps", r.inexact_gaps}}}});
    std::cout << j.dump(2) << '\n';
}

void print_tables(const BenchOptions& o, const std::vector<Row>& rows) {
  std::cout << "penumbra bench skeleton: " << (o.scene.empty() ? std::string("the furnished room") : o.scene)
            << " replicated (memory: heap growth)\n\n"
            << "| rooms | polygons | vertices | edges | nodes | node s (VV / face / VEE / E4) | node bytes "
               "| arcs (EV / EEE / Fv / FE) | arc s | arc bytes | gaps | link EV arcs | links | link s | link bytes | violations | inexact link s | exact / inexact | inexact violations "
               "| inexact regions differing |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
               "| --- | --- |\n";
  for (const Row& r : rows)
    std::cout << "| " << r.copies << " | " << r.polygons << " | " << r.vertices << " | " << r.edges << " | " << r.nodes
              << " | " << r.node_seconds << " (" << r.node_phase[0] << " / " << r.node_phase[1] << " / "
              << r.node_phase[2] << " / " << r.node_phase[3] << ") | " << r.node_bytes << " | " << r.global_arcs << " ("
              << r.arc_types[0] << " / " << r.arc_types[1] << " / " << r.arc_types[2] << " / " << r.arc_types[3]
              << ") | " << r.arc_seconds << " | " << r.arc_bytes << " | " << r.gaps << " | " << r.arcs << " | "
              << r.links << " | " << r.link_seconds << " | " << r.link_bytes << " | " << r.violations << " | "
              << r.inexact_link_seconds << " | " << r.link_seconds / r.inexact_link_seconds << " | "
              << r.inexact_violations << " | " << r.inexact_differing << " |\n";
  std::cout << "\nNodes and arcs with their line traces in double (`--predicates inexact`; violations: the exact "
               "checker on them)\n\n"
            << "| rooms | nodes | inexact nodes | missing | extra | node s | inexact node s | exact / inexact | inexact "
               "node bytes | inexact arcs | inexact arc s | inexact violations | inexact gaps |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Row& r : rows)
    std::cout << "| " << r.copies << " | " << r.nodes << " | " << r.inexact_nodes << " | " << r.nodes_missing << " | "
              << r.nodes_extra << " | " << r.node_seconds << " | " << r.inexact_node_seconds << " | "
              << r.node_seconds / r.inexact_node_seconds << " | " << r.inexact_node_bytes << " | " << r.inexact_arcs
              << " | " << r.inexact_arc_seconds << " | " << r.inexact_skeleton_violations << " | " << r.inexact_gaps
              << " |\n";
}

} // namespace

int bench_skeleton(const BenchOptions& o) {
  std::vector<int> sizes = parse_copies(o.copies);
  const Scene room = o.scene.empty() ? furnished_room() : load_scene(o.scene);
  // Copies side by side along x, one unit apart
  Rational lo = room.vertices.front().x, hi = lo;
  for (const Point_3& p : room.vertices) {
    if (p.x < lo) lo = p.x;
    if (p.x > hi) hi = p.x;
  }
  const Vector_3 step{hi - lo + 1, 0, 0};
  std::vector<Row> rows;
  for (int copies : sizes) {
    Row r;
    r.copies = copies;
    Scene scene = replicate(room, copies, step);
    SkeletonOptions options;
    if (!o.quiet) options.progress = [](const std::string& line) { std::cerr << line << '\n'; };
    Skeleton skeleton(scene, options);
    r.polygons = scene.polygons.size();
    r.vertices = skeleton.skeleton_scene().vertices().size();
    r.edges = skeleton.skeleton_scene().edges().size();
    const std::vector<PointView> views = measure_exact(r, skeleton);
    measure_inexact_skeleton(r, scene, skeleton.nodes(), options);
    measure_inexact_links(r, skeleton, views);
    rows.push_back(r);
    if (!o.json && !o.quiet)
      std::cerr << "penumbra bench skeleton: " << copies << " room(s): nodes " << r.node_seconds << " s, arcs "
                << r.arc_seconds << " s, links " << r.link_seconds << " s\n";
  }
  write_csv(rows, o.out);
  write_memory_plot(rows, o.out);
  if (o.json) {
    print_json(rows);
    return 0;
  }
  print_tables(o, rows);
  std::cout << "\nwrote " << o.out << "/bench_skeleton.csv and " << o.out << "/bench_skeleton_memory.svg\n";
  return 0;
}

} // namespace penumbra::cli
