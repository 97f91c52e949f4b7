#include "penumbra/scene/scene.hpp"

#include "penumbra/exact/predicates.hpp"

#include <ostream>
#include <set>

namespace penumbra {

std::vector<Point_3> Scene::points_of(const Polygon& p) const {
  std::vector<Point_3> pts;
  pts.reserve(p.vertices.size());
  for (int v : p.vertices) pts.push_back(vertices[static_cast<std::size_t>(v)]);
  return pts;
}

std::vector<int> Scene::emitters() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < polygons.size(); ++i)
    if (materials[static_cast<std::size_t>(polygons[i].material)].is_emitter()) out.push_back(static_cast<int>(i));
  return out;
}

bool Scene::is_valid(std::ostream* why) const {
  auto fail = [&](const std::string& msg, std::size_t i) {
    if (why) *why << "polygon " << i << ": " << msg << '\n';
    return false;
  };
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const Polygon& p = polygons[i];
    if (p.vertices.size() < 3) return fail("fewer than 3 vertices", i);
    for (int v : p.vertices)
      if (v < 0 || static_cast<std::size_t>(v) >= vertices.size()) return fail("vertex index out of range", i);
    if (std::set<int>(p.vertices.begin(), p.vertices.end()).size() != p.vertices.size())
      return fail("repeated vertex", i);
    if (p.material < 0 || static_cast<std::size_t>(p.material) >= materials.size()) return fail("material out of range", i);
    if (p.object < 0 || static_cast<std::size_t>(p.object) >= objects.size()) return fail("object out of range", i);
    std::vector<Point_3> pts = points_of(p);
    if (p.normal.is_zero()) return fail("zero normal", i);
    if (!(newell_normal(pts) == p.normal)) return fail("normal is not the Newell normal", i);
    for (const Point_3& q : pts)
      if (sgn(dot(p.normal, q - pts[0])) != 0) return fail("vertex off the polygon's plane", i);
    if (i > 0) {
      const Polygon& prev = polygons[i - 1];
      if (prev.number > p.number || (prev.number == p.number && prev.part >= p.part))
        return fail("polygons not sorted by (number, part)", i);
    }
    if (p.number < 0 || p.number >= face_statements) return fail("number out of range", i);
  }
  return true;
}

} // namespace penumbra
