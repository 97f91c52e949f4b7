#pragma once
// The contour formula evaluated in MPFR through Boost.Multiprecision (--precision mpfr:BITS), with
// the difference from the double evaluation. Ref: DESIGN.md sec. 3, layer 3.

#include "penumbra/formfactor/contour.hpp"

#include <boost/multiprecision/mpfr.hpp>

#include <string>

namespace penumbra {

/// MPFR with a run-time precision (Boost.Multiprecision, precision set per evaluation).
using Mpfr = boost::multiprecision::mpfr_float;

struct MpfrContourResult : ContourResult<Mpfr> {
  unsigned bits = 0;               ///< the precision used (at least the one asked for)
  Real value_as_double = 0;        ///< `value` rounded to double
  Real double_value = 0;           ///< the double evaluation of the same contour
  Real double_magnitude = 0;       ///< its `magnitude`
  Real difference_from_double = 0; ///< value - double_value, rounded to double
  std::string text;                ///< `value` in decimal with all its digits
};

/// contour_form_factor (contour.hpp) evaluated with at least `bits` bits of MPFR precision, and in
/// double for comparison. The exact part (position, tags, clipping) is done once and is identical.
/// Thread-safe: Boost 1.74 keeps MPFR's default precision in one global, so evaluations are
/// serialised by a mutex and the previous default precision is restored afterwards.
/// Throws std::invalid_argument if a normal is zero or bits is below 2.
/// Cost: MPFR arithmetic, about 10 µs an edge at 256 bits.
MpfrContourResult contour_form_factor_mpfr(const Region3& region, const Point_3& p, const Vector_3& n, unsigned bits);

MpfrContourResult contour_form_factor_mpfr(const Point_3& plane_point, const Vector_3& source_normal,
                                           std::span<const std::vector<Point_3>> loops, const Point_3& p,
                                           const Vector_3& n, unsigned bits);

} // namespace penumbra
