// Fuzz target: the exact predicates (penumbra/exact/predicates.hpp, polygon_2.hpp) on small
// integer and decimal coordinates, where degeneracies (collinear, coplanar, on the boundary) are
// common. Every answer is checked against an independent computation or a symmetry:
//   - orientation (2D and 3D): antisymmetric under a swap, invariant under cyclic (even)
//     permutations, equal to the sign of an independently expanded determinant, invariant under
//     integer translation and scaling by powers of two, negated by a mirror;
//   - collinear: agrees with the three coordinate-plane projections; forced collinear and coplanar
//     points give zero; locate_on_segment agrees with the parameter along the dominant coordinate;
//   - is_simple: agrees with a brute-force O(n^2) test of every pair of closed edges;
//   - bounded_side: agrees with a ray-crossing count on exact rationals, for the polygon, its
//     reverse and its rotations, and for its own vertices and edge midpoints (on the boundary);
//   - intersection_area: symmetric, at most either area, the polygon's own area with itself, and
//     positive when a vertex of one lies strictly inside the other;
//   - difference (a minus the union of one or two cutters, as the view module uses it): outer
//     loops counter-clockwise and holes clockwise; with one cutter its area is area(a) minus
//     intersection_area; with two it lies between the inclusion-exclusion bounds; positive when a
//     vertex of a lies strictly outside every cutter.
#include "fuzz_support.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"

#include <algorithm>
#include <vector>

using namespace penumbra;
using fuzz::Bytes;

namespace {

Sign negate(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }

// ---------------------------------------------------------------------------------------------
// Decoding coordinates

/// How coordinates are read: small lattices make degeneracies common; decimals and powers of ten
/// reach the 1e-6 and 1e6 scales of real scenes.
struct Coding {
  int kind = 0;  ///< 0: [-3, 3]; 1: [-8, 7]; 2: [-32, 31] / 10^(0..3); 3: [-8, 7] * 10^scale
  int scale = 0; ///< for kind 3: a power of ten in [-8, 7], the same for every coordinate
};

Rational power_of_ten(int e) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
  return e < 0 ? Rational(1, 1) / Rational(p) : Rational(p);
}

Rational coordinate(Bytes& in, const Coding& c) {
  std::uint8_t b = in.u8();
  switch (c.kind) {
  case 0:
    return Rational(b % 7 - 3);
  case 1:
    return Rational((b & 15) - 8);
  case 2:
    return Rational((b & 63) - 32) * power_of_ten(-(b >> 6));
  default:
    return Rational((b & 15) - 8) * power_of_ten(c.scale);
  }
}

Point_2 point2(Bytes& in, const Coding& c) {
  Rational x = coordinate(in, c);
  return {x, coordinate(in, c)};
}

Point_3 point3(Bytes& in, const Coding& c) {
  Rational x = coordinate(in, c), y = coordinate(in, c);
  return {x, y, coordinate(in, c)};
}

/// A small exact factor: k/4 for k in [-8, 7].
Rational quarter(Bytes& in) {
  Rational q((in.u8() & 15) - 8, 4);
  q.canonicalize();
  return q;
}

// ---------------------------------------------------------------------------------------------
// Independent references

Rational det3(const Rational (&m)[3][3]) {
  // Cofactor expansion along the first column (predicates.cpp uses a cross product, then a dot)
  return m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2]) - m[1][0] * (m[0][1] * m[2][2] - m[2][1] * m[0][2]) +
         m[2][0] * (m[0][1] * m[1][2] - m[1][1] * m[0][2]);
}

/// Sign of det[b-a, c-a, d-a] through the 4x4 determinant of the homogeneous rows (p, 1),
/// expanded along the column of ones: det4 = -M1 + M2 - M3 + M4 = -det[b-a, c-a, d-a].
Sign orientation_ref(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d) {
  const Point_3* rows[4] = {&a, &b, &c, &d};
  Rational det4 = 0;
  for (int skip = 0; skip < 4; ++skip) {
    Rational m[3][3];
    for (int r = 0, k = 0; r < 4; ++r) {
      if (r == skip) continue;
      m[k][0] = rows[r]->x;
      m[k][1] = rows[r]->y;
      m[k][2] = rows[r]->z;
      ++k;
    }
    Rational minor = det3(m);
    det4 += (skip % 2 == 0 ? -minor : minor); // sign (-1)^(row + 4), rows 1-based
  }
  return negate(sign_of(det4));
}

Sign orientation_ref(const Point_2& a, const Point_2& b, const Point_2& c) {
  return sign_of(a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
}

bool on_closed_segment(const Point_2& a, const Point_2& b, const Point_2& p) {
  return orientation_ref(a, b, p) == Sign::zero && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

bool closed_segments_meet(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& d) {
  Sign o1 = orientation_ref(a, b, c), o2 = orientation_ref(a, b, d);
  Sign o3 = orientation_ref(c, d, a), o4 = orientation_ref(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != Sign::zero && o2 != Sign::zero && o3 != Sign::zero && o4 != Sign::zero) return true;
  return on_closed_segment(a, b, c) || on_closed_segment(a, b, d) || on_closed_segment(c, d, a) ||
         on_closed_segment(c, d, b);
}

/// Simple: distinct vertices, non-consecutive edges disjoint, consecutive edges meeting only at
/// their shared vertex (they may continue straight on, but not fold back).
bool is_simple_ref(const std::vector<Point_2>& v) {
  std::size_t n = v.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (v[i] == v[j]) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point_2 &a = v[i], &b = v[(i + 1) % n], &c = v[j], &d = v[(j + 1) % n];
      bool next = j == i + 1, wrap = i == 0 && j == n - 1;
      if (next || wrap) {
        const Point_2& s = next ? b : a; // the shared vertex
        const Point_2& u = next ? a : b; // the far end of edge i
        const Point_2& w = next ? d : c; // the far end of edge j
        if (orientation_ref(s, u, w) == Sign::zero && (u.x - s.x) * (w.x - s.x) + (u.y - s.y) * (w.y - s.y) > 0)
          return false;
      } else if (closed_segments_meet(a, b, c, d)) {
        return false;
      }
    }
  return true;
}

/// Point in a simple polygon by counting crossings of the ray to +x (half-open in y).
BoundedSide bounded_side_ref(const std::vector<Point_2>& v, const Point_2& p) {
  std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
    if (on_closed_segment(v[i], v[(i + 1) % n], p)) return BoundedSide::on_boundary;
  bool inside = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Point_2 &a = v[i], &b = v[(i + 1) % n];
    if ((a.y > p.y) != (b.y > p.y)) {
      Rational x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x > p.x) inside = !inside;
    }
  }
  return inside ? BoundedSide::inside : BoundedSide::outside;
}

// ---------------------------------------------------------------------------------------------
// The checks

void check_orientation_2(const Point_2& a, const Point_2& b, const Point_2& c, const Point_2& t, int k) {
  Sign o = orientation(a, b, c);
  FUZZ_CHECK_EQ(o, orientation_ref(a, b, c));
  FUZZ_CHECK_EQ(orientation(b, c, a), o);
  FUZZ_CHECK_EQ(orientation(c, a, b), o);
  FUZZ_CHECK_EQ(orientation(b, a, c), negate(o));
  FUZZ_CHECK_EQ(orientation(a, c, b), negate(o));
  FUZZ_CHECK_EQ(orientation(a, a, c), Sign::zero);
  // Integer translation, scaling by 2^k, mirror
  Rational s = k >= 0 ? Rational(1 << k) : Rational(1, 1 << -k);
  auto move = [&](const Point_2& p) { return Point_2{s * p.x + t.x, s * p.y + t.y}; };
  auto mirror = [](const Point_2& p) { return Point_2{-p.x, p.y}; };
  FUZZ_CHECK_EQ(orientation(move(a), move(b), move(c)), o);
  FUZZ_CHECK_EQ(orientation(mirror(a), mirror(b), mirror(c)), negate(o));
}

void check_orientation_3(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d, const Point_3& t,
                         int k, Bytes& in) {
  Sign o = orientation(a, b, c, d);
  FUZZ_CHECK_EQ(o, orientation_ref(a, b, c, d));
  // Odd permutations negate, even ones keep the sign
  FUZZ_CHECK_EQ(orientation(b, a, c, d), negate(o));
  FUZZ_CHECK_EQ(orientation(a, b, d, c), negate(o));
  FUZZ_CHECK_EQ(orientation(a, c, b, d), negate(o));
  FUZZ_CHECK_EQ(orientation(d, b, c, a), negate(o));
  FUZZ_CHECK_EQ(orientation(b, c, a, d), o);
  FUZZ_CHECK_EQ(orientation(b, a, d, c), o);
  FUZZ_CHECK_EQ(orientation(c, d, a, b), o);
  FUZZ_CHECK_EQ(orientation(a, c, d, b), o);
  // The triangle's Newell normal is its cross product
  Point_3 tri[3] = {a, b, c};
  FUZZ_CHECK_EQ(sign_of(dot(newell_normal(tri), d - a)), o);
  // Integer translation, scaling by 2^k, mirror
  Rational s = k >= 0 ? Rational(1 << k) : Rational(1, 1 << -k);
  auto move = [&](const Point_3& p) { return Point_3{s * p.x + t.x, s * p.y + t.y, s * p.z + t.z}; };
  auto mirror = [](const Point_3& p) { return Point_3{p.x, p.y, -p.z}; };
  FUZZ_CHECK_EQ(orientation(move(a), move(b), move(c), move(d)), o);
  FUZZ_CHECK_EQ(orientation(mirror(a), mirror(b), mirror(c), mirror(d)), negate(o));

  // collinear agrees with the three coordinate-plane projections
  auto xy = [](const Point_3& p) { return Point_2{p.x, p.y}; };
  auto yz = [](const Point_3& p) { return Point_2{p.y, p.z}; };
  auto zx = [](const Point_3& p) { return Point_2{p.z, p.x}; };
  bool col = orientation_ref(xy(a), xy(b), xy(c)) == Sign::zero && orientation_ref(yz(a), yz(b), yz(c)) == Sign::zero &&
             orientation_ref(zx(a), zx(b), zx(c)) == Sign::zero;
  FUZZ_CHECK_EQ(collinear(a, b, c), col);
  if (col) FUZZ_CHECK_EQ(o, Sign::zero);

  // Forced degeneracies: a point on line ab, a point on plane abc
  Rational s1 = quarter(in), s2 = quarter(in);
  Point_3 on_line = a + s1 * (b - a);
  Point_3 on_plane = a + s1 * (b - a) + s2 * (c - a);
  FUZZ_CHECK(collinear(a, b, on_line));
  FUZZ_CHECK(collinear(on_line, a, b));
  FUZZ_CHECK_EQ(orientation(a, b, c, on_plane), Sign::zero);
  FUZZ_CHECK_EQ(orientation(on_plane, a, b, c), Sign::zero);
  if (!(a == b)) {
    // locate_on_segment against the parameter s1 (exact by construction) and against the
    // dominant coordinate
    OnSegment expect = sgn(s1) < 0    ? OnSegment::before
                       : sgn(s1) == 0 ? OnSegment::at_start
                       : s1 < 1       ? OnSegment::inside
                       : s1 == 1      ? OnSegment::at_end
                                      : OnSegment::after;
    FUZZ_CHECK_EQ(locate_on_segment(a, b, on_line), expect);
    if (col) {
      Vector_3 dv = b - a;
      int axis = dominant_axis(dv);
      const Rational& den = axis == 0 ? dv.x : (axis == 1 ? dv.y : dv.z);
      const Rational& num = axis == 0 ? c.x - a.x : (axis == 1 ? c.y - a.y : c.z - a.z);
      Rational u = num / den;
      OnSegment e2 = sgn(u) < 0    ? OnSegment::before
                     : sgn(u) == 0 ? OnSegment::at_start
                     : u < 1       ? OnSegment::inside
                     : u == 1      ? OnSegment::at_end
                                   : OnSegment::after;
      FUZZ_CHECK_EQ(locate_on_segment(a, b, c), e2);
    }
  }
}

void check_polygon(const std::vector<Point_2>& poly, const Point_2& p, const Point_2& t) {
  bool simple = is_simple(poly);
  FUZZ_CHECK_EQ(simple, is_simple_ref(poly));
  std::vector<Point_2> rev(poly.rbegin(), poly.rend());
  std::vector<Point_2> rot(poly.begin() + 1, poly.end());
  rot.push_back(poly.front());
  FUZZ_CHECK_EQ(is_simple(rev), simple);
  FUZZ_CHECK_EQ(is_simple(rot), simple);
  Rational area = signed_area_2x(poly);
  FUZZ_CHECK_EQ(signed_area_2x(rev), -area);
  FUZZ_CHECK_EQ(signed_area_2x(rot), area);
  if (!simple) return;
  FUZZ_CHECK(sgn(area) != 0);

  // Point in polygon: the ray-crossing reference, under reversal, rotation and translation
  BoundedSide side = bounded_side(poly, p);
  FUZZ_CHECK_EQ(side, bounded_side_ref(poly, p));
  FUZZ_CHECK_EQ(bounded_side(rev, p), side);
  FUZZ_CHECK_EQ(bounded_side(rot, p), side);
  std::vector<Point_2> moved;
  for (const Point_2& v : poly) moved.push_back({v.x + t.x, v.y + t.y});
  FUZZ_CHECK_EQ(bounded_side(moved, Point_2{p.x + t.x, p.y + t.y}), side);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point_2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    FUZZ_CHECK_EQ(bounded_side(poly, a), BoundedSide::on_boundary);
    FUZZ_CHECK_EQ(bounded_side(poly, Point_2{(a.x + b.x) / 2, (a.y + b.y) / 2}), BoundedSide::on_boundary);
  }
}

void check_intersection(const std::vector<Point_2>& a, const std::vector<Point_2>& b, const Point_2& p) {
  if (!is_simple_ref(a) || !is_simple_ref(b)) return;
  Rational ab = intersection_area(a, b);
  FUZZ_CHECK_EQ(ab, intersection_area(b, a));
  Rational area_a = abs(signed_area_2x(a)) / 2, area_b = abs(signed_area_2x(b)) / 2;
  FUZZ_CHECK(sgn(ab) >= 0);
  FUZZ_CHECK(ab <= area_a && ab <= area_b);
  FUZZ_CHECK_EQ(intersection_area(a, a), area_a);
  // A vertex of one strictly inside the other, or a common interior point, means overlap
  bool witness = bounded_side_ref(a, p) == BoundedSide::inside && bounded_side_ref(b, p) == BoundedSide::inside;
  for (const Point_2& v : b) witness = witness || bounded_side_ref(a, v) == BoundedSide::inside;
  for (const Point_2& v : a) witness = witness || bounded_side_ref(b, v) == BoundedSide::inside;
  if (witness) FUZZ_CHECK(sgn(ab) > 0);
}

std::vector<Point_2> polygon(Bytes& in, const Coding& c) {
  std::size_t n = 3 + in.u8() % 8;
  std::vector<Point_2> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(point2(in, c));
  return v;
}

} // namespace

Rational area_of(const std::vector<PolygonWithHoles_2>& pieces) {
  Rational total = 0;
  for (const PolygonWithHoles_2& piece : pieces) {
    Rational outer = signed_area_2x(piece.outer);
    FUZZ_CHECK_MSG(sgn(outer) > 0, "an outer boundary is not counter-clockwise");
    total += outer;
    for (const std::vector<Point_2>& hole : piece.holes) {
      Rational h = signed_area_2x(hole);
      FUZZ_CHECK_MSG(sgn(h) < 0, "a hole is not clockwise");
      total += h;
    }
  }
  return total / 2;
}

void check_difference(const std::vector<Point_2>& a, const std::vector<std::vector<Point_2>>& cutters) {
  if (!is_simple_ref(a)) return;
  for (const auto& c : cutters)
    if (!is_simple_ref(c)) return;
  Rational area_a = abs(signed_area_2x(a)) / 2;
  Rational left = area_of(difference(a, cutters));
  FUZZ_CHECK(sgn(left) >= 0 && left <= area_a);
  std::vector<Rational> cut;
  for (const auto& c : cutters) cut.push_back(intersection_area(a, c));
  if (cutters.empty()) FUZZ_CHECK_EQ(left, area_a);
  if (cutters.size() == 1) FUZZ_CHECK_EQ(left, area_a - cut[0]);
  if (cutters.size() == 2) {
    FUZZ_CHECK(left <= area_a - std::max(cut[0], cut[1]));
    FUZZ_CHECK(left >= area_a - cut[0] - cut[1]);
  }
  bool witness = false;
  for (const Point_2& v : a)
    witness = witness || std::all_of(cutters.begin(), cutters.end(), [&](const std::vector<Point_2>& c) {
                return bounded_side_ref(c, v) == BoundedSide::outside;
              });
  if (witness) FUZZ_CHECK(sgn(left) > 0);
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  std::uint8_t mode = in.u8();
  Coding c{mode & 3, ((mode >> 2) & 15) - 8};
  int k = static_cast<int>(mode >> 6) * 2 - 3; // scale 2^k, k in {-3, -1, 1, 3}

  // Orientation in 3D and 2D
  Point_3 a = point3(in, c), b = point3(in, c), p3 = point3(in, c), d = point3(in, c);
  Point_3 t3{in.i8(), in.i8(), in.i8()};
  check_orientation_3(a, b, p3, d, t3, k, in);
  check_orientation_2({a.x, a.y}, {b.x, b.y}, {p3.x, p3.y}, {t3.x, t3.y}, k);

  // Polygons: simplicity, point location, intersection area
  if (in.empty()) return 0;
  std::vector<Point_2> pa = polygon(in, c);
  Point_2 p = point2(in, c);
  check_polygon(pa, p, {t3.x, t3.y});
  if (in.empty()) return 0;
  std::vector<Point_2> pb = polygon(in, c);
  check_intersection(pa, pb, p);
  if (in.empty()) {
    check_difference(pa, {pb});
    return 0;
  }
  check_difference(pa, {pb, polygon(in, c)});
  return 0;
}
