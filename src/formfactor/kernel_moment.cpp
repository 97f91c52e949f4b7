#include "penumbra/formfactor/kernel_moment.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace penumbra {

namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 mid(const Vec3& a, const Vec3& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }

/// The moments ∫ K and ∫ K y accumulated over the triangles of the fans.
struct Moments {
  const Vec3& x;
  const Vec3& n;
  const Vec3& source_normal;
  double m0 = 0;
  Vec3 m1{0, 0, 0};

  /// K(x, y) without the 1/π (it cancels in the centroid).
  double kernel(const Vec3& y) const {
    const Vec3 d = sub(y, x);
    const double r2 = dot(d, d);
    if (!(r2 > 0)) return 0;
    const double cos_x = dot(n, d), cos_y = -dot(source_normal, d);
    if (cos_x <= 0 || cos_y <= 0) return 0;
    return cos_x * cos_y / (r2 * r2);
  }

  /// A triangle of signed area `area` (along the source normal): the edge-midpoint rule (exact for
  /// quadratics), after splitting into four while it is large against its distance from x.
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, double area, int depth) {
    const Vec3 centre{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
    const Vec3 to = sub(centre, x);
    const double size = std::max({dot(sub(a, b), sub(a, b)), dot(sub(b, c), sub(b, c)), dot(sub(c, a), sub(c, a))});
    if (depth < 6 && size > 0.25 * dot(to, to)) {
      const Vec3 ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      triangle(a, ab, ca, area / 4, depth + 1);
      triangle(ab, b, bc, area / 4, depth + 1);
      triangle(ca, bc, c, area / 4, depth + 1);
      triangle(ab, bc, ca, area / 4, depth + 1);
      return;
    }
    for (const Vec3& q : {mid(a, b), mid(b, c), mid(c, a)}) {
      const double w = kernel(q) * area / 3;
      m0 += w;
      for (std::size_t i = 0; i < 3; ++i) m1[i] += w * q[i];
    }
  }
};

} // namespace

std::optional<Vec3> kernel_centroid(std::span<const std::vector<Vec3>> loops, const Vec3& source_normal, const Vec3& x,
                                    const Vec3& n) {
  Moments m{x, n, source_normal};
  for (const std::vector<Vec3>& loop : loops)
    for (std::size_t k = 1; k + 1 < loop.size(); ++k) {
      const double area = dot(cross(sub(loop[k], loop[0]), sub(loop[k + 1], loop[0])), source_normal) / 2;
      if (area != 0) m.triangle(loop[0], loop[k], loop[k + 1], area, 0);
    }
  if (!(m.m0 > 0)) return std::nullopt;
  return Vec3{m.m1[0] / m.m0, m.m1[1] / m.m0, m.m1[2] / m.m0};
}

} // namespace penumbra
