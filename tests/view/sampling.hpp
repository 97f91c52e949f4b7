#pragma once
// An independent check of a visible region (tests and fuzz/fuzz_view.cpp): exact point sampling on
// the source, each sample's visibility decided by exact segment-triangle orientation tests against
// every other polygon, compared with membership in the region.
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/visible_region.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace penumbra::view_checks {

inline std::string describe(const VisibleRegion& r) {
  std::ostringstream os;
  os << r.loops.size() << " loops\n";
  for (const auto& loop : r.loops) {
    for (const RegionVertex& v : loop) {
      os << "  " << to_string(v.point) << ' ' << to_string(v.kind);
      for (const ViewGenerator& g : v.generators) os << ' ' << to_string(g.kind) << '(' << g.polygon << ',' << g.index << ')';
      os << '\n';
    }
    os << "  --\n";
  }
  return os.str();
}

/// Whether q (on the source's plane, whose normal's dominant axis is `axis`) is visible in the
/// region: inside an odd number of loops (outer boundaries contain their holes). nullopt if q is on
/// a loop's boundary.
inline std::optional<bool> region_contains(const VisibleRegion& r, int axis, const Point_3& q3) {
  int inside = 0;
  Point_2 q = project(q3, axis, false);
  for (const std::vector<Point_3>& loop : r.point_loops()) {
    std::vector<Point_2> flat;
    for (const Point_3& p : loop) flat.push_back(project(p, axis, false));
    BoundedSide side = bounded_side(flat, q);
    if (side == BoundedSide::on_boundary) return std::nullopt;
    inside += side == BoundedSide::inside;
  }
  return inside % 2 == 1;
}

/// Independent occlusion test: does the open segment (p, s) meet triangle t? It meets t's plane
/// only if p and s are strictly on opposite sides (an end in the plane, or the segment in it, is no
/// block). nullopt when the line grazes an edge or vertex of t: the measure-zero cases the
/// regularized region does not decide.
inline std::optional<bool> segment_hits_triangle(const Point_3& p, const Point_3& s, const std::array<Point_3, 3>& t) {
  Sign sp = orientation(t[0], t[1], t[2], p), ss = orientation(t[0], t[1], t[2], s);
  if (sp == Sign::zero || ss == Sign::zero || sp == ss) return false;
  Sign a = orientation(p, s, t[0], t[1]), b = orientation(p, s, t[1], t[2]), c = orientation(p, s, t[2], t[0]);
  if (a == Sign::zero || b == Sign::zero || c == Sign::zero) return std::nullopt;
  return a == b && b == c;
}

/// Compare a region with exact point sampling on the source: each sample's visibility by
/// segment-triangle tests against every other polygon's fan triangles (scene polygons here are
/// convex) must match membership in the region.
struct SamplingCheck {
  int decided = 0;
  int mismatches = 0;
  std::string first_mismatch;
};

inline SamplingCheck check_by_sampling(const Scene& scene, const VisibleRegion& r, int samples, unsigned seed) {
  const Polygon& src = scene.polygons[static_cast<std::size_t>(r.source)];
  std::vector<Point_3> s3 = scene.points_of(src);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> unit(1, 1023);
  SamplingCheck out;
  for (int k = 0; k < samples; ++k) {
    // A point of the source's quad: bilinear in exact dyadic weights (all test sources are parallelograms)
    Rational u(unit(rng), 1024), v(unit(rng), 1024);
    u.canonicalize(); // GMP's arithmetic requires lowest terms
    v.canonicalize();
    Point_3 s = s3[0] + u * (s3[1] - s3[0]) + v * (s3[3] - s3[0]);
    std::optional<bool> blocked = false;
    for (std::size_t b = 0; b < scene.polygons.size() && blocked && !*blocked; ++b) {
      if (static_cast<int>(b) == r.source) continue;
      std::vector<Point_3> pts = scene.points_of(scene.polygons[b]);
      for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
        std::optional<bool> hit = segment_hits_triangle(r.viewpoint, s, {pts[0], pts[i], pts[i + 1]});
        if (!hit) {
          blocked = std::nullopt;
          break;
        }
        if (*hit) {
          blocked = true;
          break;
        }
      }
    }
    std::optional<bool> visible = region_contains(r, dominant_axis(src.normal), s);
    if (!blocked || !visible) continue;
    ++out.decided;
    if (*visible == *blocked && out.mismatches++ == 0)
      out.first_mismatch = "sample " + to_string(s) + (*blocked ? " is blocked" : " is not blocked") +
                           " but the region says otherwise\n" + describe(r);
  }
  return out;
}

/// A loop rotated to start at its smallest vertex; loops sorted: regions compared whatever the order.
inline std::vector<std::vector<std::pair<Point_3, RegionVertexKind>>> canonical(const VisibleRegion& r) {
  std::vector<std::vector<std::pair<Point_3, RegionVertexKind>>> loops;
  for (const std::vector<RegionVertex>& loop : r.loops) {
    std::vector<std::pair<Point_3, RegionVertexKind>> l;
    for (const RegionVertex& v : loop) l.emplace_back(v.point, v.kind);
    auto smallest = std::min_element(l.begin(), l.end(), [](const auto& a, const auto& b) {
      return compare_xyz(a.first, b.first) < 0;
    });
    std::rotate(l.begin(), smallest, l.end());
    loops.push_back(std::move(l));
  }
  std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) {
    return compare_xyz(a.front().first, b.front().first) < 0;
  });
  return loops;
}

/// Every vertex of a region with its kind, generators and tags, sorted by point: equal for regions
/// built differently with the same vertices, whatever the loops' order and starting points.
inline std::vector<std::tuple<Point_3, RegionVertexKind, std::vector<ViewGenerator>, std::vector<Degeneracy>>>
vertex_generators(const VisibleRegion& r) {
  std::vector<std::tuple<Point_3, RegionVertexKind, std::vector<ViewGenerator>, std::vector<Degeneracy>>> out;
  for (const std::vector<RegionVertex>& loop : r.loops)
    for (const RegionVertex& v : loop) out.emplace_back(v.point, v.kind, v.generators, v.tags);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return compare_xyz(std::get<0>(a), std::get<0>(b)) < 0; });
  return out;
}

/// Equal regions: the same canonical loops (points and kinds), vector area and blockers.
inline bool same_region(const VisibleRegion& a, const VisibleRegion& b) {
  auto ca = canonical(a), cb = canonical(b);
  if (ca.size() != cb.size()) return false;
  for (std::size_t i = 0; i < ca.size(); ++i) {
    if (ca[i].size() != cb[i].size()) return false;
    for (std::size_t j = 0; j < ca[i].size(); ++j)
      if (!(ca[i][j].first == cb[i][j].first) || ca[i][j].second != cb[i][j].second) return false;
  }
  return a.vector_area_2x() == b.vector_area_2x() && a.blocker_polygons == b.blocker_polygons;
}

} // namespace penumbra::view_checks
