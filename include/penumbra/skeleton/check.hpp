#pragma once
// The consistency checker of `penumbra skeleton --check` (issue 6, item 5): invariants of the nodes
// and of every vertex's links (paper sec. 2.1), each violation described in words. Exact.

#include "penumbra/skeleton/node_finder.hpp"
#include "penumbra/skeleton/point_view.hpp"

#include <string>
#include <vector>

namespace penumbra {

/// Violations of a point view's invariants, each one line:
/// - every arc: end directions in its plane, less than a half turn apart counter-clockwise, its
///   edges in that plane, bounding some polygon;
/// - per-polygon storage symmetric: a polygon lists an arc with side s exactly when it is among the
///   arc's extremities on side s and not on the other side, and is seen from the front;
/// - no two arcs of one plane overlap;
/// - every polygon's arcs close into loops on its plane (the region is well formed).
std::vector<std::string> check_point_view(const PointViewer& viewer, const PointView& view);

/// The links of every scene vertex, checked, with their totals.
struct VertexLinkCheck {
  std::size_t vertices = 0, arcs = 0, links = 0; ///< views, arcs in them, (vertex, polygon) links
  std::vector<std::string> violations;
};
VertexLinkCheck check_vertex_links(const PointViewer& viewer);

/// Violations of the nodes' invariants (SkeletonNodes::is_valid), one per line.
std::vector<std::string> check_nodes(const SkeletonNodes& nodes);

} // namespace penumbra
