#include "penumbra/exact/rational.hpp"

#include <bit>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <limits>

namespace penumbra {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

mpz_class power_of_ten(unsigned long e) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, e);
  return p;
}

} // namespace

Real to_real(const Rational& q) {
  // mpq_get_d truncates; round to nearest by comparing the two neighbouring doubles exactly.
  double t = mpq_get_d(q.get_mpq_t());
  if (!std::isfinite(t)) return t;
  if (Rational(t) == q) return t;
  double other = std::nextafter(t, q > Rational(t) ? std::numeric_limits<double>::infinity()
                                                   : -std::numeric_limits<double>::infinity());
  if (!std::isfinite(other)) {
    // Beyond DBL_MAX: round to it unless q reaches DBL_MAX + half an ulp (2^970)
    Rational limit = Rational(DBL_MAX) + Rational(std::ldexp(1.0, 970));
    return abs(q) >= limit ? other : t;
  }
  Rational dt = abs(q - Rational(t));
  Rational dother = abs(q - Rational(other));
  if (dother < dt) return other;
  if (dt < dother) return t;
  // Tie: pick the one with an even mantissa.
  return (std::bit_cast<unsigned long long>(t) & 1u) == 0 ? t : other;
}

bool fits_double(const Rational& q) {
  if (sgn(q) == 0) return true;
  Rational m = abs(q);
  return m >= Rational(DBL_MIN) && m <= Rational(DBL_MAX);
}

DecimalParse parse_decimal(std::string_view text) {
  DecimalParse r;
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  // Name the IEEE specials so the caller can say which one it was
  if (iequals(body, "nan") || (body.size() > 3 && iequals(body.substr(0, 4), "nan("))) {
    r.status = DecimalStatus::not_a_number;
    return r;
  }
  if (iequals(body, "inf") || iequals(body, "infinity")) {
    r.status = DecimalStatus::infinite;
    return r;
  }

  // Split into integer digits, fraction digits and exponent
  std::size_t i = 0;
  std::string digits; // significant digits, integer then fraction part
  long fraction_digits = 0;
  bool any_digit = false;
  while (i < body.size() && is_digit(body[i])) {
    digits.push_back(body[i++]);
    any_digit = true;
  }
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (i < body.size() && is_digit(body[i])) {
      digits.push_back(body[i++]);
      ++fraction_digits;
      any_digit = true;
    }
  }
  if (!any_digit) {
    r.message = "expected a decimal number";
    return r;
  }
  long exponent = 0;
  bool exponent_overflow = false;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    bool exp_negative = false;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) exp_negative = body[i++] == '-';
    if (i >= body.size() || !is_digit(body[i])) {
      r.message = "exponent has no digits";
      return r;
    }
    while (i < body.size() && is_digit(body[i])) {
      if (exponent > max_decimal_exponent * 10) exponent_overflow = true; // saturate, keep scanning
      else exponent = exponent * 10 + (body[i] - '0');
      ++i;
    }
    if (exp_negative) exponent = -exponent;
  }
  if (i != body.size()) {
    r.message = "unexpected character '" + std::string(1, body[i]) + "' in number";
    return r;
  }

  // Strip leading zeros; an all-zero mantissa is zero whatever the exponent
  std::size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) {
    r.status = DecimalStatus::ok;
    r.value = 0;
    return r;
  }
  digits.erase(0, first);
  // Strip trailing zeros into the exponent so that the magnitude estimate below is tight
  std::size_t last = digits.find_last_not_of('0');
  long trailing = static_cast<long>(digits.size() - 1 - last);
  digits.erase(last + 1);
  long scale = -fraction_digits + trailing; // value = digits * 10^(scale + exponent)

  // Bound the work: the value is in [10^m, 10^(m+1)) with m = digits - 1 + scale + exponent
  long magnitude = static_cast<long>(digits.size()) - 1 + scale;
  if (exponent_overflow) {
    r.status = exponent > 0 ? DecimalStatus::too_large : DecimalStatus::too_small;
    return r;
  }
  magnitude += exponent;
  if (magnitude > max_decimal_exponent) {
    r.status = DecimalStatus::too_large;
    return r;
  }
  if (magnitude < -max_decimal_exponent) {
    r.status = DecimalStatus::too_small;
    return r;
  }
  long e10 = scale + exponent;

  // Assemble the exact rational
  mpz_class mantissa(digits, 10);
  if (negative) mantissa = -mantissa;
  if (e10 >= 0) {
    r.value = Rational(mantissa * power_of_ten(static_cast<unsigned long>(e10)));
  } else {
    r.value = Rational(mantissa, power_of_ten(static_cast<unsigned long>(-e10)));
    r.value.canonicalize();
  }
  r.status = DecimalStatus::ok;
  return r;
}

std::string to_string(const Rational& q) {
  // Terminating decimal iff the reduced denominator is 2^a 5^b
  mpz_class den = q.get_den();
  unsigned long twos = mpz_remove(den.get_mpz_t(), den.get_mpz_t(), mpz_class(2).get_mpz_t());
  unsigned long fives = mpz_remove(den.get_mpz_t(), den.get_mpz_t(), mpz_class(5).get_mpz_t());
  if (den != 1 || twos > 4096 || fives > 4096) return q.get_str();
  unsigned long places = std::max(twos, fives);
  mpz_class scaled = q.get_num() * power_of_ten(places) / q.get_den(); // exact division
  bool negative = sgn(scaled) < 0;
  std::string s = mpz_class(abs(scaled)).get_str();
  if (places > 0) {
    if (s.size() <= places) s.insert(0, places - s.size() + 1, '0');
    s.insert(s.size() - places, ".");
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return negative ? "-" + s : s;
}

} // namespace penumbra
