#pragma once
// The Visibility Skeleton of a scene (paper sec. 2), the one way the program gets global
// visibility: it owns the scene's edge adjacency and skeleton scene, and builds each part on first
// use: the nodes, the global arcs, the lazy (pair by pair) arcs, the pair query, the point views
// and the events on receivers. The CLI's `skeleton` and `events`, `bench skeleton`, the form
// factor queries and the vdhr solver all start here.

#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/skeleton/arcs.hpp"
#include "penumbra/skeleton/events.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"
#include "penumbra/skeleton/node_finder.hpp"
#include "penumbra/skeleton/pairs.hpp"
#include "penumbra/skeleton/point_view.hpp"
#include "penumbra/skeleton/predicates_mode.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace penumbra {

class ExactViewer;

struct SkeletonOptions {
  /// Inexact: the node finder's and the arcs' line traces and the point views' predicates in
  /// double, to measure what exactness buys (constructions stay exact).
  Predicates predicates = Predicates::exact;
  /// Threads for the node finder's loops, the global arcs and the vertex links (0: one per core);
  /// what they find does not depend on it.
  unsigned threads = 0;
  /// Progress lines of the phases that take more than a second (empty: none).
  ProgressSink progress;
};

/// A scene's skeleton. The scene must outlive it. Each accessor builds its part on its first call
/// (the arcs and the pair query need the nodes, which they build first); the first calls are not
/// thread-safe, later reads are. Not copyable: the parts refer to the skeleton scene.
class Skeleton {
public:
  /// Cost: the adjacency and the skeleton scene (vertex fans, edges, face planes, the line BVH).
  /// `contacts`: the scene's (find_contacts) when the caller has them already.
  explicit Skeleton(const Scene& scene, SkeletonOptions options = {},
                    std::optional<std::vector<Contact>> contacts = std::nullopt);
  ~Skeleton();
  Skeleton(const Skeleton&) = delete;
  Skeleton& operator=(const Skeleton&) = delete;

  const Scene& scene() const { return *m_scene; }
  const SkeletonOptions& options() const { return m_options; }
  const Adjacency& adjacency() const { return m_adjacency; }
  const SkeletonScene& skeleton_scene() const { return m_skeleton_scene; }

  /// Every node (SkeletonNodes::find with the options' predicates and threads).
  const SkeletonNodes& nodes();
  /// Every arc of the scene (SkeletonArcs::build), built from the nodes.
  const SkeletonArcs& arcs();
  /// The arcs pair by pair, traced on request (LazyArcs).
  LazyArcs& lazy_arcs();
  /// The scene's contacts (find_contacts), which the pair query and the events use.
  const std::vector<Contact>& contacts();
  /// Which polygon pairs some line of the skeleton joins (paper sec. 4.1; VisiblePairs::build).
  const VisiblePairs& visible_pairs();
  /// Views of points read off the skeleton (paper sec. 4.2.1).
  PointViewer& point_viewer();
  /// The events on receivers; their kinds come from `viewer` (the exact Boolean viewer), which
  /// must outlive the finder.
  EventFinder events(const ExactViewer& viewer);
  /// The same reading its arcs from `arcs` (from event_arcs()), which finders may share.
  EventFinder events(const ExactViewer& viewer, std::shared_ptr<LazyArcs> arcs);
  /// New lazy arcs over this skeleton's nodes, exact, for finders to share.
  std::shared_ptr<LazyArcs> event_arcs();

  /// Seconds the nodes and the global arcs took to build (0 until built).
  double node_seconds() const { return m_node_seconds; }
  double arc_seconds() const { return m_arc_seconds; }

private:
  const Scene* m_scene;
  SkeletonOptions m_options;
  Adjacency m_adjacency;
  SkeletonScene m_skeleton_scene;
  std::optional<std::vector<Contact>> m_contacts;
  std::optional<SkeletonNodes> m_nodes;
  std::optional<SkeletonArcs> m_arcs;
  std::unique_ptr<LazyArcs> m_lazy;
  std::optional<VisiblePairs> m_pairs;
  std::unique_ptr<PointViewer> m_point_viewer;
  double m_node_seconds = 0, m_arc_seconds = 0;
};

} // namespace penumbra
