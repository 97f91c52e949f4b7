#pragma once
// Edge adjacency of the scene's polygons (the paper's winged-edge role, sec. 7.1): which faces
// share an edge, which edges are on a boundary or non-manifold. Built with OpenMesh, one halfedge
// mesh per object; OpenMesh stays inside src/scene/adjacency.cpp.

#include "penumbra/scene/scene.hpp"

#include <vector>

namespace penumbra {

struct SceneEdge {
  int v0 = 0, v1 = 0;        ///< scene vertex indices, v0 < v1
  int object = 0;            ///< edges of different objects are never merged
  std::vector<int> polygons; ///< indices into Scene::polygons of the faces that have this edge, sorted
};

class Adjacency {
public:
  /// Build from a valid scene. Faces OpenMesh cannot attach (they would make an edge non-manifold
  /// or flip orientation across an edge) are attached with their own vertex copies; their shared
  /// edges are listed in non_manifold_edges() and reported as warnings by the caller.
  static Adjacency build(const Scene& scene);

  const std::vector<SceneEdge>& edges() const { return m_edges; }
  /// Polygons sharing an edge with polygon p (sorted, without p).
  std::vector<int> neighbours(int p) const;
  /// Edges with one face (the open front of a box, a lone quad).
  std::size_t boundary_edge_count() const;
  /// Edges OpenMesh could not make manifold: more than two faces, or two faces of opposite
  /// orientation (a face whose normal is flipped against its neighbour's).
  const std::vector<int>& non_manifold_edges() const { return m_non_manifold; }
  /// Number of halfedge meshes built (one per object with polygons) and faces they hold.
  std::size_t mesh_count() const { return m_mesh_count; }

  /// Invariants: every polygon edge appears once per (object, v0, v1); polygons lists sorted.
  bool is_valid(const Scene& scene, std::ostream* why = nullptr) const;

private:
  std::vector<SceneEdge> m_edges;
  std::vector<std::vector<int>> m_polygon_edges; // per polygon: indices into m_edges
  std::vector<int> m_non_manifold;
  std::size_t m_mesh_count = 0;
};

} // namespace penumbra
