#pragma once
// Finding the nodes of the Visibility Skeleton by nested loops over vertices, edges and faces
// (paper sec. 2: "first simple cases (VV and face nodes) are found, and subsequent loops over the
// edges allow the identification of VEE and E4 nodes"), each candidate line traced exactly.

#include "penumbra/skeleton/node.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/skeleton/predicates_mode.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include <array>
#include <ostream>
#include <vector>

namespace penumbra {

struct NodeFinderOptions {
  bool use_bvh = true; ///< false: every face is tested for every line (the reference in tests)
  bool e4 = true;      ///< the E4 loop, O(E^4) quadruples before pruning
  /// Drop candidates between the inside of an enclosure (a room) and the outside (exact; false:
  /// the reference in tests)
  bool enclosures = true;
  /// Inexact: each candidate line (constructed exactly) is traced in double; the loops' filters and
  /// the nodes' lines stay exact, parameters are the doubles found. To measure what exactness buys.
  Predicates predicates = Predicates::exact;
  /// Threads for the loops (0: one per core). The nodes are the same whatever the count.
  unsigned threads = 0;
  /// Progress lines of the loops that take more than a second (empty: none).
  ProgressSink progress;
};

class SkeletonNodes {
public:
  /// All nodes of the scene, deduplicated (same line and same generators), in a deterministic
  /// order (by type, then generators, then position along the first generator).
  /// Cost: VV O(V^2), VEE O(V E^2), E4 O(E^4), face nodes O(F E^2 + F^2), each candidate traced.
  static SkeletonNodes find(const SkeletonScene& scene, const NodeFinderOptions& options = {});

  const std::vector<Node>& nodes() const { return m_nodes; }
  const NodeCounts& counts() const { return m_counts; }
  /// Seconds spent in the VV, face-plane, VEE and E4 loops (in that order).
  const std::array<double, 4>& phase_seconds() const { return m_seconds; }
  /// Bytes held by the nodes (structures and the exact numbers' limbs).
  std::size_t bytes() const;

  /// Invariants: sorted unique generators, tags; counts agree with nodes; no duplicates.
  bool is_valid(std::ostream* why = nullptr) const;

private:
  std::vector<Node> m_nodes;
  NodeCounts m_counts;
  std::array<double, 4> m_seconds{};
};

} // namespace penumbra
