#pragma once
// Arcs of the Visibility Skeleton: the one-parameter line swaths between nodes (paper sec. 2,
// [DDP97]), stored per polygon pair and per vertex as in DDP98 (paper sec. 2.1). Built globally from
// the nodes: each node's catalogue names the swaths (supports) it lies on, the nodes lying on one
// support are sorted along it exactly, and between two consecutive ones one exact line is traced; if
// the support's generators are tangent contacts on its free segment, that interval is an arc, with
// the polygons at the ends of the free segment as its extremities. docs/design.md, "Skeleton arcs".

#include "penumbra/exact/point.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/skeleton/predicates_mode.hpp"
#include "penumbra/skeleton/node_finder.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <memory>
#include <ostream>
#include <string_view>
#include <vector>

namespace penumbra {

/// Swath types. A swath keeps three of a node's four constraints (a vertex costs 2, an edge 1,
/// lying in a plane 2 and, in that plane, a vertex or an edge's piercing point 1).
enum class ArcType : std::uint8_t {
  EV,  ///< lines through a vertex meeting an edge (a fan in their plane)
  EEE, ///< lines meeting three pairwise skew edges (a piece of a regulus)
  Fv,  ///< lines in a face's plane through a vertex lying in it (a pencil)
  FE,  ///< lines in a face's plane through the point where an edge pierces it (a pencil)
};

inline constexpr std::size_t arc_type_count = 4;
inline constexpr std::array<ArcType, arc_type_count> all_arc_types = {ArcType::EV, ArcType::EEE, ArcType::Fv,
                                                                      ArcType::FE};
std::string_view to_string(ArcType t);

/// The constraints a swath keeps.
struct ArcSupport {
  ArcType type = ArcType::EV;
  int vertex = -1;                    ///< EV, Fv
  std::array<int, 3> edges{-1, -1, -1}; ///< EV, FE: edges[0]; EEE: the three, increasing
  int plane = -1;                     ///< Fv, FE: the smallest-index face of that plane
  friend auto operator<=>(const ArcSupport&, const ArcSupport&) = default;
};

std::string to_string(const ArcSupport& s);

struct Arc {
  ArcSupport support;
  /// End nodes (indices into SkeletonNodes::nodes()), in the support's order; equal for a pencil
  /// holding a single node (the arc turns half way round, back to it).
  std::array<int, 2> nodes{-1, -1};
  /// The line traced inside the arc (point + t·direction): for EV, Fv and FE the point is the
  /// pencil's centre.
  Point_3 point;
  Vector_3 direction;
  /// Polygons at the two ends of the free segment of the arc's lines (-1: null, at infinity), sorted.
  std::array<int, 2> extremities{-1, -1};
  /// Contacts of the arc's lines beyond the support's (a family of lines meeting one more edge, or
  /// lying in a face's plane: degenerate), sorted.
  std::vector<int> extra_vertices, extra_edges, extra_planes;
  std::vector<Degeneracy> tags; ///< sorted, unique
};

struct ArcCounts {
  std::array<std::uint64_t, arc_type_count> by_type{};
  DegeneracyCounts by_tag;
  std::array<std::uint64_t, arc_type_count> supports{}; ///< supports examined, by type
  std::uint64_t degenerate_supports = 0; ///< skipped: EV with the vertex on the edge's line, EEE not pairwise skew
  std::uint64_t lines_traced = 0;
  std::uint64_t filter_faces = 0, filter_exact = 0; ///< as NodeCounts: faces tested, left to the exact test
  /// Nodes at the same place of a support as another (one line, distinct free segments): the
  /// support's intervals are taken between distinct places, the first node standing for the others
  std::uint64_t coincident_nodes = 0;
  std::uint64_t inexact_failures = 0; ///< inexact mode: interval lines whose trace in double failed
  std::uint64_t operator[](ArcType t) const { return by_type[static_cast<std::size_t>(t)]; }
  std::uint64_t total() const;
  /// Adds another count (the findings of another support).
  void add(const ArcCounts& o);
};

class SkeletonArcs {
public:
  /// All arcs of the nodes' catalogues. Exact: every order along a support and every traced line.
  /// Cost: O(N k) supports for N nodes of at most k catalogue entries, each sorted and one exact
  /// trace (BVH candidates) per interval.
  /// Inexact predicates: each interval's line (constructed exactly) traced in double.
  /// Threads (0: one per core): the supports are traced in parallel; the arcs, their order and
  /// the counts do not depend on the count. Progress: lines when it takes more than a second.
  static SkeletonArcs build(const SkeletonScene& scene, const SkeletonNodes& nodes,
                            Predicates predicates = Predicates::exact, unsigned threads = 1,
                            const ProgressSink& progress = {});

  const std::vector<Arc>& arcs() const { return m_arcs; }
  const ArcCounts& counts() const { return m_counts; }
  /// Arcs ending at node n.
  const std::vector<int>& arcs_of_node(int n) const { return m_node_arcs[static_cast<std::size_t>(n)]; }
  /// The balanced tree of polygon P: other polygon Q (-1: null) -> arcs between P and Q (sec. 2.1).
  const std::map<int, std::vector<int>>& polygon_links(int p) const { return m_polygon_links[static_cast<std::size_t>(p)]; }
  /// Arcs with both extremities null (lines escaping both ways).
  const std::vector<int>& null_arcs() const { return m_null_arcs; }
  /// The tree of vertex V: polygon Q (-1: null) -> arcs of the swaths through V (EV, Fv) ending on Q.
  const std::map<int, std::vector<int>>& vertex_links(int v) const { return m_vertex_links[static_cast<std::size_t>(v)]; }
  /// Supports of node n's catalogue: the swaths obtained by relaxing one of its constraints.
  static std::vector<ArcSupport> catalogue(const SkeletonScene& scene, const std::vector<int>& plane_of,
                                           const Node& node);
  /// Whether node n's line lies on the support with all of the support's generators among its own.
  static bool incident(const SkeletonScene& scene, const std::vector<int>& plane_of, const Node& node,
                       const ArcSupport& s);
  /// Polygons a node's line reaches: its extremities and the polygons sharing a vertex with them,
  /// the faces of its vertices, planes and of the edges it meets (sorted). An arc's extremity is
  /// among those of one of its end nodes (the checker's rule).
  static std::vector<int> reached_polygons(const SkeletonScene& scene, const std::vector<int>& plane_of,
                                           const Node& node);
  /// The same polygons by where the node's line reaches them: around each end of its free
  /// segment (the extremity and the polygons sharing a vertex with it), and along it (the faces
  /// of its vertices, planes and the edges it meets). Each list sorted.
  struct ReachedPolygons {
    std::vector<int> lo, hi, along;
  };
  static ReachedPolygons reached_by_end(const SkeletonScene& scene, const std::vector<int>& plane_of, const Node& node);
  /// Built lazily, for one pair: the arcs between polygons P and Q (-1: null), from the catalogues
  /// of the nodes that reach P or Q only (paper sec. 2.1: the solver asks for the transfers that
  /// matter). The same arcs as build()'s polygon_links(P) under Q, with the same end nodes, in
  /// support order. Cost: the shared state (LazyArcs) for one request, then the supports of those
  /// nodes, not of the whole scene. For many pairs keep a LazyArcs.
  static std::vector<Arc> between(const SkeletonScene& scene, const SkeletonNodes& nodes, int p, int q);
  /// plane_of[f]: the smallest-index face in face f's plane. O(F^2) exact tests.
  static std::vector<int> face_planes(const SkeletonScene& scene);
  const std::vector<int>& plane_of() const { return m_plane_of; }

  std::size_t bytes() const;
  double seconds() const { return m_seconds; }

private:
  std::vector<Arc> m_arcs;
  ArcCounts m_counts;
  std::vector<std::vector<int>> m_node_arcs;
  std::vector<std::map<int, std::vector<int>>> m_polygon_links, m_vertex_links;
  std::vector<int> m_null_arcs, m_plane_of;
  double m_seconds = 0;
};

/// Arcs built lazily, pair by pair (paper sec. 2.1), with what every request shares built once: the
/// face planes, each node's contacts, the nodes reaching each polygon; each support traced once, on
/// the first request that needs it, its arcs filed in a tree keyed by their pair of polygons.
class LazyArcs {
public:
  /// Cost: O(F^2) face planes and the contacts of every node; no support is traced.
  LazyArcs(const SkeletonScene& scene, const SkeletonNodes& nodes, Predicates predicates = Predicates::exact);
  ~LazyArcs();
  LazyArcs(LazyArcs&&) noexcept;
  LazyArcs& operator=(LazyArcs&&) noexcept;

  /// The arcs between polygons P and Q (-1: null), as SkeletonArcs::between(). The first request
  /// naming a polygon traces the supports of the nodes reaching it not yet traced and files their
  /// arcs by pair; a pair whose polygons were both named before costs a tree lookup.
  std::vector<Arc> between(int p, int q);
  /// Every arc with polygon P (-1: null) as an extremity, whatever the other: P's trees of every
  /// pair, as between() files them.
  std::vector<Arc> ending_on(int p);
  /// Make between() and ending_on() of these polygons lookups: the supports they would trace,
  /// traced now on `threads` threads (each support into its own list, filed in support order).
  void prepare(const std::vector<int>& polygons, unsigned threads, const ProgressSink* progress = nullptr);
  /// between(), ending_on() and prepare() may be called from several threads at once (one lock;
  /// prepare first, so that the others only read).
  /// Supports traced so far, and the arcs they hold (all pairs').
  std::size_t supports_traced() const;
  std::size_t arcs_traced() const;
  const ArcCounts& counts() const;

private:
  struct State;
  std::unique_ptr<State> m;
};

} // namespace penumbra
