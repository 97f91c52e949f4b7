#pragma once
// Splitting a simple 2D polygon into triangles, for the loader's non-planar faces.

#include "penumbra/exact/point.hpp"

#include <array>
#include <optional>
#include <vector>

namespace penumbra::internal {

enum class EarClipping {
  simple,        ///< the polygon is simple: no other vertex may touch an ear
  weakly_simple, ///< positions may repeat (a seam walked both ways): copies of an ear's corners are ignored
};

/// Triangulate a simple polygon by ear clipping, exactly. Vertices may be in either orientation;
/// triangles come out in the polygon's own orientation, as index triples. The first ear tried is
/// at vertex 1, so a convex quad is split along its diagonal 0-2 (deterministic).
/// Collinear vertices are kept (they become vertices of a neighbouring triangle).
/// Returns nullopt if the polygon is not simple enough to clip. Cost: O(n^2 r), r = reflex vertices.
/// With EarClipping::weakly_simple the result is a candidate the caller must validate.
std::optional<std::vector<std::array<int, 3>>> ear_clip(const std::vector<Point_2>& polygon,
                                                        EarClipping kind = EarClipping::simple);

/// Triangulate a planar simple 3D polygon (a scene polygon's points, counter-clockwise about
/// `normal`) by ear_clip in the coordinate plane its normal dominates, flipped so that the projection
/// keeps the polygon's orientation; index triples into `points`. Exact. Returns nullopt where
/// ear_clip does (the loader's polygons never do). Cost: as ear_clip.
std::optional<std::vector<std::array<int, 3>>> triangulate_planar(const std::vector<Point_3>& points,
                                                                  const Vector_3& normal);

} // namespace penumbra::internal
