#pragma once
// An element of the solver's hierarchy (paper sec. 4.1): a convex part of a scene polygon, given by
// exact points, the whole polygon or any triangle of its hierarchical triangulation. Sources and
// receivers of links, views and blocker lists are elements; a lone point is an element too.

#include "penumbra/exact/point.hpp"

#include <vector>

namespace penumbra {

struct Scene;

struct Element {
  int polygon = -1;            ///< index into Scene::polygons; -1 for a point on no polygon
  std::vector<Point_3> points; ///< convex, in the polygon's closed region, counter-clockwise about its normal

  /// The whole polygon `index` of the scene.
  static Element whole(const Scene& scene, int index);
  /// A point, as a receiver element of its own (on polygon `polygon`, or on none).
  static Element point(const Point_3& p, int polygon = -1);
};

} // namespace penumbra
