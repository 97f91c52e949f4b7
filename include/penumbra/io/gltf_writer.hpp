#pragma once
// solution.glb (DESIGN.md sec. 6): the leaf triangles of solution.ply as a binary glTF 2.0 file
// for glTF viewers, one node per scene object. Written by hand (nlohmann-json for the JSON chunk).
//
// Layout of the file (glTF 2.0 sec. 4.4, little-endian throughout, chunks 4-byte aligned):
//
//   header   magic "glTF" | version 2 | total length                        12 bytes
//   chunk 0  length | "JSON" | the JSON text, padded with spaces
//   chunk 1  length | "BIN\0" | positions | COLOR_0 | _RADIANCE | indices, padded with zeros
//
// Vertex data is stored once, in solution.ply's vertex order (float VEC3, three buffer views of
// stride 12). Each object is a node with one mesh; its faces, in solution.ply's face order, are cut
// into runs of consecutive faces, one triangle primitive each. A primitive reads the vertex range
// [first, last] its faces use (accessors with a byte offset into the three views; first is the
// accessor's byteOffset / 12) and its indices count from `first`. Per face, `primitive.extras`
// holds two integer arrays in the primitive's triangle order: `level` (the depth in the polygon's
// hierarchy, 0 unsubdivided) and `polygon` (the scene polygon number), solution.ply's face
// properties.

#include "penumbra/io/ply_writer.hpp"
#include "penumbra/scene/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace penumbra {

/// The objects of a solution's triangles: one glTF node (and mesh) per named object.
struct GltfObjects {
  std::vector<std::string> names;   ///< per object, its node's and mesh's name
  std::vector<int> triangle_object; ///< per triangle, an index into names
  std::vector<int> emitter_polygons; ///< the numbers of the polygons that emit, ascending
};

/// Each triangle's object: the object of the scene polygon whose number is triangle.polygon; and
/// the scene's emitting polygons.
/// Throws std::invalid_argument for a polygon number the scene does not have, or a polygon without
/// a material. Cost: O(polygons log polygons + triangles).
GltfObjects scene_objects(const Scene& scene, const std::vector<PlyTriangle>& triangles);

/// The bytes of solution.glb: per vertex POSITION (with min and max), COLOR_0 (the sRGB decode of
/// colour, so a viewer's sRGB output shows the tone-mapped colour) and _RADIANCE (linear radiance
/// B/pi); one node per object that has triangles, in object order, each with its mesh of one
/// primitive per run of consecutive faces, the level and polygon arrays in its extras; one material
/// with KHR_materials_unlit. No triangles: no buffer, no nodes. Deterministic.
/// Object names that are not UTF-8 have their bad bytes replaced by U+FFFD.
/// Throws std::invalid_argument for a vertex index or object index out of range, or a
/// triangle_object not holding one object per triangle; std::length_error past 4 GiB.
std::string glb_bytes(const std::vector<PlyVertex>& vertices, const std::vector<PlyTriangle>& triangles,
                      const GltfObjects& objects);

/// Write glb_bytes to path (its folder created). Throws std::runtime_error naming the path on I/O
/// failure, and what glb_bytes throws.
void write_glb(const std::filesystem::path& path, const std::vector<PlyVertex>& vertices,
               const std::vector<PlyTriangle>& triangles, const GltfObjects& objects);

} // namespace penumbra
