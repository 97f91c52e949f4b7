#include "penumbra/scene/contacts.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"

#include <CGAL/Bbox_3.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

namespace penumbra {

const char* to_string(ContactKind k) {
  switch (k) {
  case ContactKind::point: return "point";
  case ContactKind::segment: return "segment";
  case ContactKind::overlap: return "overlap";
  case ContactKind::crossing: return "crossing";
  }
  return "?";
}

namespace {

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;

/// A double interval that certainly contains q.
std::pair<double, double> enclose(const Rational& q) {
  double d = to_real(q);
  return {std::nextafter(d, -std::numeric_limits<double>::infinity()),
          std::nextafter(d, std::numeric_limits<double>::infinity())};
}

CGAL::Bbox_3 bbox_of(const std::vector<Point_3>& pts) {
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (const Point_3& p : pts) {
    const Rational* c[3] = {&p.x, &p.y, &p.z};
    for (int k = 0; k < 3; ++k) {
      auto [l, h] = enclose(*c[k]);
      lo[k] = std::min(lo[k], l);
      hi[k] = std::max(hi[k], h);
    }
  }
  return CGAL::Bbox_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
}

/// A polygon prepared for exact 2D queries in its own plane.
struct Flat {
  std::vector<Point_3> pts;
  Vector_3 n;
  int axis = 0;
  std::vector<Point_2> poly;
};

Flat flatten(const Scene& scene, const Polygon& p) {
  Flat f;
  f.pts = scene.points_of(p);
  f.n = p.normal;
  f.axis = dominant_axis(f.n);
  for (const Point_3& q : f.pts) f.poly.push_back(project(q, f.axis, false));
  return f;
}

BoundedSide side_in(const Flat& f, const Point_3& x) { return bounded_side(f.poly, project(x, f.axis, false)); }

bool contains(BoundedSide s) { return s != BoundedSide::outside; }

/// Segment-segment contact of two coplanar edges in 2D: none, a point, or a positive-length overlap.
enum class EdgeMeet { none, point, segment };

EdgeMeet meet(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& d) {
  Sign o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  Sign o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 == Sign::zero && o2 == Sign::zero) {
    // Collinear: compare the parameter intervals along the dominant coordinate of a->b
    bool use_x = abs(b.x - a.x) >= abs(b.y - a.y);
    auto key = [&](const Point_2& p) -> Rational { return use_x ? p.x : p.y; };
    Rational lo1 = std::min(key(a), key(b)), hi1 = std::max(key(a), key(b));
    Rational lo2 = std::min(key(c), key(d)), hi2 = std::max(key(c), key(d));
    Rational lo = std::max(lo1, lo2), hi = std::min(hi1, hi2);
    if (lo < hi) return EdgeMeet::segment;
    if (lo == hi) return EdgeMeet::point;
    return EdgeMeet::none;
  }
  auto opposite_or_zero = [](Sign s, Sign t) { return static_cast<int>(s) * static_cast<int>(t) <= 0; };
  if (opposite_or_zero(o1, o2) && opposite_or_zero(o3, o4)) return EdgeMeet::point;
  return EdgeMeet::none;
}

/// The common segment of two collinear overlapping edges ab and cd (2D, with their 3D points):
/// the middle two of the four ends along the line.
std::vector<Point_3> overlap(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& d, const Point_3& a3,
                             const Point_3& b3, const Point_3& c3, const Point_3& d3) {
  bool use_x = abs(b.x - a.x) >= abs(b.y - a.y);
  std::array<std::pair<Rational, const Point_3*>, 4> ends{
      {{use_x ? a.x : a.y, &a3}, {use_x ? b.x : b.y, &b3}, {use_x ? c.x : c.y, &c3}, {use_x ? d.x : d.y, &d3}}};
  std::sort(ends.begin(), ends.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  return {*ends[1].second, *ends[2].second};
}

std::optional<Contact> coplanar_contact(const Flat& fa, const Flat& fb, int a, int b) {
  // Project both along a's dominant axis: one plane, so one projection serves both
  std::vector<Point_2> pb;
  for (const Point_3& q : fb.pts) pb.push_back(project(q, fa.axis, false));
  Contact c;
  c.a = a;
  c.b = b;
  c.coplanar = true;
  c.same_facing = sgn(dot(fa.n, fb.n)) > 0;
  Rational area2d = intersection_area(fa.poly, pb);
  if (sgn(area2d) > 0) {
    // 3D area = projected area * |n| / |n_axis|
    const Rational& na = fa.axis == 0 ? fa.n.x : (fa.axis == 1 ? fa.n.y : fa.n.z);
    c.kind = ContactKind::overlap;
    c.overlap_area = to_real(area2d) * std::sqrt(to_real(dot(fa.n, fa.n))) / std::abs(to_real(na));
    return c;
  }
  EdgeMeet best = EdgeMeet::none;
  std::size_t na = fa.poly.size(), nb = pb.size();
  for (std::size_t i = 0; i < na && best != EdgeMeet::segment; ++i)
    for (std::size_t j = 0; j < nb && best != EdgeMeet::segment; ++j) {
      EdgeMeet m = meet(fa.poly[i], fa.poly[(i + 1) % na], pb[j], pb[(j + 1) % nb]);
      if (m == EdgeMeet::segment) {
        best = m;
        c.locus = overlap(fa.poly[i], fa.poly[(i + 1) % na], pb[j], pb[(j + 1) % nb], fa.pts[i], fa.pts[(i + 1) % na],
                          fb.pts[j], fb.pts[(j + 1) % nb]);
      } else if (m == EdgeMeet::point && best == EdgeMeet::none) {
        best = m;
      }
    }
  if (best == EdgeMeet::none) return std::nullopt;
  c.kind = best == EdgeMeet::segment ? ContactKind::segment : ContactKind::point;
  return c;
}

std::optional<Contact> transversal_contact(const Flat& fa, const Flat& fb, int a, int b) {
  // Line L = plane(a) ∩ plane(b): direction d, point p0
  Vector_3 d = cross(fa.n, fb.n);
  Rational dd = dot(d, d);
  Rational ha = dot(fa.n, fa.pts[0] - Point_3{0, 0, 0});
  Rational hb = dot(fb.n, fb.pts[0] - Point_3{0, 0, 0});
  Vector_3 v = ha * cross(fb.n, d) + hb * cross(d, fa.n);
  Point_3 p0{v.x / dd, v.y / dd, v.z / dd};
  auto param = [&](const Point_3& x) -> Rational { return dot(x - p0, d) / dd; };
  auto at = [&](const Rational& t) { return p0 + t * d; };

  // Parameters where L meets either boundary
  std::vector<Rational> ts;
  auto collect = [&](const Flat& f, const Flat& other) {
    Rational h = dot(other.n, other.pts[0] - Point_3{0, 0, 0});
    std::size_t n = f.pts.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point_3 &u = f.pts[i], &w = f.pts[(i + 1) % n];
      Rational fu = dot(other.n, u - Point_3{0, 0, 0}) - h;
      Rational fw = dot(other.n, w - Point_3{0, 0, 0}) - h;
      if (sgn(fu) == 0) ts.push_back(param(u));
      if (sgn(fu) * sgn(fw) < 0) ts.push_back(param(u + (fu / (fu - fw)) * (w - u)));
    }
  };
  collect(fa, fb);
  collect(fb, fa);
  if (ts.empty()) return std::nullopt;
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());

  // Sample each parameter and each gap between consecutive ones
  Contact c;
  c.a = a;
  c.b = b;
  bool any = false, segment = false, crossing = false;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    Point_3 x = at(ts[i]);
    if (contains(side_in(fa, x)) && contains(side_in(fb, x))) {
      if (!any) c.locus = {x};
      any = true;
    }
    if (i + 1 < ts.size()) {
      Point_3 m = at((ts[i] + ts[i + 1]) / 2);
      BoundedSide sa = side_in(fa, m), sb = side_in(fb, m);
      if (contains(sa) && contains(sb)) {
        if (!segment) c.locus = {x, at(ts[i + 1])};
        segment = true;
        if (sa == BoundedSide::inside && sb == BoundedSide::inside) crossing = true;
      }
    }
  }
  if (!any) return std::nullopt;
  c.kind = crossing ? ContactKind::crossing : (segment ? ContactKind::segment : ContactKind::point);
  return c;
}

/// Sign pattern of a polygon's vertices relative to another's plane.
struct Sides {
  bool pos = false, neg = false;
};

Sides sides(const Flat& f, const Flat& plane) {
  Sides s;
  for (const Point_3& q : f.pts) {
    int k = sgn(dot(plane.n, q - plane.pts[0]));
    s.pos |= k > 0;
    s.neg |= k < 0;
  }
  return s;
}

} // namespace

std::vector<Contact> find_contacts(const Scene& scene) {
  const std::size_t n = scene.polygons.size();
  std::vector<Flat> flats;
  std::vector<Box> boxes;
  flats.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    flats.push_back(flatten(scene, scene.polygons[i]));
    boxes.emplace_back(bbox_of(flats.back().pts), static_cast<int>(i));
  }

  // Candidate pairs: closed bounding boxes that meet
  std::vector<std::pair<int, int>> candidates;
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& x, const Box& y) {
        candidates.emplace_back(std::min(x.info(), y.info()), std::max(x.info(), y.info()));
      },
      std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  std::vector<Contact> out;
  for (auto [a, b] : candidates) {
    const Polygon &pa = scene.polygons[static_cast<std::size_t>(a)], &pb = scene.polygons[static_cast<std::size_t>(b)];
    // Mesh neighbours of one object are not contacts
    if (pa.object == pb.object) {
      std::set<int> va(pa.vertices.begin(), pa.vertices.end());
      if (std::any_of(pb.vertices.begin(), pb.vertices.end(), [&](int v) { return va.count(v) > 0; })) continue;
    }
    const Flat &fa = flats[static_cast<std::size_t>(a)], &fb = flats[static_cast<std::size_t>(b)];
    Sides sb = sides(fb, fa), sa = sides(fa, fb);
    if (!sb.pos && !sb.neg) {
      if (auto c = coplanar_contact(fa, fb, a, b)) out.push_back(*c);
      continue;
    }
    // Each must reach the other's plane, or they cannot meet
    auto touches = [](const Flat& f, const Flat& plane) {
      for (const Point_3& q : f.pts)
        if (sgn(dot(plane.n, q - plane.pts[0])) == 0) return true;
      return false;
    };
    bool b_meets_plane_a = (sb.pos && sb.neg) || touches(fb, fa);
    bool a_meets_plane_b = (sa.pos && sa.neg) || touches(fa, fb);
    if (!b_meets_plane_a || !a_meets_plane_b) continue;
    if (auto c = transversal_contact(fa, fb, a, b)) out.push_back(*c);
  }
  return out;
}

} // namespace penumbra
