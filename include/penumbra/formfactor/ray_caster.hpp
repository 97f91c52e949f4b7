#pragma once
// The inexact comparison for the exact form factor: jittered stratified samples on the source and
// shadow rays through Embree 3, the estimator the paper compares against (Fig. 10, Table 1).
// Ref: paper sec. 4.2.1, Fig. 10.

#include "penumbra/exact/point.hpp"
#include "penumbra/view/element.hpp"

#include <array>
#include <cstdint>
#include <memory>

namespace penumbra {

struct Scene;

/// The seed of stream `index` under a run's seed: splitmix64 of seed + (index + 1)·γ
/// (γ = 0x9E3779B97F4A7C15), so each stream's random numbers depend on the seed and its index only
/// (the path tracer's query points, the solver's ray estimates).
std::uint64_t point_seed(std::uint64_t seed, std::uint64_t index);

enum class Visibility {
  occluded,   ///< every polygon of the scene blocks light, from both sides (DESIGN.md sec. 6)
  unoccluded, ///< no visibility test: estimates the unoccluded form factor (for validation)
};

struct RayEstimate {
  Real value = 0;  ///< the form factor estimate
  int samples = 0; ///< samples drawn on the source (= the number of rays asked for)
  int rays = 0;    ///< shadow rays cast (samples facing both ways; 0 when unoccluded)
  int blocked = 0; ///< shadow rays found occluded
  /// The unblocked samples' mean, weighted by cos θ_p cos θ_s / r²: the kernel-weighted centroid
  /// of the visible part (formfactor/kernel_moment.hpp), estimated; zero when value is 0.
  std::array<double, 3> weighted_centre{0, 0, 0};
};

/// Shadow-ray form factor estimates from points to the polygons of one scene. Builds one Embree
/// scene of every polygon (ear-clipped into triangles, vertices rounded to float) once; estimates
/// are then independent, const and thread-safe.
class RayCaster {
public:
  /// Throws std::runtime_error if Embree fails, std::invalid_argument if a polygon cannot be
  /// triangulated (the loader guarantees planar simple polygons, so it can).
  explicit RayCaster(const Scene& scene);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// Form factor from the point p with normal n (need not be unit) to polygon `source` (an index
  /// into Scene::polygons), by the estimator
  ///     F ≈ (A_S / N) Σ_k cos θ_p cos θ_s / (π r²) V(p, s_k),
  /// with N = n_rays area-uniform jittered samples s_k: the polygon's triangles are laid end to end
  /// by area along one axis of the unit square, which is jittered on an nx × ny grid
  /// (nx = ⌊√N⌋, ny = ⌊N/nx⌋) plus N - nx·ny uniform samples, so every sample is uniform on the
  /// polygon and the estimate is unbiased. Both cosines are clamped at 0 (one-sided source and
  /// receiver). Seeded: std::mt19937_64(seed), the same seed gives the same estimate.
  ///
  /// Visibility V: a shadow ray from p to s_k (direction s_k - p, parameter t in [0, 1]) is tested
  /// with rtcOccluded1 over t in [2^-20, 1 - 2^-20], so a surface within a relative 2^-20 of either
  /// end does not block (a wall meeting p's polygon at p, a polygon coplanar with the source such as
  /// the Cornell light's ceiling); an occlusion filter also ignores every triangle of the source
  /// and, if `receiver` >= 0, of the receiver polygon (index into Scene::polygons).
  /// Exact: no (float geometry in Embree, double radiometry).
  /// Throws std::invalid_argument for a bad index, a zero normal or n_rays < 1.
  /// Cost: n_rays samples and at most n_rays rtcOccluded1 calls.
  RayEstimate estimate(int source, const Point_3& p, const Vector_3& n, int n_rays, std::uint64_t seed,
                       Visibility visibility = Visibility::occluded, int receiver = -1) const;

  /// The same estimator for a convex source element (a scene polygon or a triangle of its
  /// hierarchy, given exactly; its points rounded to double, fanned from the first): the solver's
  /// `--ff rays:N`. Throws std::invalid_argument as above, or for fewer than 3 points.
  RayEstimate estimate(const Element& source, const Point_3& p, const Vector_3& n, int n_rays, std::uint64_t seed,
                       Visibility visibility = Visibility::occluded, int receiver = -1) const;

  /// Whether the segment from a to b is blocked by a polygon other than `ignore_a` and `ignore_b`
  /// (indices into Scene::polygons, or -1), over t in [2^-20, 1 - 2^-20] as in estimate().
  /// Exact: no (float geometry). Thread-safe.
  bool occluded(const std::array<double, 3>& a, const std::array<double, 3>& b, int ignore_a, int ignore_b) const;

  int polygon_count() const;

private:
  struct Impl;
  struct SourceTriangles;
  RayEstimate sample(const SourceTriangles& s, int source, const Point_3& p, const Vector_3& n, int n_rays,
                     std::uint64_t seed, Visibility visibility, int receiver) const;
  std::unique_ptr<Impl> m_impl;
};

} // namespace penumbra
