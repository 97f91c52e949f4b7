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
// table. Matching (Fig. 4): after every insertion the leaves are conforming, i.e. no vertex of the
// hierarchy lies inside an edge of a leaf, so every leaf edge is on the polygon boundary or shared
// by exactly two leaves. This is kept by propagating every point that splits an edge to each leaf
// having that edge on its boundary (a fixpoint over the new vertices), not by explicit HEdge
// objects.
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

class HierarchicalTriangulation {
public:
  /// The level-0 CDT of a simple polygon (either orientation), boundary constrained.
  /// Throws std::invalid_argument if it has fewer than 3 vertices or is not simple.
  explicit HierarchicalTriangulation(const std::vector<Point_2>& polygon);
  ~HierarchicalTriangulation();
  HierarchicalTriangulation(HierarchicalTriangulation&&) noexcept;
  HierarchicalTriangulation& operator=(HierarchicalTriangulation&&) noexcept;

  /// Insert p at the leaves containing it: into the CDT of a leaf's parent when all the parent's
  /// children are leaves (the level is refined), else into a new child CDT of the leaf (a new
  /// level). Then matching. Returns p's vertex (an existing one if p is already a vertex; its
  /// provenance is then kept).
  /// Degenerate: a new vertex on two inserted segments is tagged coincident_discontinuities.
  /// Throws std::invalid_argument if p is outside the polygon.
  /// Exact. Cost: O(leaves) to locate, plus the matching fixpoint.
  VertexId insert_point(const Point_2& p, Provenance provenance);

  /// Insert p in the CDT of node `at`: a leaf is subdivided (new level); a node with only leaf
  /// children has its CDT refined. Throws std::invalid_argument if p is not in at's closed
  /// triangle, if `at` is not a live node, or if `at` has a subdivided child.
  VertexId insert_point(const Point_2& p, Provenance provenance, NodeId at);

  /// Insert the constrained segment ab at the leaves it crosses (same placement rule as
  /// insert_point), clipped exactly to each leaf; crossings with other constraints become vertices.
  /// Crossing, overlapping, ending on edges or vertices are all accepted.
  /// Degenerate: a vertex on ab that existed before, or that lies on another inserted segment, is
  /// tagged coincident_discontinuities.
  /// Throws std::invalid_argument if a == b or if ab leaves the polygon.
  void insert_segment(const Point_2& a, const Point_2& b, Provenance provenance);

  /// Insert ab in the CDT of node `at` (rule as for insert_point with `at`); ab must lie in at's
  /// closed triangle.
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
  const std::vector<NodeId>& children(NodeId n) const;
  /// Counter-clockwise corners of a triangle node (precondition: n is not the root).
  const std::array<VertexId, 3>& corners(NodeId n) const;
  /// Live leaves, by increasing id.
  std::vector<NodeId> leaves() const;
  /// Live triangle nodes at a level.
  std::vector<NodeId> nodes_at_level(int level) const;
  int depth() const; ///< the deepest level holding a node

  /// Structural checks: each subdivided node is tiled by its children (exact areas), the leaves
  /// tile the polygon, no vertex lies inside a leaf edge, every leaf edge is on the boundary or
  /// shared by exactly two leaves, every constraint is a union of leaf edges.
  /// Cost: O(vertices * leaves).
  bool is_valid(std::ostream* why = nullptr) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

} // namespace penumbra
