#pragma once
// Exact shaft culling: can anything in the scene block light between two polygons? The shaft is
// the convex hull of the two polygons; every open segment between their interiors lies inside it,
// so a polygon can block only if it meets the hull's interior. Decided exactly by separating
// axes, so "nothing can block" is a proof, and the solver casts no visibility rays for that pair.
// Ref: simulate only the effects a scene calls for; [HSA91] sec. 4 (visibility).

#include "penumbra/exact/point.hpp"
#include "penumbra/view/element.hpp"

#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace penumbra {

struct Scene;

/// Whether the convex polygon `blocker` (its vertices, coplanar) meets the interior of the convex
/// hull of `a` ∪ `b`. Exact. Degenerate: a blocker touching the hull's boundary only (a wall
/// sharing an edge with both polygons, a box resting on the floor next to the shaft) does not meet
/// the interior; a flat hull (a and b coplanar) has no interior, so nothing meets it.
/// Cost: O(n⁴) to find the hull's facets and edges for n hull points, then O((f + e m) (n + m))
/// for f facets, e edges and m blocker vertices (the separating axes: facet normals, the blocker's
/// normal, hull edge x blocker edge); used on bounding-box candidates only. Each axis is decided in
/// double with a running error bound first (exact/bounded.hpp), exactly only where that cannot.
bool meets_hull_interior(std::span<const Point_3> a, std::span<const Point_3> b, std::span<const Point_3> blocker);

/// Per-scene shaft tests between polygon pairs, with a BVH for candidates.
class ShaftCuller {
public:
  explicit ShaftCuller(const Scene& scene);
  ~ShaftCuller();
  /// Indices of the polygons (other than a and b) that may block light between polygons a and b:
  /// empty means the pair is unoccluded, exactly. Each blocker is tested by its triangles.
  std::vector<int> potential_blockers(int a, int b) const;
  /// Whether some polygon may block light between a and b (potential_blockers is not empty), found
  /// without testing the candidates after the first that meets the shaft.
  bool may_be_occluded(int a, int b) const;

  /// The complete blocker list of two elements (paper sec. 5.3, receiver refinement): the polygons,
  /// other than the elements' own, that meet the interior of the convex hull of a ∪ b, by their
  /// triangles, in increasing order. Complete: a polygon that meets an open segment between a point
  /// of a and a point of b at a point where it crosses the segment (not holding it in its plane,
  /// not touching it with an edge or vertex from outside) meets the hull's interior; so the view
  /// of a from any point of b, computed from this list alone, is the view from the whole scene.
  /// Polygons touching the hull's boundary only (the receiver's edge neighbours, a ceiling around
  /// a flush light) are not listed; coplanar elements (a flat hull) exchange nothing and get an
  /// empty list. Empty: the link is unoccluded, exactly.
  std::vector<int> blocker_list(const Element& a, const Element& b) const;
  /// The same, testing only `candidates` (polygon indices, increasing): the list of a link whose
  /// elements hold a and b, since the hull of parts lies inside the hull of the wholes (receiver
  /// and source refinement, paper sec. 5.3). No BVH query.
  std::vector<int> blocker_list(const Element& a, const Element& b, std::span<const int> candidates) const;

private:
  std::vector<int> blockers(std::span<const Point_3> a, std::span<const Point_3> b, int skip_a, int skip_b,
                            bool first_only, std::optional<std::span<const int>> candidates) const;
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// Whether polygons a and b can exchange light at all: some point of each strictly in front of
/// the other's plane (one-sided polygons). Exact.
bool can_exchange(const Scene& scene, int a, int b);

} // namespace penumbra
