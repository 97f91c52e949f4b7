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

} // namespace penumbra
