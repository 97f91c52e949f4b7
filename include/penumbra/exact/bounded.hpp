#pragma once
// Floating-point evaluation with a running error bound: a dynamic filter in the manner of Meyer and
// Pion's FPG and of Shewchuk's error bounds for orient3d. Each value carries the magnitude of its
// expression: the same expression over the inputs' absolute values, every subtraction made an
// addition. For a polynomial in +, - and x of depth at most 40 (operations on its longest path,
// each input's conversion to double counting 2, as a conversion within one unit in the last place
// may err by 2u), the exact value lies within error() of the computed one (Higham, "Accuracy and
// Stability of Numerical Algorithms", sec. 3.1: |computed - exact| <= gamma_k * magnitude, and the
// computed magnitude is within gamma_k of the exact one). A sign is certain when the value is
// further from zero than that. An input that is exactly zero has magnitude zero, so structural
// zeros (a coordinate an axis-aligned scene leaves at 0) cost no error. No allocation, no
// rounding-mode change; about twice the cost of the bare double evaluation, several times cheaper
// than interval arithmetic (exact/interval.hpp), which it does not replace where exact products of
// short doubles must stay points.

#include "penumbra/exact/interval.hpp"

#include "penumbra/exact/point.hpp"

#include <array>
#include <cfloat>
#include <cmath>

namespace penumbra {

struct Bounded {
  double v = 0; ///< the computed value
  double m = 0; ///< its expression's magnitude, computed

  /// An input within one unit in the last place of the exact value.
  static Bounded input(double x) { return {x, std::fabs(x)}; }
};

inline Bounded operator+(const Bounded& a, const Bounded& b) { return {a.v + b.v, a.m + b.m}; }
inline Bounded operator-(const Bounded& a, const Bounded& b) { return {a.v - b.v, a.m + b.m}; }
inline Bounded operator-(const Bounded& a) { return {-a.v, a.m}; }
inline Bounded operator*(const Bounded& a, const Bounded& b) { return {a.v * b.v, a.m * b.m}; }

namespace bounded_detail {
/// gamma_41 / (1 - gamma_41) < 42u, rounded up to a power of two: 2^-46 = 128u
inline constexpr double relative = 0x1p-46;
/// Covers underflow: each operation's absolute error below DBL_MIN is at most DBL_TRUE_MIN / 2
inline constexpr double absolute = 0x1p-1000;
} // namespace bounded_detail

/// The bound on |exact - computed|; infinite when the evaluation overflowed or met a NaN.
inline double error(const Bounded& a) {
  double e = a.m * bounded_detail::relative + bounded_detail::absolute;
  return std::isfinite(e) && std::isfinite(a.v) ? e : HUGE_VAL;
}

/// The certain sign (-1, +1) of the exact value, or `uncertain` (exact/interval.hpp) when the bound
/// cannot tell: the exact value may be zero or of either sign, and the caller evaluates exactly.
/// Never 0: a computed magnitude of zero may be an underflow, not a structural zero.
inline int certain_sign(const Bounded& a) {
  double e = error(a);
  if (a.v > e) return 1;
  if (a.v < -e) return -1;
  return uncertain;
}

/// Nonzero doubles in [2^-300, 2^300]: a filter's products of degree 3 over such inputs neither
/// underflow to a magnitude the absolute bound misses nor overflow. Filters check their inputs.
inline bool in_filter_range(double x) { return x == 0 || (std::fabs(x) >= 0x1p-300 && std::fabs(x) <= 0x1p300); }

/// A double within one unit in the last place of q (GMP truncates toward zero), clearing
/// `in_range` when it is outside the filter's range.
inline double filter_input(const Rational& q, bool& in_range) {
  double x = q.get_d();
  in_range &= in_filter_range(x);
  return x;
}

using Double_3 = std::array<double, 3>;
inline Double_3 filter_input(const Point_3& p, bool& in_range) {
  return {filter_input(p.x, in_range), filter_input(p.y, in_range), filter_input(p.z, in_range)};
}
inline Double_3 filter_input(const Vector_3& v, bool& in_range) {
  return {filter_input(v.x, in_range), filter_input(v.y, in_range), filter_input(v.z, in_range)};
}

struct BoundedVector_3 {
  Bounded x, y, z;
};
inline BoundedVector_3 bounded(const Double_3& v) { return {Bounded::input(v[0]), Bounded::input(v[1]), Bounded::input(v[2])}; }
inline BoundedVector_3 operator-(const BoundedVector_3& a, const BoundedVector_3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Bounded dot(const BoundedVector_3& a, const BoundedVector_3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline BoundedVector_3 cross(const BoundedVector_3& a, const BoundedVector_3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

} // namespace penumbra
