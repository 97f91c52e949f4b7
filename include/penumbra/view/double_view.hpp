#pragma once
// The floating-point stand-in for ExactViewer (`solve --predicates inexact`, DESIGN.md sec. 3: a
// mode that exists only to measure what exactness costs and buys). The same construction as the
// exact view (paper sec. 4.2.1): the pyramid from the viewpoint through the source element, each
// blocker triangle clipped to it and projected centrally onto the source's plane, the union of the
// projections subtracted from the source; here every step rounds to double, and the subtraction
// splits the source into convex pieces by half-plane clips alone (a general overlay in double,
// Boost.Geometry 1.74's, was tried first: it loses whole regions on the nearly collinear edges
// every view has where a blocker meets the pyramid's side). Projected pieces of area at most
// 10^-12 of the source's are dropped, as floating-point codes do. Nothing is tagged.

#include "penumbra/exact/point.hpp"
#include "penumbra/view/element.hpp"

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace penumbra {

struct Scene;

struct DoubleRegion {
  using Vec = std::array<double, 3>;
  /// Convex pieces on the source's plane, each counter-clockwise about the source's normal, that
  /// tile the visible region (integrals over the region are their sums). Empty: nothing visible.
  std::vector<std::vector<Vec>> loops;
  Vec viewpoint{};
  bool unoccluded = false; ///< no blocker removed anything
  int blockers = 0;        ///< polygons whose projection was subtracted
  /// Rounding left a clipped blocker point in the plane through the viewpoint parallel to the
  /// source, which has no projection; the loops are empty
  bool failed = false;
};

class DoubleViewer {
public:
  explicit DoubleViewer(const Scene& scene);
  ~DoubleViewer();
  DoubleViewer(DoubleViewer&&) noexcept;
  DoubleViewer& operator=(DoubleViewer&&) noexcept;

  /// The visible part of `source` from p (both rounded to double) with the given blockers, or with
  /// every polygon a box query around the element and p returns. p not in front of the source (in
  /// double): empty. Cost: per blocker triangle, a clip to the pyramid, then up to k half-plane
  /// clips of each piece its box meets (k its sides).
  DoubleRegion view(const Element& source, const Point_3& p, std::optional<std::span<const int>> blockers) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

} // namespace penumbra
