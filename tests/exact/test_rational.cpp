// Exact decimal parsing and the one bridge to double (DESIGN.md sec. 3, layer 1).
#include "penumbra/exact/rational.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cfloat>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>

using namespace penumbra;

namespace {
Rational parsed(const char* s) {
  DecimalParse p = parse_decimal(s);
  REQUIRE(p.status == DecimalStatus::ok);
  return p.value;
}
Rational pow10(unsigned long e) {
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, e);
  return Rational(p);
}
} // namespace

TEST_CASE("decimal text becomes the rational it denotes", "[exact][rational]") {
  CHECK(parsed("0.1") == Rational(1, 10));
  CHECK(parsed("0.1") + parsed("0.2") == parsed("0.3"));
  CHECK(parsed("-2.5e-3") == Rational(-1, 400));
  CHECK(parsed("+3") == 3);
  CHECK(parsed(".5") == Rational(1, 2));
  CHECK(parsed("5.") == 5);
  CHECK(parsed("1E+2") == 100);
  CHECK(parsed("548.8") == Rational(2744, 5));
  CHECK(parsed("-0") == 0);
  CHECK(parsed("0e999999999999") == 0);
  CHECK(parsed("000123.4500") == Rational(2469, 20));
}

TEST_CASE("magnitudes beyond double are still exact", "[exact][rational]") {
  CHECK(parsed("1e400") == pow10(400));
  CHECK(parsed("1e-400") == 1 / pow10(400));
  CHECK(parsed("-7.5e-400") == Rational(-75) / pow10(401));
  CHECK_FALSE(fits_double(parsed("1e400")));
  CHECK_FALSE(fits_double(parsed("1e-400")));
}

TEST_CASE("400-digit mantissas are exact", "[exact][rational]") {
  std::string digits;
  for (int i = 0; i < 400; ++i) digits.push_back(static_cast<char>('1' + i % 9));
  mpz_class m(digits, 10);
  CHECK(parsed(digits.c_str()) == Rational(m));
  std::string with_point = digits.substr(0, 200) + "." + digits.substr(200);
  CHECK(parsed(with_point.c_str()) == Rational(m) / pow10(200));
  std::string tiny = "0." + std::string(399, '0') + "1";
  CHECK(parsed(tiny.c_str()) == 1 / pow10(400));
}

TEST_CASE("IEEE specials and syntax errors are named", "[exact][rational]") {
  for (const char* s : {"nan", "NaN", "-nan", "NAN(0x1)"}) CHECK(parse_decimal(s).status == DecimalStatus::not_a_number);
  for (const char* s : {"inf", "-Inf", "infinity", "+INFINITY"}) CHECK(parse_decimal(s).status == DecimalStatus::infinite);
  for (const char* s : {"", "-", "+", ".", "1e", "1e+", "1.2.3", "0x10", "1e5x", "--1", "1,5", " 1", "e5", "1 2"}) {
    INFO(s);
    CHECK(parse_decimal(s).status == DecimalStatus::syntax);
  }
}

TEST_CASE("absurd exponents are refused without the work", "[exact][rational]") {
  auto t0 = std::chrono::steady_clock::now();
  CHECK(parse_decimal("1e999999999999999999999").status == DecimalStatus::too_large);
  CHECK(parse_decimal("1e-999999999999999999999").status == DecimalStatus::too_small);
  CHECK(parse_decimal("1e100001").status == DecimalStatus::too_large);
  CHECK(parse_decimal("1e-100001").status == DecimalStatus::too_small);
  // 10^-100001 written with a long mantissa is refused on its magnitude, not its exponent
  CHECK(parse_decimal("0.0001e-99998").status == DecimalStatus::too_small);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 5.0); // generous: a conversion of 10^10^21 would never finish
}

TEST_CASE("to_real rounds to nearest, ties to even", "[exact][rational]") {
  CHECK(to_real(Rational(1, 10)) == 0.1);
  CHECK(to_real(Rational(1, 3)) == 1.0 / 3.0);
  CHECK(to_real(Rational(-2, 3)) == -2.0 / 3.0);
  Rational ulp = Rational(1) / Rational(mpz_class(1) << 52); // 2^-52, the ulp of 1
  CHECK(to_real(1 + ulp / 2) == 1.0);                        // tie: 1.0 has the even mantissa
  CHECK(to_real(1 + 3 * ulp / 2) == 1.0 + 2 * std::ldexp(1.0, -52));
  CHECK(to_real(1 + ulp / 2 + ulp / 1024) == 1.0 + std::ldexp(1.0, -52));
  CHECK(std::isinf(to_real(parsed("1e400"))));
  CHECK(to_real(Rational(DBL_MAX)) == DBL_MAX);
}

TEST_CASE("fits_double bounds", "[exact][rational]") {
  CHECK(fits_double(0));
  CHECK(fits_double(Rational(DBL_MAX)));
  CHECK(fits_double(Rational(-DBL_MIN)));
  CHECK_FALSE(fits_double(Rational(DBL_MAX) * 2));
  CHECK_FALSE(fits_double(Rational(DBL_MIN) / 2));
}

TEST_CASE("to_string writes decimals exactly", "[exact][rational]") {
  CHECK(to_string(Rational(1, 10)) == "0.1");
  CHECK(to_string(Rational(-2744, 5)) == "-548.8");
  CHECK(to_string(Rational(1, 3)) == "1/3");
  CHECK(to_string(Rational(7)) == "7");
  CHECK(to_string(Rational(1, 1024)) == "0.0009765625");
}

// Independent method: the C library's correctly rounded strtod.
TEST_CASE("parse then to_real agrees with strtod", "[exact][rational][prop]") {
  rc::prop("random decimal texts", [] {
    int int_digits = *rc::gen::inRange(1, 25);
    int frac_digits = *rc::gen::inRange(0, 25);
    int exponent = *rc::gen::inRange(-320, 300);
    std::string s = *rc::gen::element(std::string(""), std::string("-"));
    for (int i = 0; i < int_digits; ++i) s.push_back(static_cast<char>('0' + *rc::gen::inRange(0, 10)));
    if (frac_digits > 0) {
      s.push_back('.');
      for (int i = 0; i < frac_digits; ++i) s.push_back(static_cast<char>('0' + *rc::gen::inRange(0, 10)));
    }
    s += "e" + std::to_string(exponent);
    DecimalParse p = parse_decimal(s);
    RC_ASSERT(p.status == DecimalStatus::ok);
    double expected = std::strtod(s.c_str(), nullptr);
    RC_PRE(std::isfinite(expected) && (expected == 0 || std::abs(expected) >= DBL_MIN));
    RC_ASSERT(to_real(p.value) == expected);
  });
  rc::prop("shortest text of a double round-trips exactly", [](double d) {
    RC_PRE(std::isfinite(d));
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof buf, d);
    DecimalParse p = parse_decimal(std::string_view(buf, static_cast<std::size_t>(res.ptr - buf)));
    RC_ASSERT(p.status == DecimalStatus::ok);
    RC_ASSERT(to_real(p.value) == d);
  });
  rc::prop("a double is a rational exactly", [](double d) {
    RC_PRE(std::isfinite(d));
    RC_ASSERT(to_real(Rational(d)) == d);
  });
}
