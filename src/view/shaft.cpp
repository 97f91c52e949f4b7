#include "penumbra/view/shaft.hpp"

#include "penumbra/exact/bounded.hpp"
#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"

#include <algorithm>
#include <stdexcept>

namespace penumbra {

namespace {

using Vec3d = Double_3;

/// Bit k set: coordinate k of v is exactly zero.
unsigned zero_mask(const Vector_3& v) { return (sgn(v.x) == 0 ? 1u : 0u) | (sgn(v.y) == 0 ? 2u : 0u) | (sgn(v.z) == 0 ? 4u : 0u); }

/// Whether the cross product of two vectors with these zero masks is zero by their zeros alone
/// (both along one coordinate axis, say), so that no arithmetic need decide it.
bool cross_structurally_zero(unsigned a, unsigned b) {
  auto zero = [](unsigned m, int k) { return (m >> k) & 1u; };
  // component i of a x b is a_j b_k - a_k b_j, (i, j, k) cyclic
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3, k = (i + 2) % 3;
    if (!((zero(a, j) || zero(b, k)) && (zero(a, k) || zero(b, j)))) return false;
  }
  return true;
}

/// n·(x - o), with its bound.
Bounded plane_value(const Vec3d& n, const Vec3d& x, const Vec3d& o) { return dot(bounded(n), bounded(x) - bounded(o)); }

/// What a set of bounded values says of their exact values: each lies in [v - e, v + e], so every
/// exact value is at least lo_min and at most hi_max, the largest at least lo_max and the smallest
/// at most hi_min.
struct Spread {
  double lo_min = HUGE_VAL, lo_max = -HUGE_VAL, hi_min = HUGE_VAL, hi_max = -HUGE_VAL;
  void add(const Bounded& v) {
    double e = error(v), lo = v.v - e, hi = v.v + e;
    lo_min = std::min(lo_min, lo);
    lo_max = std::max(lo_max, lo);
    hi_min = std::min(hi_min, hi);
    hi_max = std::max(hi_max, hi);
  }
};

/// The filter's verdict on one axis from the spreads of the hull's and the blocker's projections:
/// +1 certainly separates (one set's exact max at most the other's exact min), -1 certainly does
/// not (each set has a value strictly beyond some value of the other), 0 undecided.
int verdict(const Spread& h, const Spread& b) {
  if (b.hi_max <= h.lo_min || h.hi_max <= b.lo_min) return 1;
  if (h.hi_min < b.lo_max && b.hi_min < h.lo_max) return -1;
  return 0;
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

/// A box enclosing exact points: each added by its doubles (within one unit in the last place of
/// it, so widened by one), or by its interval enclosure where they are outside the filter's range.
struct Box {
  Vec3d lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  void add(const Point_3& p, const Vec3d& d, bool in_range) {
    const Interval x = in_range ? Interval{interval_detail::down(d[0]), interval_detail::up(d[0])} : to_interval(p.x);
    const Interval y = in_range ? Interval{interval_detail::down(d[1]), interval_detail::up(d[1])} : to_interval(p.y);
    const Interval z = in_range ? Interval{interval_detail::down(d[2]), interval_detail::up(d[2])} : to_interval(p.z);
    const Vec3d l{x.lo, y.lo, z.lo}, h{x.hi, y.hi, z.hi};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], l[k]);
      hi[k] = std::max(hi[k], h[k]);
    }
  }
  /// A coordinate plane weakly separates the two boxes' exact points.
  bool apart(const Box& o) const {
    for (int k = 0; k < 3; ++k)
      if (hi[k] <= o.lo[k] || o.hi[k] <= lo[k]) return true;
    return false;
  }
};

/// A convex blocker polygon (a scene polygon, or a triangle of a non-convex one) prepared once for
/// every shaft it is tested against: exact points, edges and plane normal, their doubles, its box.
struct Shape {
  std::vector<Point_3> points;
  std::vector<Vector_3> edges; ///< points[k + 1] - points[k], cyclically
  std::vector<unsigned> edge_zeros;
  Vector_3 normal; ///< Newell's; zero for a shape without area
  std::vector<Vec3d> p, e;
  Vec3d n{};
  Box box;
  bool in_range = true; ///< every double within the filter's range

  explicit Shape(std::span<const Point_3> pts) : points(pts.begin(), pts.end()), normal(newell_normal(pts)) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      edges.push_back(points[(k + 1) % points.size()] - points[k]);
      edge_zeros.push_back(zero_mask(edges.back()));
      e.push_back(filter_input(edges.back(), in_range));
      bool point_in_range = true;
      p.push_back(filter_input(points[k], point_in_range));
      box.add(points[k], p.back(), point_in_range);
      in_range &= point_in_range;
    }
    n = filter_input(normal, in_range);
  }
};

/// The convex hull of two elements, as its facets and edges, built once for every blocker tested
/// against it. A convex polygon meets the hull's interior unless some plane weakly separates them,
/// and then one does that is a facet's plane, the polygon's plane, or parallel to an edge of each
/// (the facets of the Minkowski difference of two convex polytopes), so these axes decide.
class Hull {
public:
  Hull(std::span<const Point_3> a, std::span<const Point_3> b) {
    m_points.assign(a.begin(), a.end());
    m_points.insert(m_points.end(), b.begin(), b.end());
    std::sort(m_points.begin(), m_points.end(), LessXYZ{});
    m_points.erase(std::unique(m_points.begin(), m_points.end()), m_points.end());
    for (const Point_3& p : m_points) {
      bool in_range = true;
      m_p.push_back(filter_input(p, in_range));
      m_in_range &= in_range;
      m_box.add(p, m_p.back(), in_range);
    }
    if (m_points.size() < 4) return;
    find_facets();
    m_full = !m_facets.empty();
    if (m_full) find_edges();
  }

  /// Whether the closed convex polygon s meets the hull's interior. Each axis is decided by the
  /// filter first (exact/bounded.hpp), exactly only where it cannot.
  bool meets_interior(const Shape& s) const {
    if (!m_full || s.points.size() < 3) return false;
    if (s.box.apart(m_box)) return false;
    m_undecided.clear();
    const bool filter = m_in_range && s.in_range;
    // The facets: a polygon beyond one is outside; a vertex inside all is inside
    std::uint64_t inside = 0; // bit k: vertex k certainly strictly inside every facet so far
    if (filter && s.points.size() <= 64)
      inside = s.points.size() == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << s.points.size()) - 1;
    for (std::size_t f = 0; f < m_facets.size(); ++f) {
      if (!filter) {
        m_undecided.push_back({Axis::facet, f, 0});
        continue;
      }
      bool all_beyond = true, some_within = false;
      for (std::size_t k = 0; k < s.p.size(); ++k) {
        Bounded v = dot(m_facets[f].n, bounded(s.p[k]) - bounded(m_p[m_facets[f].i]));
        double e = error(v);
        all_beyond &= v.v >= e;
        if (v.v < -e) some_within = true;
        else if (k < 64) inside &= ~(std::uint64_t{1} << k);
      }
      if (all_beyond) return false;
      if (!some_within) m_undecided.push_back({Axis::facet, f, 0});
    }
    if (inside != 0) return true;
    // The polygon's plane
    if (!filter) m_undecided.push_back({Axis::own_plane, 0, 0});
    else {
      Spread h, b;
      b.add({0, 0});
      for (const Vec3d& x : m_p) h.add(plane_value(s.n, x, s.p[0]));
      int v = verdict(h, b);
      if (v > 0) return false;
      if (v == 0) m_undecided.push_back({Axis::own_plane, 0, 0});
    }
    // The edge pairs
    for (std::size_t i = 0; i < m_edges.size(); ++i)
      for (std::size_t k = 0; k < s.edges.size(); ++k) {
        if (cross_structurally_zero(m_edges[i].zeros, s.edge_zeros[k])) continue; // parallel: no axis
        if (!filter) {
          m_undecided.push_back({Axis::edge_pair, i, k});
          continue;
        }
        BoundedVector_3 d = cross(m_edges[i].d, bounded(s.e[k]));
        Spread h, b;
        for (const Vec3d& x : m_p) h.add(dot(d, bounded(x)));
        for (const Vec3d& x : s.p) b.add(dot(d, bounded(x)));
        int v = verdict(h, b);
        if (v > 0) return false;
        if (v == 0) m_undecided.push_back({Axis::edge_pair, i, k});
      }
    for (const Axis& x : m_undecided)
      if (separates_exactly(x, s)) return false;
    return true;
  }

private:
  /// The plane through hull points i, j, k, outward: every hull point h has
  /// s (p_j - p_i) x (p_k - p_i)·(h - p_i) <= 0, s = +1 or -1 (flip); the filter's normal is
  /// formed from the points' doubles, the exact one only where the filter cannot decide.
  struct Facet {
    std::size_t i = 0, j = 0, k = 0;
    bool flip = false;
    BoundedVector_3 n;
  };
  /// A hull edge p_j - p_i, its exact zero coordinates and the filter's vector from the doubles.
  struct Edge {
    std::size_t i = 0, j = 0;
    unsigned zeros = 0;
    BoundedVector_3 d;
  };
  struct Axis {
    enum Kind { facet, own_plane, edge_pair } kind;
    std::size_t i, k; ///< facet i; or hull edge i and the polygon's edge k
  };

  bool separates_exactly(const Axis& x, const Shape& s) const {
    switch (x.kind) {
    case Axis::facet: {
      const Facet& f = m_facets[x.i];
      const Point_3& o = m_points[f.i];
      Vector_3 normal = cross(m_points[f.j] - o, m_points[f.k] - o);
      if (f.flip) normal = -normal;
      return std::all_of(s.points.begin(), s.points.end(), [&](const Point_3& q) { return sgn(dot(normal, q - o)) >= 0; });
    }
    case Axis::own_plane: return separates(s.normal, m_points, s.points);
    case Axis::edge_pair: {
      const Edge& e = m_edges[x.i];
      return separates(cross(m_points[e.j] - m_points[e.i], s.edges[x.k]), m_points, s.points);
    }
    }
    return false;
  }

  /// Sign of det[b - a, c - a, d - a] over the hull's points: filtered, exact where it cannot tell.
  int side(std::size_t a, std::size_t b, std::size_t c, std::size_t d) const {
    if (m_in_range) {
      const BoundedVector_3 pa = bounded(m_p[a]);
      Bounded det = dot(cross(bounded(m_p[b]) - pa, bounded(m_p[c]) - pa), bounded(m_p[d]) - pa);
      int s = certain_sign(det);
      if (s != uncertain) return s;
    }
    return static_cast<int>(orientation(m_points[a], m_points[b], m_points[c], m_points[d]));
  }

  /// Facets: the planes through three hull points with every other point on one closed side and
  /// some strictly (none when the hull is flat), each plane once.
  void find_facets() {
    const std::size_t n = m_points.size();
    std::vector<std::vector<std::size_t>> seen; // each facet's points, increasing
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        for (std::size_t k = j + 1; k < n; ++k) {
          bool pos = false, neg = false;
          std::vector<std::size_t> on{i, j, k};
          for (std::size_t l = 0; l < n && !(pos && neg); ++l) {
            if (l == i || l == j || l == k) continue;
            int sd = side(i, j, k, l);
            pos |= sd > 0;
            neg |= sd < 0;
            if (sd == 0) on.push_back(l);
          }
          if ((pos && neg) || (!pos && !neg)) continue; // not a supporting plane, or i, j, k collinear
          std::sort(on.begin(), on.end());
          if (std::find(seen.begin(), seen.end(), on) != seen.end()) continue;
          seen.push_back(on);
          Facet f{i, j, k, pos, {}};
          const BoundedVector_3 o = bounded(m_p[i]);
          f.n = cross(bounded(m_p[j]) - o, bounded(m_p[k]) - o);
          if (pos) f.n = {-f.n.x, -f.n.y, -f.n.z};
          m_facets.push_back(f);
          m_facet_points.push_back(std::move(on));
        }
  }

  /// Edges: the sides of each facet's points' convex hull in its plane (a pair with every other
  /// point of the facet on one side of its line), each once; collinear points give extra pairs
  /// along one side, harmless.
  void find_edges() {
    std::vector<std::pair<std::size_t, std::size_t>> seen;
    for (std::size_t f = 0; f < m_facets.size(); ++f) {
      const std::vector<std::size_t>& on = m_facet_points[f];
      // a hull point off the facet, so that side(a, b, c, off) tells c's side of the line ab in the plane
      std::size_t off = 0;
      while (std::binary_search(on.begin(), on.end(), off)) ++off;
      for (std::size_t x = 0; x < on.size(); ++x)
        for (std::size_t y = x + 1; y < on.size(); ++y) {
          bool pos = false, neg = false;
          for (std::size_t z = 0; z < on.size() && !(pos && neg) && on.size() > 3; ++z) {
            if (z == x || z == y) continue;
            int sd = side(on[x], on[y], on[z], off);
            pos |= sd > 0;
            neg |= sd < 0;
          }
          if (pos && neg) continue;
          std::pair<std::size_t, std::size_t> key{on[x], on[y]};
          if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
          seen.push_back(key);
          const Point_3 &a = m_points[on[x]], &c = m_points[on[y]];
          Edge e{on[x], on[y], (a.x == c.x ? 1u : 0u) | (a.y == c.y ? 2u : 0u) | (a.z == c.z ? 4u : 0u),
                 bounded(m_p[on[y]]) - bounded(m_p[on[x]])};
          m_edges.push_back(e);
        }
    }
  }

  std::vector<Point_3> m_points;
  std::vector<Vec3d> m_p;
  Box m_box;
  bool m_in_range = true;
  std::vector<Facet> m_facets;
  std::vector<std::vector<std::size_t>> m_facet_points;
  std::vector<Edge> m_edges;
  bool m_full = false;
  mutable std::vector<Axis> m_undecided; ///< scratch of meets_interior
};

} // namespace

bool meets_hull_interior(std::span<const Point_3> a, std::span<const Point_3> b, std::span<const Point_3> blocker) {
  return Hull(a, b).meets_interior(Shape(blocker));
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
  std::vector<std::vector<Shape>> shapes; ///< per polygon: itself if convex, else its triangles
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
    std::vector<Shape> shapes;
    if (weakly_convex(flat)) shapes.emplace_back(pts);
    else {
      auto tris = internal::ear_clip(flat);
      if (!tris) throw std::logic_error("ShaftCuller: a scene polygon could not be triangulated");
      for (const auto& t : *tris) {
        std::array<Point_3, 3> tri{pts[static_cast<std::size_t>(t[0])], pts[static_cast<std::size_t>(t[1])],
                                   pts[static_cast<std::size_t>(t[2])]};
        shapes.emplace_back(tri);
      }
    }
    boxes.push_back(internal::Box3::around(pts));
    m_impl->points.push_back(std::move(pts));
    m_impl->shapes.push_back(std::move(shapes));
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
    for (const Shape& t : m_impl->shapes[static_cast<std::size_t>(c)])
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
