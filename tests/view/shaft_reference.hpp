#pragma once
// An independent reference for the shaft test (view/shaft.hpp): whether a convex polygon meets the
// interior of the convex hull of two point sets, by every separating axis a brute-force argument
// allows (the normals of all triples of hull points, the blocker's normal, all pairs of hull
// points crossed with the blocker's edges), decided in rationals without filter. Shared by the
// tests and the fuzz target.

#include "penumbra/exact/point.hpp"
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace penumbra::shaft_checks {

/// Whether d weakly separates two point sets; a zero axis separates nothing.
inline bool separates(const Vector_3& d, const std::vector<Point_3>& h, const std::vector<Point_3>& b) {
  if (d.is_zero()) return false;
  const Point_3 o{0, 0, 0};
  auto range = [&](const std::vector<Point_3>& pts) {
    Rational lo = dot(d, pts[0] - o), hi = lo;
    for (const Point_3& p : pts) {
      Rational v = dot(d, p - o);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    return std::pair{lo, hi};
  };
  auto [h_lo, h_hi] = range(h);
  auto [b_lo, b_hi] = range(b);
  return b_hi <= h_lo || h_hi <= b_lo;
}

inline bool meets_hull_interior_reference(const std::vector<Point_3>& a, const std::vector<Point_3>& b,
                                          const std::vector<Point_3>& blocker) {
  std::vector<Point_3> h = a;
  h.insert(h.end(), b.begin(), b.end());
  bool full = false;
  for (std::size_t i = 0; i < h.size() && !full; ++i)
    for (std::size_t j = 0; j < h.size() && !full; ++j)
      for (std::size_t k = 0; k < h.size() && !full; ++k)
        for (std::size_t l = 0; l < h.size() && !full; ++l) full = orientation(h[i], h[j], h[k], h[l]) != Sign::zero;
  if (!full || blocker.size() < 3) return false; // a flat hull has no interior
  if (separates(newell_normal(blocker), h, blocker)) return false;
  for (std::size_t i = 0; i < h.size(); ++i)
    for (std::size_t j = 0; j < h.size(); ++j) {
      for (std::size_t k = 0; k < h.size(); ++k)
        if (separates(cross(h[j] - h[i], h[k] - h[i]), h, blocker)) return false;
      for (std::size_t k = 0; k < blocker.size(); ++k)
        if (separates(cross(h[j] - h[i], blocker[(k + 1) % blocker.size()] - blocker[k]), h, blocker)) return false;
    }
  return true;
}

/// The convex hull of lattice points of [0, 4]² (the points themselves where the hull has no area:
/// a polygon without area, kept), scaled by 1/scale and placed in one of four planes: z, y or
/// x = offset/scale, or the slanted z = x + offset/scale. Scale 2 keeps every coordinate a short
/// double (the filter's inputs exact); 10 and 3 do not.
inline std::vector<Point_3> lattice_polygon(const std::vector<Point_2>& lattice_points, long scale, int plane,
                                            long offset) {
  std::vector<Point_2> hull = convex_hull(lattice_points);
  if (hull.size() < 3) hull = lattice_points;
  Rational c(offset, scale);
  c.canonicalize();
  std::vector<Point_3> out;
  for (const Point_2& p : hull) {
    Rational x = p.x / scale, y = p.y / scale;
    switch (plane) {
    case 0:
      out.push_back({x, y, c});
      break;
    case 1:
      out.push_back({x, c, y});
      break;
    case 2:
      out.push_back({c, x, y});
      break;
    default:
      out.push_back({x, y, x + c});
      break;
    }
  }
  return out;
}

} // namespace penumbra::shaft_checks
