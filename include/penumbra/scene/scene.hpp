#pragma once
// The scene model: exact vertices, one-sided planar polygons with their materials and objects.
// Ref: DESIGN.md sec. 3 (exact input), sec. 6 (scene files); paper sec. 7.1.

#include "penumbra/exact/point.hpp"
#include "penumbra/scene/diagnostic.hpp"

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

namespace penumbra {

using Rgb = std::array<Real, 3>;

struct Material {
  std::string name;
  Rgb kd{0, 0, 0}; ///< diffuse reflectance, each channel in [0, 1)
  Rgb ke{0, 0, 0}; ///< emitted radiance L_e in W/(m^2 sr); the solver uses radiosity B = pi L
  FileLoc loc;     ///< where it was defined (the newmtl line), empty for the default material
  bool is_emitter() const { return ke[0] > 0 || ke[1] > 0 || ke[2] > 0; }
};

/// A named group of polygons: an OBJ `o` statement (or `g` where a file has no `o`). Contacts are
/// looked for between polygons that no shared vertex connects, within or across objects.
struct Object {
  std::string name;
  FileLoc loc;
};

/// A planar, simple, one-sided polygon. Its front is the side its counter-clockwise normal points
/// to; backs neither emit nor receive, but every polygon occludes from both sides.
struct Polygon {
  int number = 0;            ///< 0-based ordinal of its `f` statement; kept by the parts of a split face
  int part = 0;              ///< 0 for a face kept whole; i for the i-th triangle of a split face
  std::vector<int> vertices; ///< indices into Scene::vertices, counter-clockwise seen from the front
  int material = 0;          ///< index into Scene::materials
  int object = 0;            ///< index into Scene::objects
  FileLoc loc;               ///< the `f` line
  Vector_3 normal;           ///< exact Newell normal: front direction, length twice the area
  Real area = 0;             ///< to_real of the exact area's square root
};

struct Scene {
  std::string path;
  std::vector<Point_3> vertices; ///< unique exact points (OBJ vertices merged by exact coordinates)
  std::vector<Polygon> polygons;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Diagnostic> warnings;
  int face_statements = 0; ///< number of `f` statements read (polygon numbers run below it)

  std::vector<Point_3> points_of(const Polygon& p) const;
  std::vector<int> emitters() const;

  /// Structural invariants: indices in range, at least 3 distinct vertices per polygon, non-zero
  /// normal equal to the Newell normal, all vertices on the plane, polygons sorted by (number, part).
  /// Exact. Cost: O(total vertices).
  bool is_valid(std::ostream* why = nullptr) const;
};

} // namespace penumbra
