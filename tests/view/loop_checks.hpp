#pragma once
// Comparing 2D loops exactly whatever their order and starting points (the convex difference's
// tests and fuzz target).

#include "penumbra/exact/point.hpp"

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

namespace penumbra::view_checks {

using Loop_2 = std::vector<Point_2>;

/// The loop's lexicographically smallest rotation (a loop may pass a vertex twice).
inline Loop_2 smallest_rotation(const Loop_2& l) {
  auto less = [](const Point_2& a, const Point_2& b) { return compare_xy(a, b) < 0; };
  Loop_2 best = l;
  for (std::size_t k = 1; k < l.size(); ++k) {
    Loop_2 r = l;
    std::rotate(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(k), r.end());
    if (std::lexicographical_compare(r.begin(), r.end(), best.begin(), best.end(), less)) best = std::move(r);
  }
  return best;
}

/// Loops at their smallest rotation, sorted: equal whatever the order and starting points.
inline std::vector<Loop_2> canonical_loops(std::vector<Loop_2> loops) {
  auto less = [](const Point_2& a, const Point_2& b) { return compare_xy(a, b) < 0; };
  for (Loop_2& l : loops) l = smallest_rotation(l);
  std::sort(loops.begin(), loops.end(), [&](const Loop_2& a, const Loop_2& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less);
  });
  return loops;
}

inline std::string describe_loops(const std::vector<Loop_2>& loops) {
  std::ostringstream os;
  for (const Loop_2& l : loops) {
    for (const Point_2& p : l) os << " (" << p.x << ", " << p.y << ")";
    os << "\n";
  }
  return os.str();
}

} // namespace penumbra::view_checks
