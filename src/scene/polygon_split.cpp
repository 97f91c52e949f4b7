#include "penumbra/scene/internal/polygon_split.hpp"

#include "penumbra/exact/predicates.hpp"

#include <list>

namespace penumbra::internal {

namespace {
/// Whether p lies in the closed triangle (a, b, c) given counter-clockwise.
bool in_closed_triangle(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& p) {
  return orientation(a, b, p) != Sign::negative && orientation(b, c, p) != Sign::negative &&
         orientation(c, a, p) != Sign::negative;
}
} // namespace

std::optional<std::vector<std::array<int, 3>>> ear_clip(const std::vector<Point_2>& polygon, EarClipping kind) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return std::nullopt;
  bool ccw = sgn(signed_area_2x(polygon)) > 0;
  auto pt = [&](int i) -> const Point_2& { return polygon[static_cast<std::size_t>(i)]; };
  // Turn sign in counter-clockwise terms, whatever the input orientation
  auto turn = [&](int a, int b, int c) {
    Sign s = orientation(pt(a), pt(b), pt(c));
    return ccw ? s : static_cast<Sign>(-static_cast<int>(s));
  };

  std::vector<int> next(static_cast<std::size_t>(n)), prev(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    next[static_cast<std::size_t>(i)] = (i + 1) % n;
    prev[static_cast<std::size_t>(i)] = (i + n - 1) % n;
  }
  std::vector<std::array<int, 3>> out;
  int remaining = n;
  int v = 1 % n;
  int since_last_ear = 0;
  while (remaining > 3) {
    int a = prev[static_cast<std::size_t>(v)], c = next[static_cast<std::size_t>(v)];
    bool ear = turn(a, v, c) == Sign::positive;
    if (ear) {
      // No other remaining vertex may lie in the closed ear (only reflex ones can)
      for (int w = next[static_cast<std::size_t>(c)]; w != a && ear; w = next[static_cast<std::size_t>(w)]) {
        int wp = prev[static_cast<std::size_t>(w)], wn = next[static_cast<std::size_t>(w)];
        if (turn(wp, w, wn) == Sign::positive) continue;
        const Point_2 &pa = pt(a), &pv = pt(v), &pc = pt(c);
        if (kind == EarClipping::weakly_simple && (pt(w) == pa || pt(w) == pv || pt(w) == pc)) continue;
        ear = ccw ? !in_closed_triangle(pa, pv, pc, pt(w)) : !in_closed_triangle(pc, pv, pa, pt(w));
      }
    }
    if (ear) {
      out.push_back({a, v, c});
      next[static_cast<std::size_t>(a)] = c;
      prev[static_cast<std::size_t>(c)] = a;
      --remaining;
      v = c;
      since_last_ear = 0;
    } else {
      v = next[static_cast<std::size_t>(v)];
      if (++since_last_ear > remaining) return std::nullopt;
    }
  }
  int a = prev[static_cast<std::size_t>(v)], c = next[static_cast<std::size_t>(v)];
  if (turn(a, v, c) != Sign::positive) return std::nullopt;
  out.push_back({a, v, c});
  return out;
}

std::optional<std::vector<std::array<int, 3>>> triangulate_planar(const std::vector<Point_3>& points,
                                                                  const Vector_3& normal) {
  const int axis = dominant_axis(normal);
  const Rational& c = axis == 0 ? normal.x : (axis == 1 ? normal.y : normal.z);
  std::vector<Point_2> flat;
  flat.reserve(points.size());
  for (const Point_3& q : points) flat.push_back(project(q, axis, sgn(c) < 0));
  return ear_clip(flat);
}

} // namespace penumbra::internal
