#pragma once
// The one header that chooses penumbra's number types (DESIGN.md sec. 3).
//   Rational: exact, used by every predicate and every construction that feeds one.
//   Real:     double, used for radiometry only.
// The only bridge from exact to real is to_real(): grep for it to find where exactness ends.

#include <gmpxx.h>

#include <optional>
#include <string>
#include <string_view>

namespace penumbra {

using Rational = mpq_class;
using Real = double;

/// Nearest double to an exact rational (round to nearest, ties to even, as mpq_get_d truncates we
/// correct it). Returns +-inf beyond the double range and 0 below it; callers that must not lose a
/// value check fits_double() first.
/// Exact: no. This is where exactness ends.
Real to_real(const Rational& q);

/// Whether q is 0 or its magnitude lies within [DBL_MIN, DBL_MAX], so that to_real() keeps a
/// relative error of at most 2^-53. Values below DBL_MIN would become subnormal or vanish.
bool fits_double(const Rational& q);

/// What parsing a decimal text can find.
enum class DecimalStatus {
  ok,           ///< value holds the exact rational the text denotes
  not_a_number, ///< the text spells NaN
  infinite,     ///< the text spells an infinity
  syntax,       ///< not a decimal number (message says why)
  too_large,    ///< magnitude beyond 10^max_decimal_exponent: not converted, to bound work
  too_small,    ///< nonzero magnitude below 10^-max_decimal_exponent: not converted
};

/// Largest |decimal exponent| parse_decimal() converts exactly. Far beyond the double range
/// (|e| <= 308), so 1e400 and 1e-400 are exact; 1e999999999 is refused in O(length) time.
inline constexpr long max_decimal_exponent = 100000;

struct DecimalParse {
  DecimalStatus status = DecimalStatus::syntax;
  Rational value;      ///< meaningful only when status == ok
  std::string message; ///< for syntax errors: what is wrong
};

/// Parse a decimal number written as in C or OBJ files, straight to the exact rational it denotes:
/// [+-] digits [. digits] [(e|E) [+-] digits], also ".5" and "5."; "nan", "inf", "infinity" in any
/// case are recognised so the caller can name them. "0.1" is exactly 1/10.
/// Exact: yes. Cost: O(length) digit work plus GMP arithmetic on the result.
DecimalParse parse_decimal(std::string_view text);

/// Shortest decimal text that names q exactly if q has a terminating decimal expansion, otherwise
/// "p/q". For messages and reports; round-trips through parse_decimal when decimal.
std::string to_string(const Rational& q);

} // namespace penumbra
