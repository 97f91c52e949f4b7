#pragma once
// One Embree 3 triangle mesh of every polygon of a scene, shared by the ray-cast form factor
// (RayCaster) and the path-traced reference (PathTracer): the polygons ear-clipped exactly
// (internal::triangulate_planar), vertices rounded to float for Embree and kept in double.

#include "penumbra/scene/scene.hpp"

#include <embree3/rtcore.h>

#include <array>
#include <vector>

namespace penumbra::internal {

using Vec = std::array<double, 3>;

class EmbreeScene {
public:
  /// `filter` becomes the mesh's intersection and occlusion filter (nullptr: none).
  /// Throws std::runtime_error if Embree fails, std::invalid_argument if a polygon cannot be
  /// triangulated (the loader's polygons always can). Cost: one BVH build (high quality, robust).
  EmbreeScene(const Scene& scene, RTCFilterFunctionN filter);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene scene() const { return m_scene; }
  /// Embree primID -> index into Scene::polygons.
  const std::vector<int>& triangle_polygon() const { return m_triangle_polygon; }
  /// Per polygon (index into Scene::polygons), its triangles in double, counter-clockwise about its normal.
  const std::vector<std::vector<std::array<Vec, 3>>>& triangles() const { return m_triangles; }

private:
  void check(const char* what) const;
  RTCDevice m_device = nullptr;
  RTCScene m_scene = nullptr;
  std::vector<int> m_triangle_polygon;
  std::vector<std::vector<std::array<Vec, 3>>> m_triangles;
};

/// A ray from org along dir (rounded to float) over t in [tnear, tfar].
RTCRay make_ray(const Vec& org, const Vec& dir, float tnear, float tfar);

} // namespace penumbra::internal
