#pragma once
// A bounding-volume hierarchy over axis-aligned boxes, for candidate queries only: boxes are
// rounded outward from exact coordinates, so a query may return too much, never too little; exact
// tests decide afterwards.

#include "penumbra/exact/point.hpp"

#include <array>
#include <span>
#include <vector>

namespace penumbra::internal {

struct Box3 {
  std::array<double, 3> lo{}, hi{};
  /// The smallest double box that contains every point, rounded outward (conservative).
  static Box3 around(std::span<const Point_3> points);
  bool overlaps(const Box3& o) const {
    for (int a = 0; a < 3; ++a)
      if (hi[a] < o.lo[a] || o.hi[a] < lo[a]) return false;
    return true;
  }
  void expand(const Box3& o);
};

class BoxTree {
public:
  BoxTree() = default;
  explicit BoxTree(std::vector<Box3> boxes);
  /// Indices of the boxes that overlap `query` (closed boxes), in increasing order.
  /// Cost: O(log n + k) for k hits on well-spread boxes.
  std::vector<int> query(const Box3& query) const;

private:
  struct Node {
    Box3 box;
    int first = 0, count = 0; ///< leaf: range in m_order; inner: count == 0
    int left = -1, right = -1;
  };
  int build(int first, int count);
  std::vector<Box3> m_boxes;
  std::vector<int> m_order;
  std::vector<Node> m_nodes;
};

} // namespace penumbra::internal
