#pragma once
// Scene files the tests walk through, and a scene turned to face a point.

#include "penumbra/scene/scene.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

namespace penumbra::test {

/// Every .obj file of degenerate_scenes/ and scenes/, sorted.
inline std::vector<std::filesystem::path> corpus_obj_files() {
  std::vector<std::filesystem::path> files;
  for (const char* dir : {"degenerate_scenes", "scenes"})
    for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(PENUMBRA_SOURCE_DIR) / dir))
      if (entry.path().extension() == ".obj") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// The scene with every polygon turned to face p (one-sided sources, two-sided closure).
inline Scene facing(const Scene& s, const Point_3& p) {
  Scene t = s;
  for (Polygon& poly : t.polygons) {
    const Point_3& v0 = t.vertices[static_cast<std::size_t>(poly.vertices[0])];
    if (sgn(dot(poly.normal, p - v0)) >= 0) continue;
    std::reverse(poly.vertices.begin(), poly.vertices.end());
    poly.normal = -poly.normal;
  }
  return t;
}

} // namespace penumbra::test
