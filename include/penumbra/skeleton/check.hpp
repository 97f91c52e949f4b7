#pragma once
// The consistency checker of `penumbra skeleton --check` (paper sec. 2, DDP97): invariants of the nodes
// and of every vertex's links (paper sec. 2.1), each violation described in words. Exact.

#include "penumbra/progress.hpp"
#include "penumbra/skeleton/arcs.hpp"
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

/// The links of every scene vertex, checked, with their totals; the views on `threads` threads (0:
/// one per core), the same totals and violations, in vertex order, whatever the count; progress
/// lines when it takes more than a second.
struct VertexLinkCheck {
  std::size_t vertices = 0, arcs = 0, links = 0; ///< views, arcs in them, (vertex, polygon) links
  std::vector<std::string> violations;
};
VertexLinkCheck check_vertex_links(const PointViewer& viewer, unsigned threads = 1, const ProgressSink& progress = {});

/// Violations of the nodes' invariants (SkeletonNodes::is_valid), one per line.
std::vector<std::string> check_nodes(const SkeletonNodes& nodes);

/// Each node's line traced again exactly, every face tested (no BVH), its span recomputed from the
/// exact positions of its generators: violations where a generator is not on the line, the line is
/// blocked between them, or its generators, face planes or extremities differ from the node's.
/// What inexact predicates get wrong (`--predicates inexact`); in exact mode a cross-check of the
/// BVH and of the recorded parameters.
std::vector<std::string> check_nodes_exact(const SkeletonScene& scene, const SkeletonNodes& nodes);

/// Violations of the global arcs' invariants, one per line:
/// - every arc's end nodes exist and lie on its support with its generators (exact incidence);
/// - node -> arc adjacency is symmetric, and no two arcs share a support and their ordered end nodes;
/// - per-pair storage symmetric: an arc with extremities P, Q is in P's tree under Q and in Q's
///   under P (or among the null arcs), and nowhere else; likewise the vertex trees of EV and Fv arcs;
/// - an arc's extremities are polygons its end nodes reach: their extremities, faces of their
///   generators and of the edges they meet in their planes, or polygons sharing a vertex with their
///   extremities (a hit moving off an edge); otherwise a node inside the arc is missing;
/// - the catalogue of an untagged node off every face plane whose free segment ends at no generator:
///   VV(v1, v2) has, for each edge e at v1 (and likewise at v2), exactly one arc EV(v2, e) if e is a
///   silhouette for v2 - v1, or if e is crossed, both its faces face v2 (lines then land on e) and
///   v1 is an object's corner or on a flat sheet; none otherwise (at a room's corner such lines
///   run into the room and out at once), and no rule at a saddle; VEE(v, e1, e2) one or two on each of EV(v, e1) and EV(v, e2), and on
///   EEE(e, e1, e2) for an edge e at v the same count as VV's if v is at an end of the span, else one
///   for a silhouette e and none otherwise; E4 one or two on each of its four EEE swaths.
///   (Parameterisable supports, and sliding vertices with one fan and no edge of more than two
///   faces, only: docs/design.md.)
/// The last two rules hold when every contact is tangent or lands on an object at an end of the free
/// segment. With `gaps` given, findings of those two rules go there instead of into the violations
/// (a scene where the node finder is still incomplete is listed, not failed).
std::vector<std::string> check_arcs(const SkeletonScene& scene, const SkeletonNodes& nodes, const SkeletonArcs& arcs,
                                    std::vector<std::string>* gaps = nullptr);

} // namespace penumbra
