#include "penumbra/radiosity/shaft.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"

#include <algorithm>
#include <stdexcept>

namespace penumbra {

namespace {

/// Whether the axis d weakly separates the point sets (one's max at most the other's min).
bool separates(const Vector_3& d, std::span<const Point_3> h, std::span<const Point_3> b) {
  if (d.is_zero()) return false;
  const Point_3 o{0, 0, 0};
  Rational h_min = dot(d, h[0] - o), h_max = h_min;
  for (const Point_3& p : h.subspan(1)) {
    Rational v = dot(d, p - o);
    if (v < h_min) h_min = v;
    if (v > h_max) h_max = v;
  }
  Rational b_min = dot(d, b[0] - o), b_max = b_min;
  for (const Point_3& p : b.subspan(1)) {
    Rational v = dot(d, p - o);
    if (v < b_min) b_min = v;
    if (v > b_max) b_max = v;
  }
  return b_max <= h_min || h_max <= b_min;
}

} // namespace

bool meets_hull_interior(std::span<const Point_3> a, std::span<const Point_3> b, std::span<const Point_3> blocker) {
  std::vector<Point_3> h(a.begin(), a.end());
  h.insert(h.end(), b.begin(), b.end());
  std::sort(h.begin(), h.end(), LessXYZ{});
  h.erase(std::unique(h.begin(), h.end()), h.end());
  if (h.size() < 4 || blocker.size() < 3) return false;

  // A flat hull has no interior
  bool full = false;
  for (std::size_t i = 2; i < h.size() && !full; ++i)
    for (std::size_t j = i + 1; j < h.size() && !full; ++j)
      full = orientation(h[0], h[1], h[i], h[j]) != Sign::zero;
  if (!full) {
    // h[0], h[1] may be aligned with every other point: test all triples against a fourth
    for (std::size_t i = 0; i < h.size() && !full; ++i)
      for (std::size_t j = i + 1; j < h.size() && !full; ++j)
        for (std::size_t k = j + 1; k < h.size() && !full; ++k)
          for (std::size_t l = k + 1; l < h.size() && !full; ++l) full = orientation(h[i], h[j], h[k], h[l]) != Sign::zero;
    if (!full) return false;
  }

  // Separating axes: the hull's facet normals (among its point triples), the blocker's normal, and
  // hull edges (among point pairs) crossed with blocker edges
  if (separates(newell_normal(blocker), h, blocker)) return false;
  for (std::size_t i = 0; i < h.size(); ++i)
    for (std::size_t j = i + 1; j < h.size(); ++j) {
      Vector_3 e = h[j] - h[i];
      for (std::size_t k = j + 1; k < h.size(); ++k)
        if (separates(cross(e, h[k] - h[i]), h, blocker)) return false;
      for (std::size_t k = 0; k < blocker.size(); ++k)
        if (separates(cross(e, blocker[(k + 1) % blocker.size()] - blocker[k]), h, blocker)) return false;
    }
  return true;
}

bool can_exchange(const Scene& scene, int a, int b) {
  const Polygon& pa = scene.polygons.at(static_cast<std::size_t>(a));
  const Polygon& pb = scene.polygons.at(static_cast<std::size_t>(b));
  std::vector<Point_3> va = scene.points_of(pa), vb = scene.points_of(pb);
  auto some_in_front = [](const std::vector<Point_3>& pts, const Polygon& plane, const Point_3& on_plane) {
    return std::any_of(pts.begin(), pts.end(), [&](const Point_3& p) { return sgn(dot(plane.normal, p - on_plane)) > 0; });
  };
  return some_in_front(vb, pa, va[0]) && some_in_front(va, pb, vb[0]);
}

struct ShaftCuller::Impl {
  const Scene* scene = nullptr;
  std::vector<std::vector<Point_3>> points;
  std::vector<std::vector<std::array<Point_3, 3>>> triangles;
  internal::BoxTree tree;
};

ShaftCuller::ShaftCuller(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->scene = &scene;
  std::vector<internal::Box3> boxes;
  for (const Polygon& p : scene.polygons) {
    std::vector<Point_3> pts = scene.points_of(p);
    int axis = dominant_axis(p.normal);
    std::vector<Point_2> flat;
    for (const Point_3& v : pts) flat.push_back(project(v, axis, false));
    auto tris = internal::ear_clip(flat);
    if (!tris) throw std::logic_error("ShaftCuller: a scene polygon could not be triangulated");
    std::vector<std::array<Point_3, 3>> ts;
    for (const auto& t : *tris)
      ts.push_back({pts[static_cast<std::size_t>(t[0])], pts[static_cast<std::size_t>(t[1])], pts[static_cast<std::size_t>(t[2])]});
    boxes.push_back(internal::Box3::around(pts));
    m_impl->points.push_back(std::move(pts));
    m_impl->triangles.push_back(std::move(ts));
  }
  m_impl->tree = internal::BoxTree(std::move(boxes));
}

ShaftCuller::~ShaftCuller() = default;

std::vector<int> ShaftCuller::potential_blockers(int a, int b) const {
  const std::vector<Point_3>& pa = m_impl->points.at(static_cast<std::size_t>(a));
  const std::vector<Point_3>& pb = m_impl->points.at(static_cast<std::size_t>(b));
  std::vector<Point_3> both = pa;
  both.insert(both.end(), pb.begin(), pb.end());
  std::vector<int> out;
  for (int c : m_impl->tree.query(internal::Box3::around(both))) {
    if (c == a || c == b) continue;
    for (const std::array<Point_3, 3>& t : m_impl->triangles[static_cast<std::size_t>(c)])
      if (meets_hull_interior(pa, pb, t)) {
        out.push_back(c);
        break;
      }
  }
  return out;
}

} // namespace penumbra
