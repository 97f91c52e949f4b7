#include "penumbra/exact/predicates.hpp"

#include "penumbra/exact/interval.hpp"

namespace penumbra {

Sign orientation(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d) {
  return sign_of(dot(cross(b - a, c - a), d - a));
}

Sign orientation(const Point_2& a, const Point_2& b, const Point_2& c) {
  // Intervals first: most calls are far from degenerate and decided without GMP arithmetic
  const Interval ax = to_interval(a.x), ay = to_interval(a.y);
  int s = certain_sign((to_interval(b.x) - ax) * (to_interval(c.y) - ay) - (to_interval(b.y) - ay) * (to_interval(c.x) - ax));
  if (s != uncertain) return static_cast<Sign>(s);
  return sign_of((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

bool collinear(const Point_3& a, const Point_3& b, const Point_3& c) { return cross(b - a, c - a).is_zero(); }

Vector_3 newell_normal(std::span<const Point_3> polygon) {
  // Sum of cross products relative to the first vertex: same value as Newell's sum, fewer terms
  Vector_3 n{0, 0, 0};
  if (polygon.size() < 3) return n;
  const Point_3& o = polygon[0];
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) n = n + cross(polygon[i] - o, polygon[i + 1] - o);
  return n;
}

bool weakly_convex(std::span<const Point_2> polygon) {
  const std::size_t n = polygon.size();
  int turn = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int o = static_cast<int>(orientation(polygon[i], polygon[(i + 1) % n], polygon[(i + 2) % n]));
    if (o != 0 && turn != 0 && o != turn) return false;
    if (o != 0) turn = o;
  }
  return true;
}

Sign area_sign(std::span<const Point_2> polygon) {
  if (polygon.size() < 3) return Sign::zero;
  // The fan of cross products about the first point, in intervals; exact where they cannot decide
  const Interval ox = to_interval(polygon[0].x), oy = to_interval(polygon[0].y);
  Interval sum = Interval::point(0);
  Interval px = to_interval(polygon[1].x) - ox, py = to_interval(polygon[1].y) - oy;
  for (std::size_t i = 2; i < polygon.size(); ++i) {
    Interval qx = to_interval(polygon[i].x) - ox, qy = to_interval(polygon[i].y) - oy;
    sum = sum + (px * qy - py * qx);
    px = qx;
    py = qy;
  }
  int s = certain_sign(sum);
  return s != uncertain ? static_cast<Sign>(s) : sign_of(signed_area_2x(polygon));
}

Rational signed_area_2x(std::span<const Point_2> polygon) {
  Rational s = 0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Point_2& p = polygon[i];
    const Point_2& q = polygon[(i + 1) % n];
    s += p.x * q.y - p.y * q.x;
  }
  return s;
}

OnSegment locate_on_segment(const Point_3& a, const Point_3& b, const Point_3& c) {
  Vector_3 d = b - a;
  Rational t = dot(c - a, d);
  Rational len2 = dot(d, d);
  int s0 = sgn(t);
  if (s0 < 0) return OnSegment::before;
  if (s0 == 0) return OnSegment::at_start;
  int s1 = cmp(t, len2);
  if (s1 < 0) return OnSegment::inside;
  if (s1 == 0) return OnSegment::at_end;
  return OnSegment::after;
}

} // namespace penumbra
