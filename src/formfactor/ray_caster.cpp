#include "penumbra/formfactor/ray_caster.hpp"

#include "penumbra/scene/internal/polygon_split.hpp"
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

using Vec = std::array<double, 3>;

Vec to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
Vec to_vec(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// A polygon's triangles in double, laid end to end by area for sampling.
struct SourceTriangles {
  std::vector<std::array<Vec, 3>> triangles;
  std::vector<double> cumulative; ///< cumulative[k] = area of triangles 0..k-1; back() = total
  Vec unit_normal{};
  double area = 0; ///< the polygon's area (Polygon::area, from the exact value)
};

/// A scene polygon's triangles (the loader guarantees planar simple polygons, so this succeeds).
std::vector<std::array<int, 3>> triangulate(const std::vector<Point_3>& pts, const Vector_3& normal) {
  std::optional<std::vector<std::array<int, 3>>> tris = internal::triangulate_planar(pts, normal);
  if (!tris) throw std::invalid_argument("RayCaster: a polygon could not be triangulated");
  return *tris;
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

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> triangle_polygon; ///< Embree primID -> index into Scene::polygons
  std::vector<SourceTriangles> sources;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) const {
    RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
  }
};

RayCaster::RayCaster(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree: rtcNewDevice failed");

  // Triangulate every polygon once: float vertices for Embree, double ones for sampling
  std::vector<float> vertices;
  std::vector<unsigned> indices;
  m.sources.reserve(scene.polygons.size());
  for (std::size_t pi = 0; pi < scene.polygons.size(); ++pi) {
    const Polygon& poly = scene.polygons[pi];
    const std::vector<Point_3> pts = scene.points_of(poly);
    const std::vector<std::array<int, 3>> tris = triangulate(pts, poly.normal);
    const unsigned base = static_cast<unsigned>(vertices.size() / 3);
    std::vector<Vec> vs;
    for (const Point_3& q : pts) {
      vs.push_back(to_vec(q));
      for (double c : vs.back()) vertices.push_back(static_cast<float>(c));
    }
    SourceTriangles s;
    s.cumulative.push_back(0);
    for (const std::array<int, 3>& t : tris) {
      for (int k : t) indices.push_back(base + static_cast<unsigned>(k));
      m.triangle_polygon.push_back(static_cast<int>(pi));
      std::array<Vec, 3> tri = {vs[static_cast<std::size_t>(t[0])], vs[static_cast<std::size_t>(t[1])],
                                vs[static_cast<std::size_t>(t[2])]};
      Vec c = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]));
      s.triangles.push_back(tri);
      s.cumulative.push_back(s.cumulative.back() + 0.5 * std::sqrt(dot(c, c)));
    }
    Vec nn = to_vec(poly.normal);
    double len = std::sqrt(dot(nn, nn));
    s.unit_normal = {nn[0] / len, nn[1] / len, nn[2] / len};
    s.area = poly.area;
    m.sources.push_back(std::move(s));
  }

  // Build one Embree triangle mesh with an occlusion filter
  m.scene = rtcNewScene(m.device);
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  if (!indices.empty()) {
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), vertices.size() / 3));
    unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(unsigned), indices.size() / 3));
    m.check("buffer allocation");
    std::copy(vertices.begin(), vertices.end(), vb);
    std::copy(indices.begin(), indices.end(), ib);
    rtcSetGeometryOccludedFilterFunction(geom, occlusion_filter);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(m.scene);
  m.check("scene build");
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

int RayCaster::polygon_count() const { return static_cast<int>(m_impl->sources.size()); }

bool RayCaster::occluded(const std::array<double, 3>& a, const std::array<double, 3>& b, int ignore_a,
                         int ignore_b) const {
  FilterContext fc;
  rtcInitIntersectContext(&fc.context);
  fc.triangle_polygon = &m_impl->triangle_polygon;
  fc.ignore_a = ignore_a;
  fc.ignore_b = ignore_b;
  RTCRay ray;
  ray.org_x = static_cast<float>(a[0]);
  ray.org_y = static_cast<float>(a[1]);
  ray.org_z = static_cast<float>(a[2]);
  ray.dir_x = static_cast<float>(b[0] - a[0]);
  ray.dir_y = static_cast<float>(b[1] - a[1]);
  ray.dir_z = static_cast<float>(b[2] - a[2]);
  ray.tnear = 0x1.0p-20f;
  ray.tfar = 1.0f - 0x1.0p-20f;
  ray.time = 0;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  rtcOccluded1(m_impl->scene, &fc.context, &ray);
  return ray.tfar < 0;
}

RayEstimate RayCaster::estimate(int source, const Point_3& p, const Vector_3& n, int n_rays, std::uint64_t seed,
                                Visibility visibility, int receiver) const {
  const Impl& m = *m_impl;
  if (source < 0 || source >= polygon_count()) throw std::invalid_argument("RayCaster: source index out of range");
  if (receiver >= polygon_count()) throw std::invalid_argument("RayCaster: receiver index out of range");
  if (n.is_zero()) throw std::invalid_argument("RayCaster: zero receiver normal");
  if (n_rays < 1) throw std::invalid_argument("RayCaster: n_rays must be at least 1");
  const SourceTriangles& s = m.sources[static_cast<std::size_t>(source)];

  const Vec pd = to_vec(p);
  Vec nd = to_vec(n);
  const double n_length = std::sqrt(dot(nd, nd));
  nd = {nd[0] / n_length, nd[1] / n_length, nd[2] / n_length};

  FilterContext fc;
  rtcInitIntersectContext(&fc.context);
  fc.triangle_polygon = &m.triangle_polygon;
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
      RTCRay ray;
      ray.org_x = static_cast<float>(pd[0]);
      ray.org_y = static_cast<float>(pd[1]);
      ray.org_z = static_cast<float>(pd[2]);
      ray.dir_x = static_cast<float>(d[0]);
      ray.dir_y = static_cast<float>(d[1]);
      ray.dir_z = static_cast<float>(d[2]);
      ray.tnear = 0x1.0p-20f;
      ray.tfar = 1.0f - 0x1.0p-20f;
      ray.time = 0;
      ray.mask = 0xFFFFFFFFu;
      ray.id = 0;
      ray.flags = 0;
      rtcOccluded1(m.scene, &fc.context, &ray);
      ++out.rays;
      if (ray.tfar < 0) {
        ++out.blocked;
        continue;
      }
    }
    sum += weight;
  }
  out.value = s.area / n_rays * sum / 3.141592653589793238462643383279502884;
  return out;
}

} // namespace penumbra
