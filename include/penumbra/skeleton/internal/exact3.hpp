#pragma once
// Geometry written once for rational lines (VV, VEE, face nodes) and for lines with one square
// root (E4 nodes): the number type N is Rational or QuadraticNumber, Exact3<N> names its point and
// vector types and lifts rational scene data into them.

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
  static const Rational& coord(const Point_3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
  static const Rational& coord(const Vector_3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
};

template <>
struct Exact3<QuadraticNumber> {
  using Point = QuadraticPoint_3;
  using Vector = QuadraticVector_3;
  static QuadraticPoint_3 lift_point(const Point_3& p) { return lift(p); }
  static QuadraticVector_3 lift_vector(const Vector_3& v) { return lift(v); }
  static const QuadraticNumber& coord(const QuadraticPoint_3& p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
  static const QuadraticNumber& coord(const QuadraticVector_3& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
};

inline bool is_zero_vector(const Vector_3& v) { return v.is_zero(); }
inline bool is_zero_vector(const QuadraticVector_3& v) { return v.is_zero(); }

} // namespace penumbra::internal
