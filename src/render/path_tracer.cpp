#include "penumbra/render/path_tracer.hpp"

#include "penumbra/parallel.hpp"

#include "penumbra/formfactor/internal/embree_scene.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace penumbra {

namespace {

using internal::make_ray;
using internal::Vec;

Vec to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec add_scaled(const Vec& a, double s, const Vec& b) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec unit(const Vec& v) {
  const double len = std::sqrt(dot(v, v));
  return {v[0] / len, v[1] / len, v[2] / len};
}

/// 53 random bits as a double in [0, 1): the same on every platform, unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// What the tracer keeps of a polygon, in double.
struct Surface {
  Vec normal{}; ///< unit front normal
  Vec origin{}; ///< a vertex, for projecting hit points onto the plane
  Rgb rho{}, le{};
  double light_density = 0;     ///< next-event density by area at each of its points: (Σ Ke)/W
  std::vector<int> plane_mates; ///< the polygons in its plane, itself included, in increasing order
  std::vector<int> coincident;  ///< the emitters among them facing its way (indices into Scene::polygons)
};

/// One emitter triangle, with the cumulative sampling weight up to and including it.
struct EmitterTriangle {
  int polygon = 0;
  std::array<Vec, 3> corners{};
  double cumulative = 0;
};

/// The filter's view of one query: which polygons to ignore (two sorted lists of plane mates), and
/// within which ray parameter a back-facing hit is ignored too. Embree hands the filter the
/// context pointer, so the query data rides behind the RTCIntersectContext.
struct FilterContext {
  RTCIntersectContext context;
  const std::vector<int>* triangle_polygon;
  const std::vector<Surface>* surfaces;
  const std::vector<int>* ignore_a;
  const std::vector<int>* ignore_b;
  float near; ///< in units of the ray's parameter t
};

void ignore_filter(const RTCFilterFunctionNArguments* args) {
  const FilterContext* fc = reinterpret_cast<const FilterContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const int polygon = (*fc->triangle_polygon)[RTCHitN_primID(args->hit, args->N, i)];
    if (std::binary_search(fc->ignore_a->begin(), fc->ignore_a->end(), polygon) ||
        std::binary_search(fc->ignore_b->begin(), fc->ignore_b->end(), polygon)) {
      args->valid[i] = 0;
      continue;
    }
    // A polygon through the ray's origin, left from its front side: not in the way
    if (RTCRayN_tfar(args->ray, args->N, i) >= fc->near) continue;
    const Vec& n = (*fc->surfaces)[static_cast<std::size_t>(polygon)].normal;
    const Vec dir{RTCRayN_dir_x(args->ray, args->N, i), RTCRayN_dir_y(args->ray, args->N, i),
                  RTCRayN_dir_z(args->ray, args->N, i)};
    if (dot(n, dir) >= 0) args->valid[i] = 0;
  }
}

/// An orthonormal basis (t, b) completing the unit vector n (Duff et al., JCGT 2017).
std::array<Vec, 2> tangents(const Vec& n) {
  const double s = std::copysign(1.0, n[2]);
  const double a = -1.0 / (s + n[2]);
  const double b = n[0] * n[1] * a;
  return {Vec{1 + s * n[0] * n[0] * a, s * b, -s * n[0]}, Vec{b, s + n[1] * n[1] * a, -n[1]}};
}

/// The power heuristic's weight (β = 2) of a sample drawn with density a against density b.
double power_weight(double a, double b) { return a * a / (a * a + b * b); }

/// Whether q lies in the triangle abc (counter-clockwise about the unit normal n), in double.
bool in_triangle(const std::array<Vec, 3>& t, const Vec& q, const Vec& n) {
  for (std::size_t k = 0; k < 3; ++k)
    if (dot(cross(sub(t[(k + 1) % 3], t[k]), sub(q, t[k])), n) < 0) return false;
  return true;
}

/// Running mean and sum of squared deviations per channel (Welford), for the standard error.
struct RunningStats {
  std::int64_t n = 0;
  Rgb mean{}, m2{};
  void add(const Rgb& x) {
    ++n;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = x[c] - mean[c];
      mean[c] += d / static_cast<double>(n);
      m2[c] += d * (x[c] - mean[c]);
    }
  }
};

/// Each polygon's plane mates (every polygon in its plane, whichever way it faces) and, for a
/// non-emitter, the emitters among them facing its way (the Cornell light in its ceiling), so that
/// a ray hitting it where an emitter lies still finds the emitter. Exact. Cost: O(polygons²).
void find_plane_mates(const Scene& scene, std::vector<Surface>& surfaces) {
  for (std::size_t q = 0; q < scene.polygons.size(); ++q) {
    const Polygon& poly = scene.polygons[q];
    const Point_3& on_poly = scene.vertices[static_cast<std::size_t>(poly.vertices[0])];
    const bool emits = scene.materials[static_cast<std::size_t>(poly.material)].is_emitter();
    for (std::size_t e = 0; e < scene.polygons.size(); ++e) {
      const Polygon& other = scene.polygons[e];
      const Point_3& on_other = scene.vertices[static_cast<std::size_t>(other.vertices[0])];
      if (!cross(poly.normal, other.normal).is_zero() || sgn(dot(poly.normal, on_other - on_poly)) != 0) continue;
      surfaces[q].plane_mates.push_back(static_cast<int>(e));
      if (!emits && e != q && scene.materials[static_cast<std::size_t>(other.material)].is_emitter() &&
          sgn(dot(poly.normal, other.normal)) > 0)
        surfaces[q].coincident.push_back(static_cast<int>(e));
    }
  }
}

} // namespace

struct PathTracer::Impl {
  explicit Impl(const Scene& scene) : embree(scene, ignore_filter) {}
  internal::EmbreeScene embree;
  std::vector<Surface> surfaces; ///< per index into Scene::polygons
  std::vector<EmitterTriangle> emitters;
  double emitter_weight = 0; ///< W = Σ_e (Σ Ke_e)·area_e, the sum of the triangles' weights
  double near = 0; ///< 2^-20 · the largest coordinate magnitude: where a back face at a ray's origin is ignored

  bool occluded(const Vec& from, int from_polygon, const Vec& to, int to_polygon) const;
  int emitter_at(int polygon, const Vec& q) const;
  Rgb direct(const Vec& x, int polygon, std::mt19937_64& rng) const;
  Rgb path(const Vec& start, int polygon, std::mt19937_64& rng) const;

  /// p moved 2^-20 of the way to the centroid of the polygon's triangle that holds it (the nearest
  /// one if none holds it in double): a point on an edge or at a corner then gets the radiance
  /// approached from the polygon's interior (the one-sided limit the solver gathers; from a convex
  /// corner a ray would otherwise graze the neighbouring faces at t = 0), and inside the polygon the
  /// move changes the value far less than the paths' noise.
  Vec toward_interior(const Vec& p, int polygon) const {
    const std::vector<std::array<Vec, 3>>& tris = embree.triangles()[static_cast<std::size_t>(polygon)];
    const Vec& n = surfaces[static_cast<std::size_t>(polygon)].normal;
    auto centroid = [](const std::array<Vec, 3>& t) {
      return Vec{(t[0][0] + t[1][0] + t[2][0]) / 3, (t[0][1] + t[1][1] + t[2][1]) / 3, (t[0][2] + t[1][2] + t[2][2]) / 3};
    };
    const std::array<Vec, 3>* best = &tris.front();
    double best_distance = std::numeric_limits<double>::infinity();
    for (const std::array<Vec, 3>& t : tris) {
      if (in_triangle(t, p, n)) {
        best = &t;
        break;
      }
      Vec d = sub(centroid(t), p);
      if (dot(d, d) < best_distance) best_distance = dot(d, d), best = &t;
    }
    return add_scaled(p, 0x1.0p-20, sub(centroid(*best), p));
  }
};

PathTracer::PathTracer(const Scene& scene) : m_impl(std::make_unique<Impl>(scene)) {
  // Each polygon's material and plane in double; the emitter triangles by weight
  Impl& m = *m_impl;
  for (std::size_t pi = 0; pi < scene.polygons.size(); ++pi) {
    const Polygon& poly = scene.polygons[pi];
    const Material& mat = scene.materials[static_cast<std::size_t>(poly.material)];
    const std::vector<std::array<Vec, 3>>& tris = m.embree.triangles()[pi];
    for (const std::array<Vec, 3>& t : tris)
      for (const Vec& v : t)
        for (double c : v) m.near = std::max(m.near, 0x1.0p-20 * std::abs(c));
    Surface f;
    f.normal = unit(Vec{to_real(poly.normal.x), to_real(poly.normal.y), to_real(poly.normal.z)});
    f.origin = tris.front()[0];
    f.rho = mat.kd;
    f.le = mat.ke;
    m.surfaces.push_back(std::move(f));
    const double power = mat.ke[0] + mat.ke[1] + mat.ke[2];
    if (!(power > 0)) continue;
    for (const std::array<Vec, 3>& t : tris) {
      const Vec n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
      m.emitter_weight += power * 0.5 * std::sqrt(dot(n, n));
      m.emitters.push_back({static_cast<int>(pi), t, m.emitter_weight});
    }
  }
  if (m.emitter_weight > 0)
    for (Surface& f : m.surfaces) f.light_density = (f.le[0] + f.le[1] + f.le[2]) / m.emitter_weight;
  find_plane_mates(scene, m.surfaces);
}

PathTracer::~PathTracer() = default;
PathTracer::PathTracer(PathTracer&&) noexcept = default;
PathTracer& PathTracer::operator=(PathTracer&&) noexcept = default;

bool PathTracer::Impl::occluded(const Vec& from, int from_polygon, const Vec& to, int to_polygon) const {
  FilterContext fc;
  rtcInitIntersectContext(&fc.context);
  fc.triangle_polygon = &embree.triangle_polygon();
  fc.surfaces = &surfaces;
  fc.ignore_a = &surfaces[static_cast<std::size_t>(from_polygon)].plane_mates;
  fc.ignore_b = &surfaces[static_cast<std::size_t>(to_polygon)].plane_mates;
  const Vec d = sub(to, from);
  fc.near = static_cast<float>(near / std::sqrt(dot(d, d)));
  RTCRay ray = make_ray(from, d, 0.0f, 1.0f);
  rtcOccluded1(embree.scene(), &fc.context, &ray);
  return ray.tfar < 0;
}

int PathTracer::Impl::emitter_at(int polygon, const Vec& q) const {
  const Surface& f = surfaces[static_cast<std::size_t>(polygon)];
  if (f.light_density > 0) return polygon;
  for (int e : f.coincident)
    for (const EmitterTriangle& t : emitters)
      if (t.polygon == e && in_triangle(t.corners, q, f.normal)) return e;
  return -1;
}

Rgb PathTracer::Impl::direct(const Vec& x, int polygon, std::mt19937_64& rng) const {
  // Draw an emitter triangle by weight, then a point uniform on it
  const double pick = uniform01(rng) * emitter_weight;
  auto it = std::upper_bound(emitters.begin(), emitters.end(), pick,
                             [](double w, const EmitterTriangle& t) { return w < t.cumulative; });
  const EmitterTriangle& tri = it == emitters.end() ? emitters.back() : *it;
  const double su = std::sqrt(uniform01(rng)), v = uniform01(rng);
  Vec y{};
  for (std::size_t c = 0; c < 3; ++c)
    y[c] = (1 - su) * tri.corners[0][c] + su * (1 - v) * tri.corners[1][c] + su * v * tri.corners[2][c];

  // Weigh it by the geometry term over its density, fronts only
  const Surface& here = surfaces[static_cast<std::size_t>(polygon)];
  const Surface& light = surfaces[static_cast<std::size_t>(tri.polygon)];
  if (tri.polygon == polygon) return {0, 0, 0}; // a planar polygon does not light itself
  const Vec d = sub(y, x);
  const double r2 = dot(d, d);
  const double cos_x = dot(here.normal, d), cos_y = -dot(light.normal, d);
  if (!(r2 > 0) || cos_x <= 0 || cos_y <= 0) return {0, 0, 0};
  if (occluded(x, polygon, y, tri.polygon)) return {0, 0, 0};
  // Weigh against the bounce's density for the same direction (power heuristic, both per solid angle)
  const double r = std::sqrt(r2);
  const double light_pdf = light.light_density * r2 / (cos_y / r), bounce_pdf = cos_x / r / std::numbers::pi;
  const double g =
      cos_x * cos_y / (r2 * r2) / light.light_density / std::numbers::pi * power_weight(light_pdf, bounce_pdf);
  return {here.rho[0] * light.le[0] * g, here.rho[1] * light.le[1] * g, here.rho[2] * light.le[2] * g};
}

Rgb PathTracer::Impl::path(const Vec& start, int polygon, std::mt19937_64& rng) const {
  const Surface& first = surfaces[static_cast<std::size_t>(polygon)];
  Rgb sum = first.le;
  Rgb beta{1, 1, 1};
  Vec x = start;
  int current = polygon;
  for (int bounce = 0;; ++bounce) {
    const Surface& here = surfaces[static_cast<std::size_t>(current)];
    // Next-event estimation
    if (!emitters.empty()) {
      const Rgb d = direct(x, current, rng);
      for (std::size_t c = 0; c < 3; ++c) sum[c] += beta[c] * d[c];
    }

    // Russian roulette from the third bounce on, survival ∝ throughput
    for (std::size_t c = 0; c < 3; ++c) beta[c] *= here.rho[c];
    const double strongest = std::max({beta[0], beta[1], beta[2]});
    if (!(strongest > 0)) break;
    if (bounce >= 2) {
      const double q = std::min(1.0, strongest);
      if (uniform01(rng) >= q) break;
      for (double& b : beta) b /= q;
    }

    // Continue along a cosine-weighted direction (ρ/π · cos / pdf = ρ, already in beta)
    const double r = std::sqrt(uniform01(rng)), phi = 2 * std::numbers::pi * uniform01(rng);
    const std::array<Vec, 2> tb = tangents(here.normal);
    const double up = std::sqrt(std::max(0.0, 1 - r * r));
    Vec dir{};
    for (std::size_t c = 0; c < 3; ++c)
      dir[c] = r * std::cos(phi) * tb[0][c] + r * std::sin(phi) * tb[1][c] + up * here.normal[c];
    FilterContext fc;
    rtcInitIntersectContext(&fc.context);
    fc.triangle_polygon = &embree.triangle_polygon();
    fc.surfaces = &surfaces;
    fc.ignore_a = &here.plane_mates;
    fc.ignore_b = &here.plane_mates;
    fc.near = static_cast<float>(near);
    RTCRayHit rh;
    rh.ray = make_ray(x, dir, 0.0f, std::numeric_limits<float>::infinity());
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(embree.scene(), &fc.context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break; // escaped

    // A back face carries nothing further; a front is the next vertex, on its plane
    const int next = embree.triangle_polygon()[rh.hit.primID];
    const Surface& there = surfaces[static_cast<std::size_t>(next)];
    if (dot(there.normal, dir) >= 0) break;
    const double t = static_cast<double>(rh.ray.tfar);
    const Vec hit = add_scaled(x, t, dir);
    const Vec on_plane = add_scaled(hit, -dot(sub(hit, there.origin), there.normal), there.normal);

    // The emission found by the bounce, weighed against next-event estimation's density for it
    if (const int e = emitter_at(next, on_plane); e >= 0) {
      const Surface& light = surfaces[static_cast<std::size_t>(e)];
      const double light_pdf = light.light_density * t * t / -dot(there.normal, dir);
      const double w = power_weight(dot(here.normal, dir) / std::numbers::pi, light_pdf);
      for (std::size_t c = 0; c < 3; ++c) sum[c] += beta[c] * light.le[c] * w;
    }
    x = on_plane;
    current = next;
  }
  return sum;
}

RadianceEstimate PathTracer::radiance(const Point_3& p, int polygon, std::int64_t spp, std::uint64_t seed) const {
  const Impl& m = *m_impl;
  if (polygon < 0 || static_cast<std::size_t>(polygon) >= m.surfaces.size())
    throw std::invalid_argument("PathTracer: polygon index out of range");
  if (spp < 1) throw std::invalid_argument("PathTracer: spp must be at least 1");
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(seed);
  const Vec x = m.toward_interior(to_vec(p), polygon);
  RunningStats stats;
  for (std::int64_t k = 0; k < spp; ++k) stats.add(m.path(x, polygon, rng));

  RadianceEstimate out;
  out.mean = stats.mean;
  out.paths = spp;
  for (std::size_t c = 0; c < 3; ++c)
    out.std_error[c] = spp > 1 ? std::sqrt(stats.m2[c] / static_cast<double>(spp - 1) / static_cast<double>(spp))
                               : std::numeric_limits<double>::quiet_NaN();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<RadianceEstimate> PathTracer::radiance(const std::vector<RadianceQuery>& queries, std::int64_t spp,
                                                   std::uint64_t seed, int threads) const {
  if (threads < 1) throw std::invalid_argument("PathTracer: threads must be at least 1");
  if (spp < 1) throw std::invalid_argument("PathTracer: spp must be at least 1");
  for (const RadianceQuery& q : queries)
    if (q.polygon < 0 || static_cast<std::size_t>(q.polygon) >= m_impl->surfaces.size())
      throw std::invalid_argument("PathTracer: polygon index out of range");

  std::vector<RadianceEstimate> out(queries.size());
  parallel_for(queries.size(), static_cast<unsigned>(threads), [&](std::size_t k, unsigned) {
    out[k] = radiance(queries[k].p, queries[k].polygon, spp, point_seed(seed, k));
  });
  return out;
}

} // namespace penumbra
