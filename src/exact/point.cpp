#include "penumbra/exact/point.hpp"

#include <cstdlib>

namespace penumbra {

namespace {
std::strong_ordering cmp(const Rational& a, const Rational& b) {
  int c = ::cmp(a, b);
  return c < 0 ? std::strong_ordering::less : (c > 0 ? std::strong_ordering::greater : std::strong_ordering::equal);
}
} // namespace

std::strong_ordering compare_xyz(const Point_3& a, const Point_3& b) {
  if (auto c = cmp(a.x, b.x); c != 0) return c;
  if (auto c = cmp(a.y, b.y); c != 0) return c;
  return cmp(a.z, b.z);
}

std::strong_ordering compare_xy(const Point_2& a, const Point_2& b) {
  if (auto c = cmp(a.x, b.x); c != 0) return c;
  return cmp(a.y, b.y);
}

int dominant_axis(const Vector_3& n) {
  Rational ax = abs(n.x), ay = abs(n.y), az = abs(n.z);
  if (ax >= ay && ax >= az) return 0;
  if (ay >= az) return 1;
  return 2;
}

Point_2 project(const Point_3& p, int axis, bool flip) {
  // Keep the cyclic order (y,z), (z,x), (x,y) so that the dropped axis is the 2D "up" direction
  Point_2 q;
  switch (axis) {
  case 0: q = {p.y, p.z}; break;
  case 1: q = {p.z, p.x}; break;
  default: q = {p.x, p.y}; break;
  }
  if (flip) std::swap(q.x, q.y);
  return q;
}

std::string to_string(const Point_3& p) {
  return '(' + to_string(p.x) + ", " + to_string(p.y) + ", " + to_string(p.z) + ')';
}

std::ostream& operator<<(std::ostream& os, const Point_3& p) { return os << to_string(p); }

std::ostream& operator<<(std::ostream& os, const Point_2& p) {
  return os << '(' << to_string(p.x) << ", " << to_string(p.y) << ')';
}

} // namespace penumbra
