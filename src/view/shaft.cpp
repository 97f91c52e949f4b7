#include "penumbra/view/shaft.hpp"

#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace penumbra {

namespace {

/// A candidate separating axis of a hull and a blocker, with the hull's projection onto it. Only
/// its enclosure is formed up front; the exact vector, only where the filter cannot decide.
struct Axis {
  enum class Kind { hull_triple, blocker_normal, edge_pair } kind = Kind::hull_triple;
  std::size_t i = 0, j = 0, k = 0; ///< hull points i, j (and k), or blocker edge k
  IntervalVector_3 approx;
  Interval hull_lo, hull_hi; ///< enclosures of min and max of the hull's points along the axis
  bool usable = true;        ///< false: the axis is certainly zero (parallel generators)
};

/// min and max of the interval projections of points onto d: enclosures of the exact min and max.
std::pair<Interval, Interval> project_range(const IntervalVector_3& d, std::span<const IntervalVector_3> pts) {
  Interval lo = dot(d, pts[0]), hi = lo;
  for (const IntervalVector_3& p : pts.subspan(1)) {
    Interval v = dot(d, p);
    lo = {std::min(lo.lo, v.lo), std::min(lo.hi, v.hi)};
    hi = {std::max(hi.lo, v.lo), std::max(hi.hi, v.hi)};
  }
  return {lo, hi};
}

/// Whether the axis d weakly separates the point sets (one's max at most the other's min). Exact.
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

/// The filter's verdict on one axis: +1 certainly separates, -1 certainly does not (the two ranges
/// overlap strictly), 0 undecided.
int filter_axis(const IntervalVector_3& d, const Interval& h_lo, const Interval& h_hi,
                std::span<const IntervalVector_3> blocker) {
  auto [b_lo, b_hi] = project_range(d, blocker);
  if (b_hi.hi <= h_lo.lo || h_hi.hi <= b_lo.lo) return 1;
  if (b_hi.lo > h_lo.hi && h_hi.lo > b_lo.hi) return -1;
  return 0;
}

/// The hull of two polygons with the axes that depend on it alone (its point triples' normals),
/// built once for every blocker tested against it.
class Hull {
public:
  Hull(std::span<const Point_3> a, std::span<const Point_3> b) {
    m_points.assign(a.begin(), a.end());
    m_points.insert(m_points.end(), b.begin(), b.end());
    std::sort(m_points.begin(), m_points.end(), LessXYZ{});
    m_points.erase(std::unique(m_points.begin(), m_points.end()), m_points.end());
    for (const Point_3& p : m_points) m_approx.push_back(to_interval(p));
    m_full = m_points.size() >= 4 && is_full();
    if (!m_full) return;
    const std::vector<Point_3>& h = m_points;
    for (std::size_t i = 0; i < h.size(); ++i)
      for (std::size_t j = i + 1; j < h.size(); ++j)
        for (std::size_t k = j + 1; k < h.size(); ++k)
          m_axes.push_back(axis({.kind = Axis::Kind::hull_triple, .i = i, .j = j, .k = k}, cross(m_approx[j] - m_approx[i], m_approx[k] - m_approx[i])));
  }

  /// Whether the closed convex polygon `blocker` meets the hull's interior: no separating axis
  /// among the hull's triple normals, the blocker's normal and the hull's point pairs crossed with
  /// the blocker's edges. Each axis is decided by the filter first, exactly only where it cannot.
  bool meets_interior(std::span<const Point_3> blocker) const {
    if (!m_full || blocker.size() < 3) return false;
    std::vector<IntervalVector_3> bq;
    for (const Point_3& p : blocker) bq.push_back(to_interval(p));
    std::vector<Axis> undecided;
    auto decide = [&](const Axis& x) {
      if (!x.usable) return false; // a zero axis separates nothing
      int f = filter_axis(x.approx, x.hull_lo, x.hull_hi, bq);
      if (f == 0) undecided.push_back(x);
      return f > 0;
    };
    // The blocker's normal (newell_normal's sum, in intervals)
    IntervalVector_3 nb{Interval::point(0), Interval::point(0), Interval::point(0)};
    for (std::size_t i = 1; i + 1 < bq.size(); ++i) nb = nb + cross(bq[i] - bq[0], bq[i + 1] - bq[0]);
    if (decide(axis({.kind = Axis::Kind::blocker_normal}, nb))) return false;
    for (const Axis& x : m_axes)
      if (decide(x)) return false;
    const std::vector<Point_3>& h = m_points;
    for (std::size_t i = 0; i < h.size(); ++i)
      for (std::size_t j = i + 1; j < h.size(); ++j)
        for (std::size_t k = 0; k < blocker.size(); ++k) {
          std::size_t k1 = (k + 1) % blocker.size();
          if (decide(axis({.kind = Axis::Kind::edge_pair, .i = i, .j = j, .k = k}, cross(m_approx[j] - m_approx[i], bq[k1] - bq[k])))) return false;
        }
    for (const Axis& x : undecided)
      if (separates(exact(x, blocker), h, blocker)) return false;
    return true;
  }

private:
  /// The exact vector of an axis the filter left undecided.
  Vector_3 exact(const Axis& x, std::span<const Point_3> blocker) const {
    const std::vector<Point_3>& h = m_points;
    switch (x.kind) {
    case Axis::Kind::hull_triple: return cross(h[x.j] - h[x.i], h[x.k] - h[x.i]);
    case Axis::Kind::blocker_normal: return newell_normal(blocker);
    case Axis::Kind::edge_pair: return cross(h[x.j] - h[x.i], blocker[(x.k + 1) % blocker.size()] - blocker[x.k]);
    }
    return {0, 0, 0};
  }

  Axis axis(Axis shape, const IntervalVector_3& approx) const {
    Axis x = shape;
    x.approx = approx;
    if (approx.x.is_zero() && approx.y.is_zero() && approx.z.is_zero()) {
      x.usable = false;
      return x;
    }
    std::tie(x.hull_lo, x.hull_hi) = project_range(approx, m_approx);
    return x;
  }

  /// Some four hull points are not coplanar (a flat hull has no interior).
  bool is_full() const {
    const std::vector<Point_3>& h = m_points;
    for (std::size_t i = 2; i < h.size(); ++i)
      for (std::size_t j = i + 1; j < h.size(); ++j)
        if (orientation(h[0], h[1], h[i], h[j]) != Sign::zero) return true;
    // h[0], h[1] may be aligned with every other point: test all triples against a fourth
    for (std::size_t i = 0; i < h.size(); ++i)
      for (std::size_t j = i + 1; j < h.size(); ++j)
        for (std::size_t k = j + 1; k < h.size(); ++k)
          for (std::size_t l = k + 1; l < h.size(); ++l)
            if (orientation(h[i], h[j], h[k], h[l]) != Sign::zero) return true;
    return false;
  }

  std::vector<Point_3> m_points;
  std::vector<IntervalVector_3> m_approx;
  std::vector<Axis> m_axes;
  bool m_full = false;
};

} // namespace

bool meets_hull_interior(std::span<const Point_3> a, std::span<const Point_3> b, std::span<const Point_3> blocker) {
  return Hull(a, b).meets_interior(blocker);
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

std::vector<int> ShaftCuller::blockers(std::span<const Point_3> a, std::span<const Point_3> b, int skip_a, int skip_b,
                                      bool first_only, std::optional<std::span<const int>> candidates) const {
  std::vector<Point_3> both(a.begin(), a.end());
  both.insert(both.end(), b.begin(), b.end());
  Hull hull(a, b);
  std::vector<int> out;
  std::vector<int> found;
  if (!candidates) found = m_impl->tree.query(internal::Box3::around(both));
  for (int c : candidates ? *candidates : std::span<const int>(found)) {
    if (c == skip_a || c == skip_b) continue;
    for (const std::array<Point_3, 3>& t : m_impl->triangles[static_cast<std::size_t>(c)])
      if (hull.meets_interior(t)) {
        out.push_back(c);
        if (first_only) return out;
        break;
      }
  }
  return out;
}

std::vector<int> ShaftCuller::potential_blockers(int a, int b) const {
  return blockers(m_impl->points.at(static_cast<std::size_t>(a)), m_impl->points.at(static_cast<std::size_t>(b)), a, b,
                  false, std::nullopt);
}

bool ShaftCuller::may_be_occluded(int a, int b) const {
  return !blockers(m_impl->points.at(static_cast<std::size_t>(a)), m_impl->points.at(static_cast<std::size_t>(b)), a, b,
                   true, std::nullopt)
              .empty();
}

std::vector<int> ShaftCuller::blocker_list(const Element& a, const Element& b) const {
  return blockers(a.points, b.points, a.polygon, b.polygon, false, std::nullopt);
}

std::vector<int> ShaftCuller::blocker_list(const Element& a, const Element& b, std::span<const int> candidates) const {
  return blockers(a.points, b.points, a.polygon, b.polygon, false, candidates);
}

} // namespace penumbra
