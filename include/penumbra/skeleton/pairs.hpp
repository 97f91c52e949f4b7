#pragma once
// Which polygons may see each other, read off the Visibility Skeleton's nodes (paper sec. 4.1:
// "polygon-polygon visibility relationships are available directly from the skeleton, thus
// obviating the need for initial linking"). docs/design.md, "The skeleton's pair query".
//
// If some open segment joins the interiors of polygons P and Q without meeting another polygon,
// the closure of the set of such segments is a compact region of line space bounded by lines
// through edges; its lowest-dimensional boundary stratum is an extremal line (through vertices or
// four edges, or lying in a face's plane), every generator of which lies on the closed segment from
// P to Q. That line is a skeleton node; P is around one end of its free segment and Q around the
// other (the extremity, the polygon hit, smallest index on ties; a polygon sharing a vertex with
// it; or, where the tie is between objects that touch, its contact partner), or either holds a
// generator. So a pair no node reaches that way does not see each other: the query errs only
// towards "may see". One configuration escapes the argument: the skeleton takes
// the space behind a polygon for the inside of its object, so a polygon whose front lies flush
// against the back of an open object's polygon (coplanar, opposite facing) has no skeleton line
// leaving it there; such a polygon keeps every pair.

#include "penumbra/scene/contacts.hpp"
#include "penumbra/skeleton/node_finder.hpp"

#include <cstddef>
#include <vector>

namespace penumbra {

class VisiblePairs {
public:
  /// Cost: for each node, its polygons by place (SkeletonArcs::reached_by_end) with its
  /// extremities' contact partners, and the pairs across its two ends: O(N k^2) for N nodes
  /// reaching at most k polygons, then O(F^2) bits.
  static VisiblePairs build(const SkeletonScene& scene, const SkeletonNodes& nodes, const std::vector<Contact>& contacts);
  /// Whether some node reaches both p and q (p != q): false means the pair cannot see each other.
  bool may_see(int p, int q) const;
  /// Unordered pairs that may see each other.
  std::size_t pairs() const { return m_pairs; }

private:
  std::vector<std::vector<int>> m_partners; ///< per polygon, the others it may see, sorted
  std::size_t m_pairs = 0;
};

} // namespace penumbra
