#pragma once
// Geometry written once for rational lines (VV, VEE, face nodes) and for lines with one square
// root (E4 nodes): the number type N is Rational or QuadraticNumber, Exact3<N> names its point and
// vector types and lifts rational scene data into them. N = double is the inexact mode
// (`--predicates inexact`): the same code deciding every sign in double from rounded coordinates.

#include "penumbra/exact/point.hpp"
#include "penumbra/exact/quadratic_number.hpp"

namespace penumbra::internal {

inline int sign_int(const Rational& x) { return sgn(x); }
inline int sign_int(const QuadraticNumber& x) { return static_cast<int>(sign_of(x)); }

template <class N>
struct Exact3;

template <>
struct Exact3<Rational> {
  using Point = Point_3;
  using Vector = Vector_3;
  static const Point_3& lift_point(const Point_3& p) { return p; }
  static const Vector_3& lift_vector(const Vector_3& v) { return v; }
  static const Rational& lift_scalar(const Rational& x) { return x; }
  static const Rational& coord(const Point_3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
  static const Rational& coord(const Vector_3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
};

template <>
struct Exact3<QuadraticNumber> {
  using Point = QuadraticPoint_3;
  using Vector = QuadraticVector_3;
  static QuadraticPoint_3 lift_point(const Point_3& p) { return lift(p); }
  static QuadraticVector_3 lift_vector(const Vector_3& v) { return lift(v); }
  static QuadraticNumber lift_scalar(const Rational& x) { return QuadraticNumber(x); }
  static const QuadraticNumber& coord(const QuadraticPoint_3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
  static const QuadraticNumber& coord(const QuadraticVector_3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
};

/// A point or vector in double (inexact mode only).
struct Double3 {
  double x = 0, y = 0, z = 0;
  bool is_zero() const { return x == 0 && y == 0 && z == 0; }
};
inline Double3 operator+(const Double3& a, const Double3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Double3 operator-(const Double3& a, const Double3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Double3 operator*(double k, const Double3& a) { return {k * a.x, k * a.y, k * a.z}; }
inline double dot(const Double3& a, const Double3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Double3 cross(const Double3& a, const Double3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline int sign_int(double x) { return (x > 0) - (x < 0); }
inline Double3 to_double3(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
inline Double3 to_double3(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }
inline Double3 to_double3(const QuadraticPoint_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
inline Double3 to_double3(const QuadraticVector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }

template <>
struct Exact3<double> {
  using Point = Double3;
  using Vector = Double3;
  static Double3 lift_point(const Point_3& p) { return to_double3(p); }
  static Double3 lift_vector(const Vector_3& v) { return to_double3(v); }
  static double lift_scalar(const Rational& x) { return to_real(x); }
  static const double& coord(const Double3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
};

inline bool is_zero_vector(const Double3& v) { return v.is_zero(); }
inline bool is_zero_vector(const Vector_3& v) { return v.is_zero(); }
inline bool is_zero_vector(const QuadraticVector_3& v) { return v.is_zero(); }

} // namespace penumbra::internal
