#pragma once
// Many exact views at once, on threads (the solver asks for hundreds of thousands: paper sec. 5.3).

#include "penumbra/view/visible_region.hpp"

#include <optional>
#include <span>
#include <vector>

namespace penumbra {

/// One view a batch asks for: a source element seen from a point, cut by the blockers of a
/// complete list or, without one, by the whole scene.
struct ViewQuery {
  Element source;
  Point_3 p;
  std::optional<std::vector<int>> blockers;
};

/// The views of `queries` in their order, on `threads` threads (0: one per core). Each is what
/// viewer.visible_region gives for its query alone, whatever the thread count: the viewer is only
/// read, and each query writes its own slot. The first exception a query throws is rethrown.
std::vector<VisibleRegion> visible_regions(const ExactViewer& viewer, std::span<const ViewQuery> queries,
                                           unsigned threads);

} // namespace penumbra
