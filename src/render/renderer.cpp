#include "penumbra/render/renderer.hpp"

#include "penumbra/parallel.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace penumbra {

namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add_scaled(const Vec3& a, const Vec3& b, double s) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Mesh arrays agree in size and every index is in range; throws std::invalid_argument otherwise.
void check_mesh(const SolutionMesh& mesh, bool need_levels, bool need_edges) {
  if (mesh.radiance.size() != mesh.positions.size())
    throw std::invalid_argument("render: radiance and positions differ in size");
  if (mesh.triangle_emitter.size() != mesh.triangles.size())
    throw std::invalid_argument("render: triangle_emitter and triangles differ in size");
  if (need_levels && mesh.triangle_level.size() != mesh.triangles.size())
    throw std::invalid_argument("render: triangle_level and triangles differ in size (needed for the wireframe)");
  if (need_edges && mesh.triangle_edges.size() != mesh.triangles.size())
    throw std::invalid_argument("render: triangle_edges and triangles differ in size (needed to draw the constraints)");
  if (mesh.triangles.size() > static_cast<std::size_t>(std::numeric_limits<unsigned>::max()) ||
      mesh.positions.size() > static_cast<std::size_t>(std::numeric_limits<unsigned>::max()))
    throw std::invalid_argument("render: mesh too large for Embree's 32-bit indices");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int v : mesh.triangles[t])
      if (v < 0 || static_cast<std::size_t>(v) >= mesh.positions.size())
        throw std::invalid_argument("render: triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                                    " out of range");
}

void check_options(int width, int height, const RenderOptions& o) {
  if (width < 1 || width > max_image_side || height < 1 || height > max_image_side)
    throw std::invalid_argument("render: image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " outside [1, " + std::to_string(max_image_side) + "]");
  if (o.samples_per_axis < 1 || o.samples_per_axis > 16)
    throw std::invalid_argument("render: samples_per_axis must lie in [1, 16]");
  if (o.threads < 1 || o.threads > 256) throw std::invalid_argument("render: threads must lie in [1, 256]");
  if (!(std::isfinite(o.line_width) && o.line_width > 0))
    throw std::invalid_argument("render: line_width must be finite and positive");
}

/// A ray's nearest hit: the triangle (index into SolutionMesh::triangles) and its distance.
struct Hit {
  int triangle = -1;
  double t = 0;
};

/// Embree scenes of a solution mesh: every triangle, and the emitting triangles alone (to settle
/// ties between a light and the surface it lies in).
class Tracer {
public:
  explicit Tracer(const SolutionMesh& mesh) {
    m_device = rtcNewDevice(nullptr);
    if (!m_device) throw std::runtime_error("Embree: rtcNewDevice failed");
    std::vector<unsigned> all(mesh.triangles.size());
    for (std::size_t t = 0; t < all.size(); ++t) {
      all[t] = static_cast<unsigned>(t);
      if (mesh.triangle_emitter[t]) m_emitters.push_back(static_cast<unsigned>(t));
    }
    m_all = build(mesh, all);
    if (!m_emitters.empty()) m_emitter_scene = build(mesh, m_emitters);
  }
  ~Tracer() {
    if (m_all) rtcReleaseScene(m_all);
    if (m_emitter_scene) rtcReleaseScene(m_emitter_scene);
    if (m_device) rtcReleaseDevice(m_device);
  }
  Tracer(const Tracer&) = delete;
  Tracer& operator=(const Tracer&) = delete;

  std::optional<Hit> nearest(const Vec3& origin, const Vec3& direction) const {
    return intersect(m_all, origin, direction, nullptr);
  }
  std::optional<Hit> nearest_emitter(const Vec3& origin, const Vec3& direction) const {
    if (!m_emitter_scene) return std::nullopt;
    return intersect(m_emitter_scene, origin, direction, &m_emitters);
  }

private:
  RTCDevice m_device = nullptr;
  RTCScene m_all = nullptr;
  RTCScene m_emitter_scene = nullptr;
  std::vector<unsigned> m_emitters; ///< emitter-scene primID -> triangle index

  void check(const char* what) const {
    const RTCError e = rtcGetDeviceError(m_device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
  }

  RTCScene build(const SolutionMesh& mesh, const std::vector<unsigned>& triangles) {
    RTCScene scene = rtcNewScene(m_device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    if (!triangles.empty()) {
      RTCGeometry geom = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
      float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float),
                                                              std::max<std::size_t>(mesh.positions.size(), 1)));
      unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                    3 * sizeof(unsigned), triangles.size()));
      check("buffer allocation");
      for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        for (std::size_t a = 0; a < 3; ++a) vb[3 * v + a] = static_cast<float>(mesh.positions[v][a]);
      for (std::size_t k = 0; k < triangles.size(); ++k)
        for (std::size_t a = 0; a < 3; ++a) ib[3 * k + a] = static_cast<unsigned>(mesh.triangles[triangles[k]][a]);
      rtcCommitGeometry(geom);
      rtcAttachGeometry(scene, geom);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene);
    check("scene build");
    return scene;
  }

  static std::optional<Hit> intersect(RTCScene scene, const Vec3& o, const Vec3& d,
                                      const std::vector<unsigned>* prim_map) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(o[0]);
    rh.ray.org_y = static_cast<float>(o[1]);
    rh.ray.org_z = static_cast<float>(o[2]);
    rh.ray.dir_x = static_cast<float>(d[0]);
    rh.ray.dir_y = static_cast<float>(d[1]);
    rh.ray.dir_z = static_cast<float>(d[2]);
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    const unsigned prim = prim_map ? (*prim_map)[rh.hit.primID] : rh.hit.primID;
    return Hit{static_cast<int>(prim), static_cast<double>(rh.ray.tfar)};
  }
};

/// One triangle in double: its vertices and its (unnormalised) front normal.
struct Triangle {
  Vec3 p0, p1, p2, normal;
};

Triangle triangle_of(const SolutionMesh& mesh, int t) {
  const std::array<int, 3>& tri = mesh.triangles[static_cast<std::size_t>(t)];
  Triangle out{mesh.positions[static_cast<std::size_t>(tri[0])],
               mesh.positions[static_cast<std::size_t>(tri[1])],
               mesh.positions[static_cast<std::size_t>(tri[2])],
               {}};
  out.normal = cross(sub(out.p1, out.p0), sub(out.p2, out.p0));
  return out;
}

/// Barycentric coordinates (of p0, p1, p2) of where the ray o + s d meets the triangle's plane,
/// signed (outside the triangle some are negative); nullopt if the ray is parallel to the plane
/// or meets it behind the origin.
std::optional<Vec3> barycentric(const Triangle& tri, const Vec3& o, const Vec3& d) {
  const double nn = dot(tri.normal, tri.normal);
  const double denom = dot(tri.normal, d);
  if (!(nn > 0) || denom == 0) return std::nullopt;
  const double s = dot(tri.normal, sub(tri.p0, o)) / denom;
  if (!(s > 0) || !std::isfinite(s)) return std::nullopt;
  const Vec3 p = add_scaled(o, d, s);
  const double b0 = dot(cross(sub(tri.p2, tri.p1), sub(p, tri.p1)), tri.normal) / nn;
  const double b1 = dot(cross(sub(tri.p0, tri.p2), sub(p, tri.p2)), tri.normal) / nn;
  return Vec3{b0, b1, 1 - b0 - b1};
}

/// What a sample returns: linear display values (tone-mapped) or the linear radiance itself.
enum class SampleValue { display, radiance };

/// What one sample sees.
class Shader {
public:
  Shader(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap* tone_map,
         const RenderOptions& options)
      : m_mesh(mesh), m_tracer(mesh), m_frame(camera_frame(camera)), m_eye(camera.eye), m_tone_map(tone_map),
        m_options(options), m_width(width), m_height(height) {
    const double aspect = static_cast<double>(width) / height;
    m_pixel_right = m_frame.tan_half_fovy * aspect * 2 / width;
    m_pixel_up = m_frame.tan_half_fovy * 2 / height;
  }

  /// The ray direction through image position (px, py) in pixels from the top-left corner.
  Vec3 direction(double px, double py) const {
    const double sx = px - m_width / 2.0, sy = m_height / 2.0 - py;
    Vec3 d = add_scaled(m_frame.forward, m_frame.right, sx * m_pixel_right);
    return add_scaled(d, m_frame.up, sy * m_pixel_up);
  }

  std::array<float, 3> sample(double px, double py) const {
    const Vec3 d = direction(px, py);
    std::optional<Hit> hit = m_tracer.nearest(m_eye, d);
    if (!hit) return {0, 0, 0};

    // A front-facing emitter coinciding with the nearest surface is what shows
    const bool hit_is_emitter = m_mesh.triangle_emitter[static_cast<std::size_t>(hit->triangle)];
    if (!hit_is_emitter) {
      std::optional<Hit> light = m_tracer.nearest_emitter(m_eye, d);
      if (light && light->t <= hit->t * (1 + 1e-5) && dot(triangle_of(m_mesh, light->triangle).normal, d) < 0)
        hit = light;
    }
    const Triangle tri = triangle_of(m_mesh, hit->triangle);
    if (!(dot(tri.normal, d) < 0)) return {0, 0, 0}; // a back face: neither emits nor reflects

    // Gouraud: interpolate the vertex radiance at the hit
    std::optional<Vec3> b = barycentric(tri, m_eye, d);
    if (!b) return {0, 0, 0};
    if (m_options.wireframe || m_options.constraints) {
      std::optional<std::size_t> edge = near_edge(tri, *b, px, py);
      if (edge && m_options.constraints) {
        using Kind = SolutionMesh::EdgeKind;
        const Kind kind = m_mesh.triangle_edges[static_cast<std::size_t>(hit->triangle)][*edge];
        if (kind == Kind::discontinuity) return {1, 0, 0};
        if (kind == Kind::contact) return {0, 0.25f, 1};
      }
      if (edge && m_options.wireframe) return wireframe_colour(m_mesh.triangle_level[static_cast<std::size_t>(hit->triangle)]);
    }
    const std::array<int, 3>& v = m_mesh.triangles[static_cast<std::size_t>(hit->triangle)];
    // Barycentrics in double from the ray and the triangle's plane; a hit Embree (in float) finds
    // just outside the triangle is moved onto it
    Vec3 w{std::max((*b)[0], 0.0), std::max((*b)[1], 0.0), std::max((*b)[2], 0.0)};
    const double w_sum = w[0] + w[1] + w[2];
    Rgb radiance{0, 0, 0};
    for (std::size_t k = 0; k < 3; ++k) {
      const Rgb& r = m_mesh.radiance[static_cast<std::size_t>(v[k])];
      for (std::size_t c = 0; c < 3; ++c) radiance[c] += w[k] / w_sum * r[c];
    }
    if (!m_tone_map)
      return {static_cast<float>(radiance[0]), static_cast<float>(radiance[1]), static_cast<float>(radiance[2])};
    const Rgb shown = m_tone_map->display(radiance);
    return {static_cast<float>(shown[0]), static_cast<float>(shown[1]), static_cast<float>(shown[2])};
  }

private:
  const SolutionMesh& m_mesh;
  Tracer m_tracer;
  CameraFrame m_frame;
  Vec3 m_eye;
  const ToneMap* m_tone_map; ///< null: samples are linear radiance
  RenderOptions m_options;
  int m_width, m_height;
  double m_pixel_right = 0, m_pixel_up = 0; ///< image-plane size of a pixel at unit distance

  /// The edge of the triangle (k: from corner k to corner k + 1) the sample lies within
  /// line_width / 2 pixels of in screen space, if any: each barycentric coordinate divided by the
  /// length of its screen-space gradient (finite differences over one pixel) is the distance in
  /// pixels to the opposite edge. A triangle seen edge-on is a line on screen: its first edge.
  std::optional<std::size_t> near_edge(const Triangle& tri, const Vec3& b, double px, double py) const {
    const std::optional<Vec3> bx = barycentric(tri, m_eye, direction(px + 1, py));
    const std::optional<Vec3> by = barycentric(tri, m_eye, direction(px, py + 1));
    if (!bx || !by) return 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double gx = (*bx)[k] - b[k], gy = (*by)[k] - b[k];
      const double gradient = std::sqrt(gx * gx + gy * gy);
      if (std::max(b[k], 0.0) < 0.5 * m_options.line_width * gradient) return (k + 1) % 3; // opposite corner k
    }
    return std::nullopt;
  }
};

/// Shade every pixel of the image, each the mean of n × n stratified samples, a row at a time on
/// the threads, and hand it to put(x, y, colour) (called concurrently for distinct pixels).
template <class Put>
void shade_image(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap* tone_map,
                 const RenderOptions& options, const Put& put) {
  check_options(width, height, options);
  check_mesh(mesh, options.wireframe, options.constraints);
  const Shader shader(mesh, camera, width, height, tone_map, options);

  const int n = options.samples_per_axis;
  auto shade_row = [&](int y) {
    for (int x = 0; x < width; ++x) {
      std::array<double, 3> sum{0, 0, 0};
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::array<float, 3> s = shader.sample(x + (i + 0.5) / n, y + (j + 0.5) / n);
          for (std::size_t c = 0; c < 3; ++c) sum[c] += s[c];
        }
      put(x, y,
          std::array<float, 3>{static_cast<float>(sum[0] / (n * n)), static_cast<float>(sum[1] / (n * n)),
                               static_cast<float>(sum[2] / (n * n))});
    }
  };
  parallel_for(static_cast<std::size_t>(height), static_cast<unsigned>(options.threads),
               [&](std::size_t y, unsigned) { shade_row(static_cast<int>(y)); });
}

std::size_t pixel_index(int x, int y, int width) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
}

} // namespace

std::array<float, 3> wireframe_colour(int level) {
  static constexpr std::array<std::array<float, 3>, 6> cycle{{
      {0, 1, 0}, // 1 green
      {0, 0, 1}, // 2 blue
      {1, 0, 0}, // 3 red
      {1, 1, 0}, // 4 yellow
      {0, 1, 1}, // 5 cyan
      {1, 0, 1}, // 6 magenta
  }};
  if (level <= 0) return {1, 1, 1};
  return cycle[static_cast<std::size_t>((level - 1) % 6)];
}

LinearImage render_linear(const SolutionMesh& mesh, const Camera& camera, int width, int height,
                          const ToneMap& tone_map, const RenderOptions& options) {
  LinearImage image;
  check_options(width, height, options);
  image.width = width;
  image.height = height;
  image.pixels.assign(pixel_index(0, height, width), {0, 0, 0});
  shade_image(mesh, camera, width, height, &tone_map, options,
              [&](int x, int y, const std::array<float, 3>& c) { image.pixels[pixel_index(x, y, width)] = c; });
  return image;
}

LinearImage render_radiance(const SolutionMesh& mesh, const Camera& camera, int width, int height,
                            RenderOptions options) {
  LinearImage image;
  check_options(width, height, options);
  options.wireframe = false;
  options.constraints = false;
  image.width = width;
  image.height = height;
  image.pixels.assign(pixel_index(0, height, width), {0, 0, 0});
  shade_image(mesh, camera, width, height, nullptr, options,
              [&](int x, int y, const std::array<float, 3>& c) { image.pixels[pixel_index(x, y, width)] = c; });
  return image;
}

Image8 tone_mapped(const LinearImage& radiance, const ToneMap& tone_map) {
  Image8 out(radiance.width, radiance.height);
  for (std::size_t p = 0; p < radiance.pixels.size(); ++p) {
    const Rgb shown = tone_map.display({radiance.pixels[p][0], radiance.pixels[p][1], radiance.pixels[p][2]});
    for (std::size_t c = 0; c < 3; ++c) out.rgb[3 * p + c] = encode_srgb(shown[c]);
  }
  return out;
}

Image8 to_srgb8(const LinearImage& image) {
  Image8 out(image.width, image.height);
  for (std::size_t p = 0; p < image.pixels.size(); ++p)
    for (std::size_t c = 0; c < 3; ++c) out.rgb[3 * p + c] = encode_srgb(image.pixels[p][c]);
  return out;
}

Image8 render(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
              const RenderOptions& options) {
  // Straight to 8 bits: a large image never holds a float copy
  check_options(width, height, options);
  Image8 image(width, height);
  shade_image(mesh, camera, width, height, &tone_map, options, [&](int x, int y, const std::array<float, 3>& c) {
    std::uint8_t* p = image.pixel(x, y);
    for (std::size_t k = 0; k < 3; ++k) p[k] = encode_srgb(c[k]);
  });
  return image;
}

Image8 render_constraints(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
                          RenderOptions options) {
  options.constraints = true;
  return render(mesh, camera, width, height, tone_map, options);
}

Image8 render_wireframe(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
                        RenderOptions options) {
  options.wireframe = true;
  return render(mesh, camera, width, height, tone_map, options);
}

} // namespace penumbra
