#include "penumbra/formfactor/ray_caster.hpp"

#include "penumbra/formfactor/internal/embree_scene.hpp"
#include "penumbra/scene/scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace penumbra {

namespace {

using internal::Vec;

Vec to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
Vec to_vec(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}


/// The occlusion filter's view of one query: which polygons' triangles to ignore. Embree hands the
/// filter the context pointer, so the query data rides behind the RTCIntersectContext.
struct FilterContext {
  RTCIntersectContext context;
  const std::vector<int>* triangle_polygon;
  int ignore_a;
  int ignore_b;
};

void occlusion_filter(const RTCFilterFunctionNArguments* args) {
  const FilterContext* fc = reinterpret_cast<const FilterContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const int polygon = (*fc->triangle_polygon)[prim];
    if (polygon == fc->ignore_a || polygon == fc->ignore_b) args->valid[i] = 0;
  }
}

/// 53 random bits as a double in [0, 1): the same on every platform, unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

} // namespace

/// A polygon's (or element's) triangles in double, laid end to end by area for sampling.
struct RayCaster::SourceTriangles {
  std::vector<std::array<Vec, 3>> triangles;
  std::vector<double> cumulative; ///< cumulative[k] = area of triangles 0..k-1; back() = total
  Vec unit_normal{};
  double area = 0; ///< the polygon's area (Polygon::area, from the exact value)
};

struct RayCaster::Impl {
  explicit Impl(const Scene& scene) : embree(scene, occlusion_filter) {}
  internal::EmbreeScene embree;
  std::vector<SourceTriangles> sources;
};

RayCaster::RayCaster(const Scene& scene) : m_impl(std::make_unique<Impl>(scene)) {
  // Lay every polygon's triangles end to end by area, for sampling
  Impl& m = *m_impl;
  m.sources.reserve(scene.polygons.size());
  for (std::size_t pi = 0; pi < scene.polygons.size(); ++pi) {
    SourceTriangles s;
    s.cumulative.push_back(0);
    for (const std::array<Vec, 3>& tri : m.embree.triangles()[pi]) {
      Vec c = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]));
      s.triangles.push_back(tri);
      s.cumulative.push_back(s.cumulative.back() + 0.5 * std::sqrt(dot(c, c)));
    }
    Vec nn = to_vec(scene.polygons[pi].normal);
    double len = std::sqrt(dot(nn, nn));
    s.unit_normal = {nn[0] / len, nn[1] / len, nn[2] / len};
    s.area = scene.polygons[pi].area;
    m.sources.push_back(std::move(s));
  }
}

std::uint64_t point_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + (index + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

int RayCaster::polygon_count() const { return static_cast<int>(m_impl->sources.size()); }

bool RayCaster::occluded(const std::array<double, 3>& a, const std::array<double, 3>& b, int ignore_a,
                         int ignore_b) const {
  FilterContext fc;
  rtcInitIntersectContext(&fc.context);
  fc.triangle_polygon = &m_impl->embree.triangle_polygon();
  fc.ignore_a = ignore_a;
  fc.ignore_b = ignore_b;
  RTCRay ray = internal::make_ray(a, sub(b, a), 0x1.0p-20f, 1.0f - 0x1.0p-20f);
  rtcOccluded1(m_impl->embree.scene(), &fc.context, &ray);
  return ray.tfar < 0;
}

RayEstimate RayCaster::estimate(int source, const Point_3& p, const Vector_3& n, int n_rays, std::uint64_t seed,
                                Visibility visibility, int receiver) const {
  if (source < 0 || source >= polygon_count()) throw std::invalid_argument("RayCaster: source index out of range");
  return sample(m_impl->sources[static_cast<std::size_t>(source)], source, p, n, n_rays, seed, visibility, receiver);
}

RayEstimate RayCaster::estimate(const Element& source, const Point_3& p, const Vector_3& n, int n_rays,
                                std::uint64_t seed, Visibility visibility, int receiver) const {
  if (source.polygon < 0 || source.polygon >= polygon_count())
    throw std::invalid_argument("RayCaster: source index out of range");
  if (source.points.size() < 3) throw std::invalid_argument("RayCaster: a source element needs 3 points");
  // The (convex) element fanned from its first point, laid end to end by area
  SourceTriangles s;
  s.cumulative.push_back(0);
  std::vector<Vec> pts;
  for (const Point_3& q : source.points) pts.push_back(to_vec(q));
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    std::array<Vec, 3> tri{pts[0], pts[k], pts[k + 1]};
    Vec c = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]));
    s.triangles.push_back(tri);
    s.cumulative.push_back(s.cumulative.back() + 0.5 * std::sqrt(dot(c, c)));
  }
  s.unit_normal = m_impl->sources[static_cast<std::size_t>(source.polygon)].unit_normal;
  s.area = s.cumulative.back();
  return sample(s, source.polygon, p, n, n_rays, seed, visibility, receiver);
}

RayEstimate RayCaster::sample(const SourceTriangles& s, int source, const Point_3& p, const Vector_3& n, int n_rays,
                              std::uint64_t seed, Visibility visibility, int receiver) const {
  const Impl& m = *m_impl;
  if (receiver >= polygon_count()) throw std::invalid_argument("RayCaster: receiver index out of range");
  if (n.is_zero()) throw std::invalid_argument("RayCaster: zero receiver normal");
  if (n_rays < 1) throw std::invalid_argument("RayCaster: n_rays must be at least 1");
  const Vec pd = to_vec(p);
  Vec nd = to_vec(n);
  const double n_length = std::sqrt(dot(nd, nd));
  nd = {nd[0] / n_length, nd[1] / n_length, nd[2] / n_length};

  FilterContext fc;
  rtcInitIntersectContext(&fc.context);
  fc.triangle_polygon = &m.embree.triangle_polygon();
  fc.ignore_a = source;
  fc.ignore_b = receiver;

  std::mt19937_64 rng(seed);
  const int nx = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(n_rays)))));
  const int ny = n_rays / nx;
  const double total = s.cumulative.back();

  RayEstimate out;
  out.samples = n_rays;
  double sum = 0;
  for (int k = 0; k < n_rays; ++k) {
    // Draw a jittered point of the unit square (stratum k of the nx × ny grid, then uniform)
    double u, v;
    if (k < nx * ny) {
      u = (k % nx + uniform01(rng)) / nx;
      v = (k / nx + uniform01(rng)) / ny;
    } else {
      u = uniform01(rng);
      v = uniform01(rng);
    }
    // Map it to the polygon, area-uniformly: u picks the triangle and the distance from its first vertex
    const double a = u * total;
    std::size_t t =
        static_cast<std::size_t>(std::upper_bound(s.cumulative.begin(), s.cumulative.end(), a) - s.cumulative.begin());
    t = std::clamp<std::size_t>(t, 1, s.triangles.size()) - 1;
    const double span = s.cumulative[t + 1] - s.cumulative[t];
    const double ut = span > 0 ? std::clamp((a - s.cumulative[t]) / span, 0.0, 1.0) : 0.0;
    const double su = std::sqrt(ut);
    const std::array<Vec, 3>& tri = s.triangles[t];
    const double wa = 1 - su, wb = su * (1 - v), wc = su * v;
    Vec q;
    for (int i = 0; i < 3; ++i)
      q[static_cast<std::size_t>(i)] = wa * tri[0][static_cast<std::size_t>(i)] +
                                       wb * tri[1][static_cast<std::size_t>(i)] +
                                       wc * tri[2][static_cast<std::size_t>(i)];

    // Weigh it by the two clamped cosines over π r²
    const Vec d = sub(q, pd);
    const double r2 = dot(d, d);
    if (r2 <= 0) continue;
    const double cos_p = dot(nd, d);
    const double cos_s = -dot(s.unit_normal, d);
    if (cos_p <= 0 || cos_s <= 0) continue;
    const double weight = cos_p * cos_s / (r2 * r2);

    // Cast the shadow ray
    if (visibility == Visibility::occluded) {
      RTCRay ray = internal::make_ray(pd, d, 0x1.0p-20f, 1.0f - 0x1.0p-20f);
      rtcOccluded1(m.embree.scene(), &fc.context, &ray);
      ++out.rays;
      if (ray.tfar < 0) {
        ++out.blocked;
        continue;
      }
    }
    sum += weight;
    for (std::size_t i = 0; i < 3; ++i) out.weighted_centre[i] += weight * q[i];
  }
  out.value = s.area / n_rays * sum / 3.141592653589793238462643383279502884;
  if (sum > 0)
    for (double& c : out.weighted_centre) c /= sum;
  return out;
}

} // namespace penumbra
