#pragma once
// solution.ply (DESIGN.md sec. 6): the leaf triangles of every polygon's hierarchy.

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace penumbra {

struct PlyVertex {
  std::array<float, 3> position{};
  std::array<float, 3> radiance{};      ///< linear outgoing radiance B/pi per channel (r g b)
  std::array<std::uint8_t, 3> colour{}; ///< tone-mapped display colour (red green blue)
};

struct PlyTriangle {
  std::array<std::uint32_t, 3> vertices{};
  std::int32_t polygon = 0; ///< the scene polygon number it belongs to
  std::int32_t level = 0;   ///< its depth in the polygon's hierarchy (0: unsubdivided)
};

struct PlyMesh {
  std::vector<PlyVertex> vertices;
  std::vector<PlyTriangle> triangles;
};

enum class PlyFormat { binary_little_endian, ascii };

/// Write a triangle mesh with per-vertex radiance and colour and a per-face polygon number and level.
/// Throws std::runtime_error naming the path on I/O failure or on a vertex index out of range.
void write_ply(const std::filesystem::path& path, const std::vector<PlyVertex>& vertices,
               const std::vector<PlyTriangle>& triangles, PlyFormat format = PlyFormat::binary_little_endian);

} // namespace penumbra
