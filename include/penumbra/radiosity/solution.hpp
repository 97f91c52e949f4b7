#pragma once
// A view-independent radiosity solution as the outputs see it: leaf triangles of every polygon's
// hierarchy with per-vertex outgoing radiance. Both solvers (hsa91, vdhr) produce it; the PLY
// writer, the renderer and the report read it. Ref: DESIGN.md sec. 6 (solution.ply).

#include "penumbra/scene/scene.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace penumbra {

struct SolutionMesh {
  using Vec3 = std::array<double, 3>;
  std::vector<Vec3> positions;               ///< vertex positions (rounded from exact geometry)
  std::vector<Rgb> radiance;                 ///< linear outgoing radiance B/π per vertex, W/(m² sr)
  std::vector<std::array<int, 3>> triangles; ///< counter-clockwise seen from the front
  std::vector<int> triangle_polygon;         ///< the scene polygon number of each triangle
  std::vector<int> triangle_level;           ///< depth of the triangle in its hierarchy (0: unsubdivided)
  std::vector<bool> triangle_emitter;        ///< the triangle belongs to a light source
  /// Per triangle and edge k (corner k to corner k + 1): the mesh constraint it lies on, if any.
  /// Empty when the solver does not say (hsa91's meshes have no constraints).
  enum class EdgeKind : std::uint8_t { free, contact, discontinuity };
  std::vector<std::array<EdgeKind, 3>> triangle_edges;
};

} // namespace penumbra
