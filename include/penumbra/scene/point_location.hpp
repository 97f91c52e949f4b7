#pragma once
// Which polygons of a scene a point lies on, exactly: for query points given by coordinates and a
// normal (`penumbra ff`'s update method, `penumbra reference`).

#include "penumbra/scene/scene.hpp"

#include <vector>

namespace penumbra {

/// Indices into Scene::polygons of the polygons whose closed region contains p, in increasing
/// order. Exact. Degenerate: a point on an edge or vertex is in every polygon that edge or vertex
/// bounds; coincident polygons (the Cornell light in its ceiling) both contain their common points.
/// Cost: O(total vertices) exact operations.
std::vector<int> polygons_containing(const Scene& scene, const Point_3& p);
/// Whether the closed region of polygon `polygon` (an index into Scene::polygons) contains p: on
/// its plane, inside or on its boundary. Exact. Cost: O(its vertices).
bool polygon_contains(const Scene& scene, int polygon, const Point_3& p);

/// Where a query point with a normal lies on a scene.
struct PointLocation {
  enum class Kind {
    on_front,    ///< on a polygon whose front normal has positive dot with the query's normal
    facing_away, ///< only on polygons whose normal has zero or negative dot with it
    off_surface, ///< on no polygon
  };
  Kind kind = Kind::off_surface;
  int polygon = -1; ///< on_front: the first such polygon (index into Scene::polygons); else -1
};

/// Among the polygons whose closed region holds p and whose front faces n, the one whose normal is
/// most nearly along n (at a corner shared by a floor and a slightly tilted wall, a point given with
/// the wall's normal is the wall's); ties go to the first in Scene::polygons order (by number and
/// part). Exact. Throws std::invalid_argument if n is zero.
PointLocation locate_point(const Scene& scene, const Point_3& p, const Vector_3& n);

} // namespace penumbra
