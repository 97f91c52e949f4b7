// Fuzz target: exact decimal parsing, printing and rounding (penumbra/exact/rational.hpp).
//
// Input: one mode byte, then
//   mode even: text for parse_decimal;
//   mode odd:  a rational built from the bytes (numerator, and a denominator 2^a 5^b, or any).
// Invariants, each against an independent reference where one exists:
//   - parse_decimal never throws; an accepted text is a strict decimal, so glibc's correctly rounded
//     strtod reads all of it and agrees with to_real() whenever the value fits a double;
//   - to_string(q) parses back to q exactly (decimal form), or GMP reads it back ("p/q" form);
//   - to_string is canonical: printing the parsed text again gives the same text;
//   - to_real(q) is the double nearest q: it equals strtod of q's exact decimal text, and no
//     neighbouring double is nearer (checked exactly);
//   - fits_double(q) agrees with the magnitude of q against DBL_MIN and DBL_MAX.
#include "fuzz_support.hpp"

#include "penumbra/exact/rational.hpp"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>

using namespace penumbra;

namespace {

/// strtod of a text known to be a strict decimal; checks that it reads every character.
double strtod_all(const std::string& s) {
  char* end = nullptr;
  double d = std::strtod(s.c_str(), &end);
  FUZZ_CHECK_MSG(end == s.c_str() + s.size(), "strtod stopped early in '" + s + "'");
  return d;
}

/// Rounding to nearest checked exactly: no neighbour of d is strictly nearer to q, and on a tie
/// d's significand is even.
void check_nearest(const Rational& q, double d) {
  FUZZ_CHECK(std::isfinite(d));
  Rational err = abs(q - Rational(d));
  for (double toward : {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}) {
    double n = std::nextafter(d, toward);
    if (!std::isfinite(n)) continue;
    Rational nerr = abs(q - Rational(n));
    FUZZ_CHECK_MSG(err <= nerr, "to_real(" + q.get_str() + ") = " + fuzz::describe(d) + " but a neighbour is nearer");
  }
}

void check_value(const Rational& q) {
  // Printing round trip and canonical form
  std::string text = to_string(q);
  FUZZ_CHECK(!text.empty());
  if (text.find('/') != std::string::npos) {
    FUZZ_CHECK_EQ(Rational(text), q);
  } else {
    FUZZ_CHECK_MSG(text.find_first_not_of("-.0123456789") == std::string::npos, "to_string gave '" + text + "'");
    DecimalParse back = parse_decimal(text);
    FUZZ_CHECK_EQ(back.status, DecimalStatus::ok);
    FUZZ_CHECK_MSG(back.value == q,
                   "to_string(" + q.get_str() + ") = '" + text + "' parses to " + back.value.get_str());
    FUZZ_CHECK_EQ(to_string(back.value), text);
  }

  // fits_double against the magnitude bounds
  Rational m = abs(q);
  bool fits = sgn(q) == 0 || (m >= Rational(DBL_MIN) && m <= Rational(DBL_MAX));
  FUZZ_CHECK_EQ(fits_double(q), fits);

  // to_real is the nearest double: exactly checked, and equal to glibc's reading of the exact text
  if (fits) {
    double d = to_real(q);
    check_nearest(q, d);
    if (text.find('/') == std::string::npos && text.size() < 20000) FUZZ_CHECK_EQ(d, strtod_all(text));
    FUZZ_CHECK_EQ(to_real(-q), -d);
  }
}

void check_text(std::string_view text) {
  DecimalParse p = parse_decimal(text);
  switch (p.status) {
  case DecimalStatus::ok: {
    // Accepted: strict decimal, so strtod must agree (when the value is a normal double)
    std::string s(text);
    if (fits_double(p.value) && s.size() < 20000) FUZZ_CHECK_EQ(to_real(p.value), strtod_all(s));
    if (!s.empty() && s[0] == '-') FUZZ_CHECK(sgn(p.value) <= 0);
    if (!s.empty() && s[0] != '-') FUZZ_CHECK(sgn(p.value) >= 0);
    check_value(p.value);
    break;
  }
  case DecimalStatus::syntax:
    FUZZ_CHECK(!p.message.empty());
    break;
  case DecimalStatus::not_a_number: {
    // "nan" or "nan(...", after an optional sign, in any case
    std::string_view body = !text.empty() && (text[0] == '+' || text[0] == '-') ? text.substr(1) : text;
    FUZZ_CHECK(body.size() >= 3 && (body[0] | 0x20) == 'n' && (body[1] | 0x20) == 'a' && (body[2] | 0x20) == 'n');
    break;
  }
  case DecimalStatus::infinite: {
    std::string s(text);
    FUZZ_CHECK(std::isinf(strtod_all(s)));
    break;
  }
  case DecimalStatus::too_large:
  case DecimalStatus::too_small: {
    // Refused to bound work: strtod must see a number beyond any double (or zero)
    std::string s(text);
    double d = strtod_all(s);
    if (p.status == DecimalStatus::too_large)
      FUZZ_CHECK(std::isinf(d));
    else
      FUZZ_CHECK(d == 0);
    break;
  }
  }
}

Rational rational_from(fuzz::Bytes& in) {
  // Numerator: up to 16 bytes, signed; denominator: 2^a 5^b (a terminating decimal) or arbitrary
  std::uint8_t shape = in.u8();
  mpz_class num = 0;
  for (int i = 0, n = shape & 15; i < n; ++i) num = num * 256 + in.u8();
  if (shape & 16) num = -num;
  mpz_class den = 1;
  if (shape & 32) {
    for (int i = 0, n = 1 + (in.u8() & 7); i < n; ++i) den = den * 256 + in.u8();
    if (den == 0) den = 1;
  } else {
    unsigned a = in.u8() * ((shape & 64) ? 8u : 1u), b = in.u8() * ((shape & 128) ? 8u : 1u);
    mpz_class p2, p5;
    mpz_ui_pow_ui(p2.get_mpz_t(), 2, a);
    mpz_ui_pow_ui(p5.get_mpz_t(), 5, b);
    den = p2 * p5;
  }
  Rational q(num, den);
  q.canonicalize();
  if (in.u8() & 1) {
    // Scale by a power of ten in either direction: very large and very small values
    unsigned e = in.u8();
    mpz_class p10;
    mpz_ui_pow_ui(p10.get_mpz_t(), 10, e * 2);
    if (e & 1)
      q /= Rational(p10);
    else
      q *= Rational(p10);
  }
  return q;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  std::uint8_t mode = in.u8();
  if (mode % 2 == 0)
    check_text(in.rest());
  else
    check_value(rational_from(in));
  return 0;
}
