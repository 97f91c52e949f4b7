#include "penumbra/view/view_batch.hpp"

#include "penumbra/parallel.hpp"

namespace penumbra {

std::vector<VisibleRegion> visible_regions(const ExactViewer& viewer, std::span<const ViewQuery> queries,
                                           unsigned threads) {
  std::vector<VisibleRegion> out(queries.size());
  parallel_for(queries.size(), resolve_threads(threads), [&](std::size_t i, unsigned) {
    const ViewQuery& q = queries[i];
    out[i] = q.blockers ? viewer.visible_region(q.source, q.p, *q.blockers) : viewer.visible_region(q.source, q.p);
  });
  return out;
}

} // namespace penumbra
