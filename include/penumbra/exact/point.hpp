#pragma once
// Exact points and vectors in 3D and 2D over Rational. Light on purpose: the CGAL kernel is kept
// out of headers and used inside a few .cpp files (see polygon_2.hpp).

#include "penumbra/exact/rational.hpp"

#include <array>
#include <compare>
#include <ostream>
#include <string>

namespace penumbra {

struct Vector_3 {
  Rational x, y, z;
  friend bool operator==(const Vector_3&, const Vector_3&) = default;
  bool is_zero() const { return sgn(x) == 0 && sgn(y) == 0 && sgn(z) == 0; }
};

struct Point_3 {
  Rational x, y, z;
  friend bool operator==(const Point_3&, const Point_3&) = default;
};

struct Point_2 {
  Rational x, y;
  friend bool operator==(const Point_2&, const Point_2&) = default;
};

inline Vector_3 operator-(const Point_3& a, const Point_3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Point_3 operator+(const Point_3& p, const Vector_3& v) { return {p.x + v.x, p.y + v.y, p.z + v.z}; }
inline Vector_3 operator+(const Vector_3& a, const Vector_3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vector_3 operator-(const Vector_3& a, const Vector_3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vector_3 operator*(const Rational& s, const Vector_3& v) { return {s * v.x, s * v.y, s * v.z}; }
inline Vector_3 operator-(const Vector_3& v) { return {-v.x, -v.y, -v.z}; }

inline Rational dot(const Vector_3& a, const Vector_3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vector_3 cross(const Vector_3& a, const Vector_3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Lexicographic order on exact coordinates: the deterministic key for sorting geometry.
std::strong_ordering compare_xyz(const Point_3& a, const Point_3& b);
std::strong_ordering compare_xy(const Point_2& a, const Point_2& b);

struct LessXYZ {
  bool operator()(const Point_3& a, const Point_3& b) const { return compare_xyz(a, b) < 0; }
};

/// The coordinate axis (0 = x, 1 = y, 2 = z) along which |n| has its largest component; ties go to
/// the lower axis. Dropping it projects a plane with normal n onto a coordinate plane one-to-one.
/// Precondition: n is not zero.
int dominant_axis(const Vector_3& n);

/// Projection of p that drops coordinate `axis`, with the two kept axes ordered so that a polygon
/// counter-clockwise about n stays counter-clockwise in 2D when n's dominant component is positive.
Point_2 project(const Point_3& p, int axis, bool flip);

/// "(x, y, z)" with each coordinate exactly, as to_string(Rational) writes it.
std::string to_string(const Point_3& p);

std::ostream& operator<<(std::ostream& os, const Point_3& p);
std::ostream& operator<<(std::ostream& os, const Point_2& p);

} // namespace penumbra
