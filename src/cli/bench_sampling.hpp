#pragma once
// What the benchmarks share: timing per call, medians and means, and exact random receiver points
// on a scene's surfaces (area-weighted, dyadic barycentric weights).

#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

namespace penumbra::cli {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Seconds per call of f, averaged over enough calls to last about a millisecond.
template <class F>
inline double time_per_call(F&& f) {
  auto t0 = Clock::now();
  f();
  double once = seconds_since(t0);
  int repeats = once > 1e-3 ? 1 : std::min(10000, static_cast<int>(1e-3 / std::max(once, 1e-8)) + 1);
  if (repeats == 1) return once;
  t0 = Clock::now();
  for (int i = 0; i < repeats; ++i) f();
  return seconds_since(t0) / repeats;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

inline double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

struct Receiver {
  ReceiverPoint at;
  int polygon = 0;
};

/// Area-weighted random points on the scene's non-emitting polygons, exact (dyadic barycentric
/// weights on each polygon's triangles).
class SurfaceSampler {
public:
  /// Over every polygon but the emitters (or `only`, if given: that polygon alone).
  explicit SurfaceSampler(const Scene& s, int only = -1) : m_scene(s) {
    for (std::size_t i = 0; i < s.polygons.size(); ++i) {
      const Polygon& p = s.polygons[i];
      if (only >= 0 ? static_cast<int>(i) != only : s.materials[static_cast<std::size_t>(p.material)].is_emitter()) continue;
      std::vector<Point_3> pts = s.points_of(p);
      int axis = dominant_axis(p.normal);
      std::vector<Point_2> flat;
      for (const Point_3& v : pts) flat.push_back(project(v, axis, false));
      auto tris = internal::ear_clip(flat);
      if (!tris) continue;
      for (const auto& t : *tris) {
        const Point_3 &a = pts[static_cast<std::size_t>(t[0])], &b = pts[static_cast<std::size_t>(t[1])],
                      &c = pts[static_cast<std::size_t>(t[2])];
        Vector_3 n = cross(b - a, c - a);
        m_triangles.push_back({a, b, c, static_cast<int>(i)});
        m_weights.push_back(std::sqrt(to_real(dot(n, n))));
      }
    }
  }

  Receiver sample(std::mt19937_64& rng) const {
    std::discrete_distribution<std::size_t> pick(m_weights.begin(), m_weights.end());
    const Tri& t = m_triangles[pick(rng)];
    constexpr int scale = 1 << 20;
    std::uniform_int_distribution<int> w(1, scale - 1);
    int u = w(rng), v = w(rng);
    if (u + v >= scale) u = scale - u, v = scale - v; // fold into the triangle
    Rational ru(u, scale), rv(v, scale);
    ru.canonicalize(); // GMP's rational arithmetic requires lowest terms
    rv.canonicalize();
    Point_3 p = t.a + ru * (t.b - t.a) + rv * (t.c - t.a);
    return {{p, m_scene.polygons[static_cast<std::size_t>(t.polygon)].normal}, t.polygon};
  }

  bool empty() const { return m_triangles.empty(); }

private:
  struct Tri {
    Point_3 a, b, c;
    int polygon;
  };
  const Scene& m_scene;
  std::vector<Tri> m_triangles;
  std::vector<double> m_weights;
};

} // namespace penumbra::cli
