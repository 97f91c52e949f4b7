#include "penumbra/view/internal/box_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace penumbra::internal {

namespace {

double round_down(const Rational& q) {
  double d = to_real(q);
  return Rational(d) > q ? std::nextafter(d, -std::numeric_limits<double>::infinity()) : d;
}

double round_up(const Rational& q) {
  double d = to_real(q);
  return Rational(d) < q ? std::nextafter(d, std::numeric_limits<double>::infinity()) : d;
}

} // namespace

Box3 Box3::around(std::span<const Point_3> points) {
  Box3 b;
  b.lo.fill(std::numeric_limits<double>::infinity());
  b.hi.fill(-std::numeric_limits<double>::infinity());
  for (const Point_3& p : points) {
    const Rational* c[3] = {&p.x, &p.y, &p.z};
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], round_down(*c[a]));
      b.hi[a] = std::max(b.hi[a], round_up(*c[a]));
    }
  }
  return b;
}

void Box3::expand(const Box3& o) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::min(lo[a], o.lo[a]);
    hi[a] = std::max(hi[a], o.hi[a]);
  }
}

BoxTree::BoxTree(std::vector<Box3> boxes) : m_boxes(std::move(boxes)) {
  m_order.resize(m_boxes.size());
  for (std::size_t i = 0; i < m_order.size(); ++i) m_order[i] = static_cast<int>(i);
  if (!m_boxes.empty()) build(0, static_cast<int>(m_boxes.size()));
}

int BoxTree::build(int first, int count) {
  // Bound the range, then split it at the median of the longest axis
  Node node;
  node.box = m_boxes[static_cast<std::size_t>(m_order[static_cast<std::size_t>(first)])];
  for (int i = first + 1; i < first + count; ++i) node.box.expand(m_boxes[static_cast<std::size_t>(m_order[static_cast<std::size_t>(i)])]);
  int index = static_cast<int>(m_nodes.size());
  m_nodes.push_back(node);
  if (count <= 4) {
    m_nodes[static_cast<std::size_t>(index)].first = first;
    m_nodes[static_cast<std::size_t>(index)].count = count;
    return index;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (node.box.hi[a] - node.box.lo[a] > node.box.hi[axis] - node.box.lo[axis]) axis = a;
  auto centre = [&](int i) {
    const Box3& b = m_boxes[static_cast<std::size_t>(i)];
    return b.lo[axis] + b.hi[axis];
  };
  auto begin = m_order.begin() + first;
  std::nth_element(begin, begin + count / 2, begin + count, [&](int a, int b) {
    return centre(a) < centre(b) || (centre(a) == centre(b) && a < b);
  });
  int left = build(first, count / 2);
  int right = build(first + count / 2, count - count / 2);
  m_nodes[static_cast<std::size_t>(index)].left = left;
  m_nodes[static_cast<std::size_t>(index)].right = right;
  return index;
}

std::vector<int> BoxTree::query(const Box3& q) const {
  std::vector<int> hits;
  if (m_nodes.empty()) return hits;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& n = m_nodes[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    if (!n.box.overlaps(q)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        int id = m_order[static_cast<std::size_t>(i)];
        if (m_boxes[static_cast<std::size_t>(id)].overlaps(q)) hits.push_back(id);
      }
    } else {
      stack.push_back(n.left);
      stack.push_back(n.right);
    }
  }
  std::sort(hits.begin(), hits.end());
  return hits;
}

} // namespace penumbra::internal
