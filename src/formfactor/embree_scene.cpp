#include "penumbra/formfactor/internal/embree_scene.hpp"

#include "penumbra/scene/internal/polygon_split.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace penumbra::internal {

void EmbreeScene::check(const char* what) const {
  RTCError e = rtcGetDeviceError(m_device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
}

EmbreeScene::EmbreeScene(const Scene& scene, RTCFilterFunctionN filter) {
  m_device = rtcNewDevice(nullptr);
  if (!m_device) throw std::runtime_error("Embree: rtcNewDevice failed");

  // Triangulate every polygon once: float vertices for Embree, double ones for the caller
  std::vector<float> vertices;
  std::vector<unsigned> indices;
  for (std::size_t pi = 0; pi < scene.polygons.size(); ++pi) {
    const Polygon& poly = scene.polygons[pi];
    const std::vector<Point_3> pts = scene.points_of(poly);
    std::optional<std::vector<std::array<int, 3>>> tris = triangulate_planar(pts, poly.normal);
    if (!tris) throw std::invalid_argument("EmbreeScene: a polygon could not be triangulated");
    const unsigned base = static_cast<unsigned>(vertices.size() / 3);
    std::vector<Vec> vs;
    for (const Point_3& q : pts) {
      vs.push_back({to_real(q.x), to_real(q.y), to_real(q.z)});
      for (double c : vs.back()) vertices.push_back(static_cast<float>(c));
    }
    m_triangles.emplace_back();
    for (const std::array<int, 3>& t : *tris) {
      for (int k : t) indices.push_back(base + static_cast<unsigned>(k));
      m_triangle_polygon.push_back(static_cast<int>(pi));
      m_triangles.back().push_back(
          {vs[static_cast<std::size_t>(t[0])], vs[static_cast<std::size_t>(t[1])], vs[static_cast<std::size_t>(t[2])]});
    }
  }

  // Build one Embree triangle mesh with the filter
  m_scene = rtcNewScene(m_device);
  rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
  if (!indices.empty()) {
    RTCGeometry geom = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), vertices.size() / 3));
    unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                  3 * sizeof(unsigned), indices.size() / 3));
    check("buffer allocation");
    std::copy(vertices.begin(), vertices.end(), vb);
    std::copy(indices.begin(), indices.end(), ib);
    if (filter) {
      rtcSetGeometryOccludedFilterFunction(geom, filter);
      rtcSetGeometryIntersectFilterFunction(geom, filter);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m_scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(m_scene);
  check("scene build");
}

EmbreeScene::~EmbreeScene() {
  if (m_scene) rtcReleaseScene(m_scene);
  if (m_device) rtcReleaseDevice(m_device);
}

RTCRay make_ray(const Vec& org, const Vec& dir, float tnear, float tfar) {
  RTCRay ray;
  ray.org_x = static_cast<float>(org[0]);
  ray.org_y = static_cast<float>(org[1]);
  ray.org_z = static_cast<float>(org[2]);
  ray.dir_x = static_cast<float>(dir[0]);
  ray.dir_y = static_cast<float>(dir[1]);
  ray.dir_z = static_cast<float>(dir[2]);
  ray.tnear = tnear;
  ray.tfar = tfar;
  ray.time = 0;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  return ray;
}

} // namespace penumbra::internal
