// The floating-point view (include/penumbra/view/double_view.hpp): ExactViewer's construction with
// every number rounded to double; the union of the blockers' projections is subtracted as convex
// pieces, by half-plane clips only.
#include "penumbra/view/double_view.hpp"

#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/view/internal/box_tree.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace penumbra {

namespace {

using Vec = DoubleRegion::Vec;
using P2 = std::array<double, 2>;
using Piece = std::vector<P2>; ///< a convex polygon, counter-clockwise

Vec to_d(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
Vec to_d(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec scale(double t, const Vec& a) { return {t * a[0], t * a[1], t * a[2]}; }
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec unit(const Vec& a) { return scale(1 / std::sqrt(dot(a, a)), a); }

/// A closed half-space m·(X - o) >= 0, in double.
struct Plane {
  Vec m, o;
  double value(const Vec& x) const { return dot(m, sub(x, o)); }
};

/// Sutherland-Hodgman clip of a convex polygon by a half-space, in double.
std::vector<Vec> clip(const std::vector<Vec>& poly, const Plane& h) {
  std::vector<Vec> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec &a = poly[i], &b = poly[(i + 1) % poly.size()];
    double fa = h.value(a), fb = h.value(b);
    if (fa >= 0) out.push_back(a);
    if ((fa > 0 && fb < 0) || (fa < 0 && fb > 0)) out.push_back(add(a, scale(fa / (fa - fb), sub(b, a))));
  }
  return out;
}

/// The source element's plane with an orthonormal frame (e1 × e2 along the normal), and the
/// pyramid from the viewpoint through it.
struct Pyramid {
  Vec p, origin, n, e1, e2;
  double h = 0; ///< n·(p - origin): > 0 in front
  std::vector<Plane> planes;

  Pyramid(const std::vector<Vec>& s3, const Vec& normal, const Vec& viewpoint)
      : p(viewpoint), origin(s3[0]), n(normal), h(dot(normal, sub(viewpoint, s3[0]))) {
    e1 = unit(sub(s3[1], s3[0]));
    e2 = cross(unit(n), e1);
    Vec centre{0, 0, 0};
    for (const Vec& v : s3) centre = add(centre, sub(v, p));
    for (std::size_t i = 0; i < s3.size(); ++i) {
      Vec m = cross(sub(s3[i], p), sub(s3[(i + 1) % s3.size()], p));
      if (dot(m, centre) < 0) m = scale(-1, m);
      planes.push_back({m, p});
    }
    planes.push_back({n, origin});
  }
  P2 flat(const Vec& x) const { return {dot(sub(x, origin), e1), dot(sub(x, origin), e2)}; }
  Vec lift(const P2& q) const { return add(origin, add(scale(q[0], e1), scale(q[1], e2))); }
  /// X' = p + (X - p) h / (h - δ(X)), δ(X) = n·(X - origin)
  P2 project(const Vec& x) const { return flat(add(p, scale(h / (h - planes.back().value(x)), sub(x, p)))); }
};

double cross2(const P2& a, const P2& b, const P2& q) { return (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]); }

double area(const Piece& piece) {
  double twice = 0;
  for (std::size_t i = 0; i < piece.size(); ++i) {
    const P2 &a = piece[i], &b = piece[(i + 1) % piece.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return twice / 2;
}

/// The part of a convex piece on the left of the line a -> b (keep_left) or on its right.
Piece clip_2d(const Piece& piece, const P2& a, const P2& b, bool keep_left) {
  Piece out;
  for (std::size_t i = 0; i < piece.size(); ++i) {
    const P2 &u = piece[i], &w = piece[(i + 1) % piece.size()];
    double fu = cross2(a, b, u), fw = cross2(a, b, w);
    if (!keep_left) {
      fu = -fu;
      fw = -fw;
    }
    if (fu >= 0) out.push_back(u);
    if ((fu > 0 && fw < 0) || (fu < 0 && fw > 0)) {
      double t = fu / (fu - fw);
      out.push_back({u[0] + t * (w[0] - u[0]), u[1] + t * (w[1] - u[1])});
    }
  }
  return out;
}

/// P \ C for convex P and C (both counter-clockwise) as convex pieces: for each edge of C, the
/// part of what is left that lies beyond it, then what lies inside it goes on to the next edge
/// (what remains at the end is P ∩ C). Pieces of area at most `sliver` are dropped.
void subtract(const Piece& p, const Piece& c, double sliver, std::vector<Piece>& out) {
  Piece rest = p;
  for (std::size_t i = 0; i < c.size() && rest.size() >= 3; ++i) {
    const P2 &a = c[i], &b = c[(i + 1) % c.size()];
    Piece beyond = clip_2d(rest, a, b, false);
    if (beyond.size() >= 3 && area(beyond) > sliver) out.push_back(std::move(beyond));
    rest = clip_2d(rest, a, b, true);
  }
}

/// The polygon without the points within 10^-12 of its size of the point before (clipping at a
/// corner repeats it, up to rounding): an edge that short has no direction to split by.
Piece without_short_edges(Piece q) {
  double size = 0;
  for (const P2& x : q) size = std::max({size, std::abs(x[0] - q[0][0]), std::abs(x[1] - q[0][1])});
  const double tiny = 1e-12 * size;
  Piece out;
  for (const P2& x : q)
    if (out.empty() || std::max(std::abs(x[0] - out.back()[0]), std::abs(x[1] - out.back()[1])) > tiny) out.push_back(x);
  while (out.size() > 1 && std::max(std::abs(out.front()[0] - out.back()[0]), std::abs(out.front()[1] - out.back()[1])) <= tiny)
    out.pop_back();
  return out;
}

/// Whether two point sets' bounding boxes are disjoint.
bool boxes_apart(const Piece& a, const Piece& b) {
  for (int k = 0; k < 2; ++k) {
    double alo = a[0][k], ahi = a[0][k], blo = b[0][k], bhi = b[0][k];
    for (const P2& q : a) alo = std::min(alo, q[k]), ahi = std::max(ahi, q[k]);
    for (const P2& q : b) blo = std::min(blo, q[k]), bhi = std::max(bhi, q[k]);
    if (ahi < blo || bhi < alo) return true;
  }
  return false;
}

} // namespace

struct DoubleViewer::Impl {
  const Scene* scene = nullptr;
  std::vector<std::vector<Vec>> points;
  std::vector<Vec> normals;
  std::vector<std::vector<std::array<int, 3>>> triangles;
  internal::BoxTree tree;
};

DoubleViewer::DoubleViewer(const Scene& scene) : m_impl(std::make_unique<Impl>()) {
  m_impl->scene = &scene;
  std::vector<internal::Box3> boxes;
  for (const Polygon& poly : scene.polygons) {
    std::vector<Point_3> pts = scene.points_of(poly);
    std::optional<std::vector<std::array<int, 3>>> tris = internal::triangulate_planar(pts, poly.normal);
    if (!tris) throw std::logic_error("DoubleViewer: a scene polygon could not be triangulated (not simple)");
    m_impl->triangles.push_back(std::move(*tris));
    std::vector<Vec> d;
    for (const Point_3& q : pts) d.push_back(to_d(q));
    m_impl->points.push_back(std::move(d));
    m_impl->normals.push_back(to_d(poly.normal));
    boxes.push_back(internal::Box3::around(pts));
  }
  m_impl->tree = internal::BoxTree(std::move(boxes));
}

DoubleViewer::~DoubleViewer() = default;
DoubleViewer::DoubleViewer(DoubleViewer&&) noexcept = default;
DoubleViewer& DoubleViewer::operator=(DoubleViewer&&) noexcept = default;

DoubleRegion DoubleViewer::view(const Element& source, const Point_3& p, std::optional<std::span<const int>> blockers) const {
  if (source.polygon < 0 || static_cast<std::size_t>(source.polygon) >= m_impl->normals.size())
    throw std::out_of_range("DoubleViewer: no polygon " + std::to_string(source.polygon));
  if (source.points.size() < 3) throw std::invalid_argument("DoubleViewer: a source element needs 3 points");
  DoubleRegion out;
  out.viewpoint = to_d(p);
  std::vector<Vec> s3;
  for (const Point_3& q : source.points) s3.push_back(to_d(q));
  Pyramid pyr(s3, m_impl->normals[static_cast<std::size_t>(source.polygon)], out.viewpoint);
  if (!(pyr.h > 0)) return out;

  std::vector<int> candidates;
  if (blockers) {
    candidates.assign(blockers->begin(), blockers->end());
  } else {
    std::vector<Point_3> box_points = source.points;
    box_points.push_back(p);
    candidates = m_impl->tree.query(internal::Box3::around(box_points));
  }
  Piece s2;
  for (const Vec& v : s3) s2.push_back(pyr.flat(v));
  if (area(s2) < 0) std::reverse(s2.begin(), s2.end());
  const double sliver = 1e-12 * area(s2); // what rounding leaves of a blocker touching a pyramid's side
  std::vector<Piece> region{s2};
  for (int b : candidates) {
    if (b == source.polygon || region.empty()) continue;
    const std::vector<Vec>& bp = m_impl->points[static_cast<std::size_t>(b)];
    if (dot(m_impl->normals[static_cast<std::size_t>(b)], sub(out.viewpoint, bp[0])) == 0) continue; // edge-on
    if (std::none_of(bp.begin(), bp.end(), [&](const Vec& v) { return pyr.planes.back().value(v) > 0; })) continue;
    bool cut = false;
    for (const std::array<int, 3>& t : m_impl->triangles[static_cast<std::size_t>(b)]) {
      std::vector<Vec> piece{bp[static_cast<std::size_t>(t[0])], bp[static_cast<std::size_t>(t[1])], bp[static_cast<std::size_t>(t[2])]};
      for (const Plane& plane : pyr.planes) {
        piece = clip(piece, plane);
        if (piece.size() < 3) break;
      }
      if (piece.size() < 3) continue;
      Piece cutter;
      for (const Vec& x : piece) {
        // Rounding kept a point in the apex's plane, where the projection has no image
        if (!(pyr.h - pyr.planes.back().value(x) > 0)) {
          out.failed = true;
          out.loops.clear();
          return out;
        }
        cutter.push_back(pyr.project(x));
      }
      cutter = without_short_edges(std::move(cutter));
      if (cutter.size() < 3) continue;
      if (area(cutter) < 0) std::reverse(cutter.begin(), cutter.end());
      if (!(area(cutter) > sliver)) continue;
      std::vector<Piece> rest;
      for (const Piece& r : region) {
        if (boxes_apart(r, cutter)) rest.push_back(r);
        else subtract(r, cutter, sliver, rest);
      }
      region = std::move(rest);
      cut = true;
    }
    out.blockers += cut;
  }
  out.unoccluded = out.blockers == 0;
  for (const Piece& piece : region) {
    std::vector<Vec> loop;
    for (const P2& q : piece) loop.push_back(pyr.lift(q));
    out.loops.push_back(std::move(loop));
  }
  return out;
}

} // namespace penumbra
