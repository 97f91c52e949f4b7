// Fuzz target: visibility events on a receiver (skeleton/events.hpp) against the exact Boolean
// viewer. The bytes are the `view` target's (view_input.hpp): up to six lattice triangles between
// the plane z = 0 and the source, the square [-1, 1]² at z = 4 facing down; the floor [-2, 2]² at
// z = 0 facing up is added as the receiver, so blockers lying in it, touching it or standing in the
// source's plane are common. Checked, for the source's events on the floor:
//   - finding them throws nothing (every internal consistency check holds);
//   - every polyline vertex lies on the floor, and a conic's on the regulus of its three edges;
//   - points just on the two sides of each event have different views, and the kind is the
//     limit the views tend to (tests/skeleton/event_checks.hpp);
//   - nearby floor points no event separates have the same combinatorial view.
// The last two need a complete skeleton: they are skipped where the skeleton checker lists gaps
// (node finder incompleteness on degenerate lattice scenes, which the events inherit).
// fuzz/known_failures/events/ holds an input with no gap that fails the last check: a pencil in
// the plane of two edges of touching objects at their shared vertex is not in the skeleton's
// catalogue, so the event where the silhouette switches from one edge to the other is missing.
#include "view_input.hpp"

#include "../tests/skeleton/event_checks.hpp"
#include "penumbra/skeleton/check.hpp"

#include <string>

using namespace penumbra;
using fuzz::Bytes;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  fuzz::ViewInput input = fuzz::read_view_input(in);
  std::string obj = input.obj + "o floor\nusemtl white\nv -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\nf -4 -3 -2 -1\n";
  LoadResult loaded = load_obj_text(obj, "events.obj", [](const std::string& name) -> std::optional<std::string> {
    if (name == "m.mtl") return std::string("newmtl light\nKe 1 1 1\nnewmtl white\nKd 0.5 0.5 0.5\n");
    return std::nullopt;
  });
  FUZZ_CHECK_MSG(loaded.scene.has_value(), "the generated scene does not load:\n" + obj);
  const Scene& scene = *loaded.scene;
  const int floor = static_cast<int>(scene.polygons.size()) - 1;
  event_checks::EventSetup setup(scene);
  ReceiverEvents events = setup.finder->between(0, floor, 1e-6 * polygon_diameter(scene, floor));
  SkeletonArcs arcs = SkeletonArcs::build(*setup.sk, setup.nodes);
  std::vector<std::string> gaps;
  std::vector<std::string> violations = check_arcs(*setup.sk, setup.nodes, arcs, &gaps);
  FUZZ_CHECK_MSG(violations.empty(), violations.front() + "\n" + obj);
  if (!gaps.empty()) return 0;
  std::vector<std::string> polylines = event_checks::check_polylines(setup, events);
  FUZZ_CHECK_MSG(polylines.empty(), polylines.front() + "\n" + obj);
  // The sides of at most 24 events (a lattice scene has hundreds; the sanitizer replay is bounded)
  ReceiverEvents sampled = events;
  if (sampled.events.size() > 24) {
    sampled.events.clear();
    for (std::size_t k = 0; k < 24; ++k)
      sampled.events.push_back(events.events[(k * 7919 + input.seed) % events.events.size()]);
  }
  event_checks::SideResult sides = event_checks::check_sides(setup, sampled);
  FUZZ_CHECK_MSG(sides.failures.empty(), sides.failures.front() + "\n" + obj);
  event_checks::AwayResult away = event_checks::check_away(setup, events, 6, input.seed);
  FUZZ_CHECK_MSG(away.failures.empty(), away.failures.front() + "\n" + obj);
  return 0;
}
