#pragma once
// Source refinement (paper sec. 5.3, Fig. 17): when a source element is subdivided, the view each
// of its children has from a point is the parent's view clipped to the child, exactly, in the
// source's plane: no new visibility computation. Every vertex keeps its stabbing line's
// generators; the source's own generators are renamed to the child's (its vertex j, its edge j),
// and vertices where the parent's boundary crosses a child's edge get that edge as a generator.

#include "penumbra/view/element.hpp"
#include "penumbra/view/visible_region.hpp"

#include <vector>

namespace penumbra {

struct Scene;

/// The views of `children` (scene: the parent view's, for its blockers' edges) (convex parts of `source`,
/// counter-clockwise like it, tiling it) from the parent view's viewpoint, each the parent's region clipped to the
/// child: the sum of their vector areas is the parent's, exactly. Exact: every clip point is a rational intersection of
/// a region edge with a child's edge. A parent vertex lying on a child's edge (a subdivision edge through a blocker
/// vertex's shadow) becomes degenerate, tagged. Cost: O(n k) per child for a parent region of n vertices and a child of
/// k sides.
std::vector<VisibleRegion> split_view(const Scene& scene, const VisibleRegion& parent,
                                      const std::vector<Element>& children);

} // namespace penumbra
