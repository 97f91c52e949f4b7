#include "penumbra/exact/plucker.hpp"

#include <stdexcept>

namespace penumbra {

PluckerLine PluckerLine::through(const Point_3& p, const Point_3& q) {
  if (p == q) throw std::invalid_argument("PluckerLine::through: the two points coincide at " + to_string(p));
  Vector_3 d = q - p;
  Vector_3 m = cross(p - Point_3{0, 0, 0}, d);
  return {d, m};
}

bool same_line(const PluckerLine& a, const PluckerLine& b) {
  // Proportional 6-vectors: every 2x2 minor of the pair (a, b) is zero
  const Rational* x[6] = {&a.d.x, &a.d.y, &a.d.z, &a.m.x, &a.m.y, &a.m.z};
  const Rational* y[6] = {&b.d.x, &b.d.y, &b.d.z, &b.m.x, &b.m.y, &b.m.z};
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if (*x[i] * *y[j] != *x[j] * *y[i]) return false;
  return true;
}

Sign side(const PluckerLine& a, const PluckerLine& b) {
  Rational s = dot(a.d, b.m) + dot(b.d, a.m);
  return sign_of(s);
}

Vector_3 moment_about(const PluckerLine& l, const Point_3& p) { return l.m - cross(p - Point_3{0, 0, 0}, l.d); }

bool contains(const PluckerLine& l, const Point_3& p) { return moment_about(l, p).is_zero(); }

Point_3 closest_point_to_origin(const PluckerLine& l) {
  Rational dd = dot(l.d, l.d);
  Vector_3 c = cross(l.d, l.m);
  return {c.x / dd, c.y / dd, c.z / dd};
}

SegmentStab classify_segment(const PluckerLine& l, const Point_3& a, const Point_3& b) {
  if (a == b) throw std::invalid_argument("classify_segment: degenerate segment at " + to_string(a));
  // Endpoints on the line
  Vector_3 sa = moment_about(l, a), sb = moment_about(l, b);
  bool on_a = sa.is_zero(), on_b = sb.is_zero();
  if (on_a && on_b) return SegmentStab::along;
  if (on_a) return SegmentStab::at_source;
  if (on_b) return SegmentStab::at_target;
  // Skew lines never meet
  if (side(l, PluckerLine::through(a, b)) != Sign::zero) return SegmentStab::miss;
  // Coplanar: both moments are normals of the common plane; opposite signs put a and b on opposite
  // sides of l (parallel lines give equal signs)
  return sgn(dot(sa, sb)) < 0 ? SegmentStab::interior : SegmentStab::miss;
}

std::optional<Point_3> meeting_point(const PluckerLine& l, const PluckerLine& g) {
  if (side(l, g) != Sign::zero) return std::nullopt;
  Vector_3 w = cross(l.d, g.d);
  if (w.is_zero()) return std::nullopt;
  // Solve p + s d_l on g: (p - p_g) × d_g + s (d_l × d_g) = 0, with (p - p_g) × d_g = p × d_g - m_g
  Point_3 p = closest_point_to_origin(l);
  Vector_3 r = cross(p - Point_3{0, 0, 0}, g.d) - g.m;
  Rational s = -dot(r, w) / dot(w, w);
  return p + s * l.d;
}

PointLinesResult line_through_point_and_two_lines(const Point_3& p, const PluckerLine& l1, const PluckerLine& l2) {
  PointLinesResult result;
  // Normals of the planes (p, l1) and (p, l2)
  Vector_3 n1 = moment_about(l1, p), n2 = moment_about(l2, p);
  if (n1.is_zero() || n2.is_zero()) {
    result.kind = PointLinesResult::Kind::point_on_line;
    return result;
  }
  Vector_3 d = cross(n1, n2);
  if (d.is_zero()) {
    result.kind = PointLinesResult::Kind::coplanar;
    return result;
  }
  // The planes' common line, and where it meets l1 and l2 (it is coplanar with each)
  PluckerLine line{d, cross(p - Point_3{0, 0, 0}, d)};
  result.line = line;
  result.on_first = meeting_point(line, l1);
  result.on_second = meeting_point(line, l2);
  result.kind = result.on_first && result.on_second ? PointLinesResult::Kind::one : PointLinesResult::Kind::at_infinity;
  return result;
}

std::ostream& operator<<(std::ostream& os, const PluckerLine& l) {
  return os << "PluckerLine{d = (" << to_string(l.d.x) << ", " << to_string(l.d.y) << ", " << to_string(l.d.z)
            << "), m = (" << to_string(l.m.x) << ", " << to_string(l.m.y) << ", " << to_string(l.m.z) << ")}";
}

} // namespace penumbra
