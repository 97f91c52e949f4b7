#pragma once
// The hierarchy of constrained Delaunay triangulations of one planar polygon (paper sec. 3.1,
// Fig. 3, Fig. 5), in the polygon's own 2D plane coordinates (the caller projects).
//
//   root (the polygon, an HPolygon)
//     level 0: the CDT of the polygon, its boundary constrained; each face is a node
//       level 1: a level-0 face that was subdivided owns its own CDT; each of its faces is a node
//         ...
//
// Vertices are shared between levels: one exact point is one VertexId in the hierarchy's vertex
// table.
//
// Matching and anchoring (Fig. 4) go through HEdges. An HEdge is one segment between two vertices,
// shared by every node edge on that segment at every level (and by the two sides of it). When a
// node's CDT puts a vertex inside an edge of the node, the HEdge of that edge is split into
// sub-HEdges, ordered along it; a split HEdge thus records every vertex on its segment. Anchoring
// is then: every leaf that uses a split HEdge receives the split points (by the placement rule
// below), until no leaf edge is split. So after every insertion the leaves are conforming: every
// leaf edge is on the polygon boundary or shared by exactly two leaves.
//
//   before: leaf L and node N share HEdge ab     after: N's CDT put p inside ab, so ab has the
//           N subdivided, p not yet inserted          sub-HEdges ap, pb; anchoring inserts p in L
//        a                                             a
//        |                                             |
//     L  |  N                                       L  p  N      (L: subdivided, or its parent
//        |                                          ...|...       refined, by the placement rule)
//        b                                             b
//
// Placement rule: an insertion at a node whose children are all leaves (or at a leaf) goes into that
// node's CDT (a leaf gets its own CDT: a new level); at a node with a subdivided child it is split
// among the children it meets, recursively. So no subdivided node ever loses its subtree, and a
// point or segment inserted at any level reaches every level below it that holds its position.
// CGAL stays in src/mesh/hierarchical_triangulation.cpp (pimpl).

#include "penumbra/exact/degeneracy.hpp"
#include "penumbra/exact/point.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <vector>

namespace penumbra {

using VertexId = std::uint32_t;
using NodeId = std::uint32_t;
using HEdgeId = std::uint32_t;

/// Where a mesh vertex comes from (DESIGN.md sec. 4, paper sec. 5.3).
enum class ProvenanceKind : std::uint8_t {
  original, ///< a vertex of the polygon
  grid,     ///< a point of a regular subdivision
  maximum,  ///< a light maximum
  event,    ///< on a discontinuity (a visual event); generators name the scene elements
};

struct Provenance {
  ProvenanceKind kind = ProvenanceKind::grid;
  std::vector<std::uint32_t> generators; ///< caller-provided ids (scene vertices, edges), for events
  friend bool operator==(const Provenance&, const Provenance&) = default;
};

struct MeshVertex {
  Point_2 position;
  Provenance provenance;        ///< of the insertion that created the vertex
  std::vector<Degeneracy> tags; ///< sorted, no duplicates
  bool has(Degeneracy d) const;
};

/// A constrained segment as inserted (after validation), with its provenance.
struct MeshConstraint {
  Point_2 a, b;
  Provenance provenance;
};

/// One segment of the hierarchy (paper sec. 3.1, Fig. 4), shared across levels and sides.
struct HEdge {
  VertexId a = 0, b = 0;     ///< a < b
  std::vector<HEdgeId> sub;  ///< empty, or the sub-HEdges tiling ab in order from a to b
  std::vector<NodeId> users; ///< live nodes having ab as an edge (the root for polygon edges)
};

class HierarchicalTriangulation {
public:
  /// The level-0 CDT of a simple polygon (either orientation), boundary constrained.
  /// Throws std::invalid_argument if it has fewer than 3 vertices or is not simple.
  explicit HierarchicalTriangulation(const std::vector<Point_2>& polygon);
  ~HierarchicalTriangulation();
  HierarchicalTriangulation(HierarchicalTriangulation&&) noexcept;
  HierarchicalTriangulation& operator=(HierarchicalTriangulation&&) noexcept;

  /// Insert p into the hierarchy (at the root, by the placement rule), then anchor. Returns p's
  /// vertex (an existing one if p is already a vertex; its provenance is then kept).
  /// Degenerate: a new vertex on two inserted segments is tagged coincident_discontinuities.
  /// Throws std::invalid_argument if p is outside the polygon.
  /// Exact. Cost: one CGAL locate per level crossed, the CDT insertion, a pass over the faces of
  /// the CDT it refines, and anchoring along the split HEdges; O(constraints) for the tag.
  VertexId insert_point(const Point_2& p, Provenance provenance);

  /// Insert p at node `at` (by the placement rule: a leaf is subdivided, a node with only leaf
  /// children has its CDT refined, a node with a subdivided child passes p to the children holding
  /// it), then anchor. Throws std::invalid_argument if `at` is not a live node or p is not in its
  /// closed triangle (the polygon for the root).
  VertexId insert_point(const Point_2& p, Provenance provenance, NodeId at);

  /// Insert the constrained segment ab into the hierarchy (at the root, by the placement rule:
  /// clipped exactly to each child it crosses where a child is subdivided); crossings with other
  /// constraints become vertices. Crossing, overlapping, ending on edges or vertices are accepted.
  /// Degenerate: a vertex on ab that existed before, or that lies on another inserted segment, is
  /// tagged coincident_discontinuities.
  /// Throws std::invalid_argument if a == b or if ab leaves the polygon.
  /// Exact. Cost: the CDT insertions and, for tagging, O(vertices * constraints).
  void insert_segment(const Point_2& a, const Point_2& b, Provenance provenance);

  /// Insert ab at node `at` (placement rule as for insert_point with `at`); ab must lie in at's
  /// closed triangle (in the polygon for the root).
  void insert_segment(const Point_2& a, const Point_2& b, Provenance provenance, NodeId at);

  // Vertices
  std::size_t vertex_count() const;
  const MeshVertex& vertex(VertexId v) const;
  std::optional<VertexId> find_vertex(const Point_2& p) const;
  /// The polygon's vertices, counter-clockwise.
  const std::vector<VertexId>& polygon() const;
  /// The polygon's exact area.
  Rational polygon_area() const;
  const std::vector<MeshConstraint>& constraints() const;

  // Nodes. The root is the polygon; every other live node is a triangle.
  NodeId root() const;
  bool is_alive(NodeId n) const;
  bool is_leaf(NodeId n) const;
  /// 0 for the faces of the polygon's CDT, +1 per subdivision; -1 for the root.
  int level(NodeId n) const;
  std::optional<NodeId> parent(NodeId n) const;
  /// By increasing id. A refined node keeps the ids of the children its refinement left unchanged.
  const std::vector<NodeId>& children(NodeId n) const;
  /// Counter-clockwise corners of a triangle node (precondition: n is not the root).
  const std::array<VertexId, 3>& corners(NodeId n) const;
  /// Live leaves, by increasing id.
  std::vector<NodeId> leaves() const;
  /// Live triangle nodes at a level.
  std::vector<NodeId> nodes_at_level(int level) const;
  int depth() const; ///< the deepest level holding a node
  /// Live leaves whose closed triangle contains p, by increasing id (empty if p is outside).
  /// Cost: one CGAL locate per level.
  std::vector<NodeId> locate(const Point_2& p) const;

  // HEdges (matching, Fig. 4)
  /// HEdges in use. An HEdge nothing refers to any more (no user, not split, not a sub-HEdge: a
  /// CDT edge flipped or split away) is recycled, so an HEdgeId is stable only while it is used.
  std::size_t hedge_count() const;
  const HEdge& hedge(HEdgeId e) const;
  /// The HEdge of edge k of triangle node n, from corner k to corner k + 1.
  HEdgeId edge(NodeId n, std::size_t k) const;
  std::optional<HEdgeId> find_hedge(VertexId u, VertexId w) const;
  /// The vertices strictly inside e, in order from e.a to e.b (the ends of its finest sub-HEdges).
  std::vector<VertexId> split_points(HEdgeId e) const;

  /// Structural checks: each subdivided node is tiled by its children (exact areas), the leaves
  /// tile the polygon, no vertex lies inside a leaf edge, every leaf edge is on the boundary or
  /// shared by exactly two leaves, every constraint is a union of leaf edges, every vertex is a
  /// corner of a leaf; HEdges: each node edge's HEdge has its ends and lists it as a user, sub-HEdges
  /// tile their HEdge along its line, no leaf edge's HEdge is split.
  /// Cost: O(vertices * leaves).
  bool is_valid(std::ostream* why = nullptr) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

} // namespace penumbra
