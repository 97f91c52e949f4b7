// penumbra events SCENE --source I --receiver J [--json] [--polyline-tolerance D]: the visibility
// events between a source and a receiver polygon as curves on the receiver (paper sec. 6.2-6.3),
// from the Visibility Skeleton's arcs (skeleton/events.hpp).
#include "commands.hpp"

#include "penumbra/scene/load.hpp"
#include "penumbra/skeleton/skeleton.hpp"
#include "penumbra/view/visible_region.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <sstream>

namespace penumbra::cli {

namespace {

struct EventsOptions {
  std::string scene;
  int source = -1, receiver = -1;
  bool json = false, two_sided = false;
  double tolerance = 1e-6; ///< a fraction of the receiver's diameter
};

template <class T>
std::string exact_text(const T& x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

nlohmann::ordered_json doubles(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
nlohmann::ordered_json doubles(const QuadraticPoint_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

nlohmann::ordered_json generator_json(const SkeletonScene& sk, const EventGenerator& g) {
  static constexpr const char* kinds[] = {"vertex", "edge", "plane"};
  nlohmann::ordered_json j{{"kind", kinds[static_cast<int>(g.kind)]}, {"role", to_string(g.role)}};
  switch (g.kind) {
  case EventGenerator::Kind::vertex:
    j["vertex"] = g.index;
    j["at"] = doubles(sk.point(g.index));
    break;
  case EventGenerator::Kind::edge: {
    const SkeletonEdge& e = sk.edges()[static_cast<std::size_t>(g.index)];
    j["vertices"] = {e.v0, e.v1};
    j["polygons"] = e.faces;
    break;
  }
  case EventGenerator::Kind::plane:
    j["polygon"] = g.index;
    break;
  }
  return j;
}

/// What the event comes from: an arc (its swath type), a node lying in the receiver's plane (its
/// node type), or a polygon passing through the receiver ("crossing").
std::string origin_of(const SkeletonNodes& nodes, const ReceiverEvent& e) {
  if (e.node >= 0) return std::string(to_string(nodes.nodes()[static_cast<std::size_t>(e.node)].type));
  if (e.crossing_polygon >= 0) return "crossing";
  return std::string(to_string(e.support.type));
}

nlohmann::ordered_json event_json(const SkeletonScene& sk, const SkeletonNodes& nodes, const ReceiverEvent& e) {
  nlohmann::ordered_json j;
  j["type"] = origin_of(nodes, e);
  j["shape"] = to_string(e.shape);
  j["kind"] = to_string(e.kind);
  if (e.node >= 0)
    j["node"] = e.node;
  else if (e.crossing_polygon >= 0)
    j["crossing_polygon"] = e.crossing_polygon;
  else
    j["arc"] = {{"support", to_string(e.support)}, {"nodes", e.nodes}};
  nlohmann::ordered_json gens = nlohmann::ordered_json::array();
  for (const EventGenerator& g : e.generators) gens.push_back(generator_json(sk, g));
  j["generators"] = gens;
  nlohmann::ordered_json tags = nlohmann::ordered_json::array();
  for (Degeneracy d : e.tags) tags.push_back(to_string(d));
  j["tags"] = tags;
  nlohmann::ordered_json ends = nlohmann::ordered_json::array();
  for (const EventEnd& end : e.ends) {
    nlohmann::ordered_json x{{"exact", exact_text(end.exact)}, {"at", doubles(end.exact)}, {"node", end.node}};
    if (end.rounded) x["inserted"] = exact_text(end.rational);
    x["rounded"] = end.rounded;
    ends.push_back(x);
  }
  j["ends"] = ends;
  j["sample"] = exact_text(e.sample);
  if (std::optional<StabbingLine> l = stabbing_line(sk, nodes, e, e.sample))
    j["line"] = {{"point", exact_text(l->point)}, {"direction", exact_text(Point_3{} + l->direction)}};
  if (!e.conic.empty()) {
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (const Rational& x : e.conic) c.push_back(to_string(x));
    j["conic"] = c;
  }
  j["polyline_vertices"] = e.polyline.size();
  nlohmann::ordered_json line = nlohmann::ordered_json::array();
  for (const Point_3& x : e.polyline) line.push_back(doubles(x));
  j["polyline"] = line;
  j["polyline_bound"] = e.polyline_bound;
  if (!e.coincident.empty()) {
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (const auto& [support, nodes] : e.coincident) c.push_back({{"support", to_string(support)}, {"nodes", nodes}});
    j["coincident"] = c;
  }
  return j;
}

std::vector<int> parts_of(const Scene& scene, int number) {
  std::vector<int> out;
  for (std::size_t i = 0; i < scene.polygons.size(); ++i)
    if (scene.polygons[i].number == number) out.push_back(static_cast<int>(i));
  return out;
}

int run_events(const EventsOptions& o) {
  if (!(o.tolerance > 0) || !(o.tolerance < 1))
    bad_option("events", "--polyline-tolerance", "must be a fraction of the receiver's diameter in (0, 1)");
  Scene scene = load_scene(o.scene, LoadOptions{o.two_sided});
  auto polygon = [&](const char* option, int number) {
    std::vector<int> parts = parts_of(scene, number);
    if (parts.empty())
      bad_option("events", option,
                 "no polygon numbered " + std::to_string(number) + " in " + o.scene + " (polygons are 0.." +
                     std::to_string(scene.face_statements - 1) + ", numbered in the order of its f statements)");
    return parts;
  };
  std::vector<int> sources = polygon("--source", o.source), receivers = polygon("--receiver", o.receiver);
  if (o.source == o.receiver) bad_option("events", "--receiver", "is the source: a polygon casts no events on itself");

  Skeleton skeleton(scene);
  const SkeletonScene& sk = skeleton.skeleton_scene();
  const SkeletonNodes& nodes = skeleton.nodes();
  ExactViewer viewer(scene);
  EventFinder finder = skeleton.events(viewer);

  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (int s : sources)
    for (int r : receivers) {
      double tolerance = o.tolerance * polygon_diameter(scene, r);
      ReceiverEvents ev = finder.between(s, r, tolerance);
      if (!o.json) {
        std::cout << "source " << s << " -> receiver " << r << ": " << ev.events.size() << " events (" << ev.arcs
                  << " arcs, " << ev.on_boundary << " on the receiver's boundary, " << ev.coincident << " coincident)"
                  << (ev.facing ? "" : ", not facing") << '\n';
        for (const ReceiverEvent& e : ev.events) {
          std::string from = e.node >= 0               ? origin_of(nodes, e) + " node " + std::to_string(e.node)
                             : e.crossing_polygon >= 0 ? "polygon " + std::to_string(e.crossing_polygon) + " crossing"
                                                       : to_string(e.support);
          std::cout << "  " << to_string(e.kind) << ' ' << from << ' ' << to_string(e.shape) << " from "
                    << doubles(e.ends[0].exact).dump() << " to " << doubles(e.ends[1].exact).dump();
          if (e.shape == EventShape::conic)
            std::cout << ", " << e.polyline.size() << "-vertex polyline within " << e.polyline_bound;
          for (Degeneracy d : e.tags) std::cout << " [" << to_string(d) << ']';
          std::cout << '\n';
        }
        continue;
      }
      nlohmann::ordered_json j;
      j["source"] = s;
      j["receiver"] = r;
      j["facing"] = ev.facing;
      j["frame"] = {{"origin", exact_text(ev.frame.origin)},
                    {"u", exact_text(Point_3{} + ev.frame.u)},
                    {"v", exact_text(Point_3{} + ev.frame.v)}};
      j["polyline_tolerance"] = tolerance;
      nlohmann::ordered_json outline = nlohmann::ordered_json::array();
      for (const Point_3& x : scene.points_of(scene.polygons[static_cast<std::size_t>(r)]))
        outline.push_back(doubles(x));
      j["receiver_outline"] = outline;
      j["arcs"] = ev.arcs;
      j["on_boundary"] = ev.on_boundary;
      j["coincident"] = ev.coincident;
      j["in_receiver_plane"] = ev.in_receiver_plane;
      j["plane_nodes"] = ev.plane_nodes;
      j["clipped"] = ev.clipped;
      j["pieces"] = ev.pieces;
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const ReceiverEvent& e : ev.events) list.push_back(event_json(sk, nodes, e));
      j["events"] = list;
      all.push_back(j);
    }
  if (o.json) std::cout << (all.size() == 1 ? all[0] : all).dump() << '\n';
  return ok;
}

} // namespace

void register_events(CLI::App& app, Outcome& outcome) {
  auto* cmd =
      app.add_subcommand("events", "The visibility events between a source and a receiver, as curves on the receiver");
  static EventsOptions options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "Scene file: OBJ (with MTL) or MGF")->required();
  cmd->add_option("--source", opts->source, "Source polygon number (0-based, in the order of the f statements)")
      ->required();
  cmd->add_option("--receiver", opts->receiver, "Receiver polygon number")->required();
  cmd->add_flag("--json", opts->json, "One JSON object (an array of them if a polygon was split into parts)");
  cmd->add_option("--polyline-tolerance", opts->tolerance,
                  "Largest distance of a conic's polyline from the conic, as a fraction of the receiver's diameter")
      ->capture_default_str();
  cmd->add_flag("--two-sided", opts->two_sided, two_sided_help);
  cmd->callback([&outcome, opts] { outcome.code = run_events(*opts); });
}

} // namespace penumbra::cli
