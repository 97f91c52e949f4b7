// The skeleton's pair query (include/penumbra/skeleton/pairs.hpp has the argument).
#include "penumbra/skeleton/pairs.hpp"

#include "penumbra/skeleton/arcs.hpp"

#include <algorithm>

namespace penumbra {

namespace {

/// Polygons whose front is flush against the back of a polygon of an open object (coplanar,
/// opposite facing, overlapping with area): the skeleton takes the space behind a polygon for the
/// inside of its object, so it has no line leaving such a polygon's front there, though nothing
/// solid is in front of it (degenerate_scenes/duplicate_face). The query keeps all their pairs.
std::vector<bool> flush_against_open(const SkeletonScene& scene, const std::vector<Contact>& contacts) {
  std::vector<bool> out(scene.faces().size(), false);
  for (const Contact& c : contacts) {
    if (c.kind != ContactKind::overlap || !c.coplanar || c.same_facing) continue;
    for (auto [p, r] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}})
      if (!scene.closed_object(scene.scene().polygons[static_cast<std::size_t>(r)].object))
        out[static_cast<std::size_t>(p)] = true;
  }
  return out;
}

} // namespace

VisiblePairs VisiblePairs::build(const SkeletonScene& scene, const SkeletonNodes& nodes,
                                 const std::vector<Contact>& contacts) {
  std::size_t n = scene.faces().size();
  std::vector<std::vector<int>> touching(n);
  for (const Contact& c : contacts) {
    touching[static_cast<std::size_t>(c.a)].push_back(c.b);
    touching[static_cast<std::size_t>(c.b)].push_back(c.a);
  }
  std::vector<int> plane_of = SkeletonArcs::face_planes(scene);
  std::vector<bool> seen(n * n, false); // n^2 bits: 2 MB at 4,000 polygons
  auto mark = [&](const std::vector<int>& a, const std::vector<int>& b) {
    for (int p : a)
      for (int q : b) {
        seen[static_cast<std::size_t>(p) * n + static_cast<std::size_t>(q)] = true;
        seen[static_cast<std::size_t>(q) * n + static_cast<std::size_t>(p)] = true;
      }
  };
  for (const Node& node : nodes.nodes()) {
    // P lies at one end of the node's segment and Q at the other, or either is a face along it
    SkeletonArcs::ReachedPolygons r = SkeletonArcs::reached_by_end(scene, plane_of, node);
    for (auto [end, y] : {std::pair{&r.lo, node.lo.polygon}, std::pair{&r.hi, node.hi.polygon}}) {
      if (y >= 0) end->insert(end->end(), touching[static_cast<std::size_t>(y)].begin(), touching[static_cast<std::size_t>(y)].end());
      end->insert(end->end(), r.along.begin(), r.along.end());
      std::sort(end->begin(), end->end());
      end->erase(std::unique(end->begin(), end->end()), end->end());
    }
    mark(r.lo, r.hi);
  }
  std::vector<bool> everything = flush_against_open(scene, contacts);
  VisiblePairs out;
  out.m_partners.resize(n);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t q = 0; q < n; ++q)
      if (p != q && (seen[p * n + q] || everything[p] || everything[q])) {
        out.m_partners[p].push_back(static_cast<int>(q));
        out.m_pairs += p < q;
      }
  return out;
}

bool VisiblePairs::may_see(int p, int q) const {
  const std::vector<int>& list = m_partners[static_cast<std::size_t>(p)];
  return std::binary_search(list.begin(), list.end(), q);
}

} // namespace penumbra
