#pragma once
// Export of a hierarchical triangulation (paper sec. 3.1): its leaf triangles with per-vertex
// values for the PLY writer (DESIGN.md sec. 6, solution.ply), and a debug drawing of its levels,
// each in its own colour (green, blue, red for levels 0, 1, 2, as in the paper's Fig. 3 and 24).

#include "penumbra/io/ply_writer.hpp"
#include "penumbra/mesh/push_pull.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace penumbra {

/// Plane coordinates of the hierarchy to 3D scene coordinates (the caller's projection, inverted).
using PlaneLift = std::function<std::array<double, 3>(const Point_2&)>;

/// Every vertex of h (by VertexId) with its values, and h's live leaves (by increasing id) as
/// triangles of polygon `polygon`. Radiance channel k is values channel k for k < channels; one
/// channel is repeated as grey; missing channels are 0. Colour: encode_srgb of the radiance.
/// Throws std::invalid_argument if values does not hold a value per vertex.
PlyMesh leaf_mesh(const HierarchicalTriangulation& h, const VertexField<Real>& values, const PlaneLift& lift,
                  std::int32_t polygon = 0);

/// The level colours of hierarchy_svg, as "#rrggbb": green, blue, red, then orange, purple, teal,
/// repeating.
std::string level_colour(int level);

/// An SVG drawing (size pixels on the longer side) of h in its plane: the edges of the triangles of
/// each level in level_colour(level), deeper levels on top and thinner, the polygon outline in
/// black, inserted constraints dashed, and a legend.
std::string hierarchy_svg(const HierarchicalTriangulation& h, int size = 640);

} // namespace penumbra
