#pragma once
// The independent ground truth (`penumbra reference`): a Monte Carlo path tracer of the scene's
// diffuse transport in the project's conventions, on Embree 3, sharing nothing with the solver but
// the scene. Conventions (DESIGN.md sec. 6): polygons are one-sided for light (front = counter-
// clockwise, Polygon::normal); Ke is emitted radiance from the front only; Kd is diffuse
// reflectance; a back face neither emits nor reflects (a path reaching one carries 0 further) but
// blocks like a front; radiance is the linear outgoing radiance L = B/π.
//
// Estimator, at a point x of polygon P with unit front normal n (docs/design.md says more):
//     L(x) = Le_P + ρ_P/π ∫_{n·ω>0} L_in(x, ω) (n·ω) dω.
// A path x_0 = x, x_1, ... with throughput β_0 = 1 adds Le_P, then at each vertex x_k two
// estimates of the emission reaching it, combined by multiple importance sampling (power heuristic):
// - next-event estimation: a point y on the emitters (polygon e with probability ∝
//   (Ke_r + Ke_g + Ke_b)·area, uniform by area on it) and a shadow ray, weighted
//   β_k ⊙ ρ_k/π ⊙ Ke_e · cos θ_x cos θ_y / r² / pdf(y) · w_light;
// - the bounce: a cosine-weighted direction (β_{k+1} = β_k ⊙ ρ_k); if it hits an emitter's front,
//   β_{k+1} ⊙ Ke · w_bounce.
// The weights sum to 1 for every direction both can draw, so each light path is counted once, and
// the singular 1/r² of next-event estimation near a corner is left to the bounce. A path ends when
// the ray escapes, hits a back face (it neither emits nor reflects), or Russian roulette stops it:
// from the third bounce on it continues with probability q = min(1, max_c β_c) and β /= q. Each
// step is unbiased, so the mean is.

#include "penumbra/exact/point.hpp"
#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/scene/scene.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace penumbra {

/// The estimate at one point: the mean over paths and its standard error.
struct RadianceEstimate {
  Rgb mean{};      ///< linear outgoing radiance L, W/(m² sr), the mean of `paths` path estimates
  Rgb std_error{}; ///< the sample standard deviation over √paths; NaN for a single path
  std::int64_t paths = 0;
  double seconds = 0; ///< wall time of this point's paths
};

/// One query: a point of polygon `polygon` (an index into Scene::polygons), on its front.
struct RadianceQuery {
  Point_3 p;
  int polygon = 0;
};

// point_seed (formfactor/ray_caster.hpp) seeds each query point's stream.

/// Path-traced radiance at points of one scene. Builds one Embree scene of every polygon (ear-clipped
/// as RayCaster does, vertices rounded to float) and the emitter distribution once; queries are
/// then const and thread-safe.
///
/// Offsets (floating point; no exact geometry after loading). A ray ignores every polygon in the
/// plane of the polygon it leaves (found exactly when the tracer is built: a ray leaving a plane
/// meets it only at its origin), a shadow ray also those in the emitter's plane (the Cornell
/// ceiling around its light); both start at t = 0 and a shadow ray ends at y. A back face hit
/// within 2^-20 · M of the origin (M the largest coordinate magnitude, about 16 float ulps) is
/// ignored: a polygon through the origin that the ray leaves from its front side. So a point on an
/// edge or at a corner gets the limit of L from its polygon's interior, and a point 10^-6 from a
/// wall still sees it. A hit point is computed in double and projected onto its polygon's plane.
/// Where an emitter lies in another polygon's plane facing the same way (the Cornell light), a
/// ray hitting either there finds the emitter's emission; the path continues from the polygon
/// Embree reports nearest (the scene is ambiguous there).
class PathTracer {
public:
  /// Throws std::runtime_error if Embree fails.
  explicit PathTracer(const Scene& scene);
  ~PathTracer();
  PathTracer(PathTracer&&) noexcept;
  PathTracer& operator=(PathTracer&&) noexcept;
  PathTracer(const PathTracer&) = delete;
  PathTracer& operator=(const PathTracer&) = delete;

  /// L at p, which must lie on polygon `polygon` (not checked: locate_point in
  /// scene/point_location.hpp finds it), by `spp` independent paths drawn from
  /// std::mt19937_64(seed) (53-bit uniforms by hand, so the same on every platform).
  /// Exact: no (double radiometry, float ray geometry).
  /// Throws std::invalid_argument for a polygon index out of range or spp < 1.
  /// Cost: spp paths of on average a few bounces, each one rtcIntersect1 and at most one rtcOccluded1.
  RadianceEstimate radiance(const Point_3& p, int polygon, std::int64_t spp, std::uint64_t seed) const;

  /// radiance() at every query, query k seeded by point_seed(seed, k): the same results for any
  /// thread count. `threads` std::threads take the points in turn. Throws as radiance(), and
  /// std::invalid_argument for threads < 1.
  std::vector<RadianceEstimate> radiance(const std::vector<RadianceQuery>& queries, std::int64_t spp,
                                         std::uint64_t seed, int threads) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

} // namespace penumbra
