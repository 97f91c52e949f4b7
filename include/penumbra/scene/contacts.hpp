#pragma once
// Exact detection of touching polygons, the pre-process paper sec. 7.1 calls necessary for the
// treatment of degeneracies. Two polygons touch when they meet but their interiors do not cross:
// a box resting on a floor, a light flush with a ceiling, boxes stacked face to face.
// Pairs that share a vertex of the same object are mesh neighbours, not contacts, and are skipped.

#include "penumbra/scene/scene.hpp"

#include <vector>

namespace penumbra {

enum class ContactKind {
  point,   ///< they meet in isolated points only (a corner on a face, two edges crossing)
  segment, ///< they meet along a segment of positive length (a box's edge on a floor)
  overlap, ///< coplanar, and their interiors overlap with positive area (a light flush with a ceiling)
  crossing ///< not a contact: their interiors cross (interpenetrating geometry)
};

const char* to_string(ContactKind k);

struct Contact {
  int a = 0, b = 0;     ///< indices into Scene::polygons, a < b
  ContactKind kind = ContactKind::point;
  bool coplanar = false;
  bool same_facing = false;       ///< coplanar with normals pointing the same way
  std::vector<Point_3> locus;     ///< a witness: the point, or the two ends of one contact segment
  Real overlap_area = 0;          ///< for ContactKind::overlap: area of the common region
};

/// All contacts between polygons, sorted by (a, b). Exact: every decision is an exact predicate;
/// only overlap_area is rounded. Cost: candidate pairs from a bounding-box sweep (CGAL
/// box_intersection_d), then O(n_a n_b) exact work per candidate pair.
std::vector<Contact> find_contacts(const Scene& scene);

} // namespace penumbra
