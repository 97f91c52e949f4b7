#include "penumbra/io/internal/csv_text.hpp"

#include "penumbra/scene/diagnostic.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace penumbra::csv {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    std::size_t k = s.find(sep);
    out.push_back(trim(s.substr(0, k)));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

std::optional<Rational> decimal_field(std::string_view text, std::string* why) {
  DecimalParse p = parse_decimal(text);
  std::string shown = "'" + std::string(text) + "'";
  switch (p.status) {
  case DecimalStatus::ok:
    if (fits_double(p.value)) return p.value;
    if (why) *why = shown + " is beyond the range of a double";
    return std::nullopt;
  case DecimalStatus::not_a_number:
    if (why) *why = shown + " is NaN";
    return std::nullopt;
  case DecimalStatus::infinite:
    if (why) *why = shown + " is infinite";
    return std::nullopt;
  case DecimalStatus::too_large:
  case DecimalStatus::too_small:
    if (why) *why = shown + " is beyond the range of a double";
    return std::nullopt;
  case DecimalStatus::syntax:
    if (why) *why = shown + " is not a decimal number";
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<Rational> rational_field(std::string_view text, std::string* why) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return decimal_field(text, why);
  // P/Q: digits only, an optional sign on P, Q not zero
  auto digits = [](std::string_view d) {
    return !d.empty() && std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  std::string_view num = text.substr(0, slash), den = text.substr(slash + 1);
  const std::string_view unsigned_num = !num.empty() && (num[0] == '-' || num[0] == '+') ? num.substr(1) : num;
  if (!digits(unsigned_num) || !digits(den) || std::all_of(den.begin(), den.end(), [](char c) { return c == '0'; })) {
    if (why) *why = "'" + std::string(text) + "' is not a decimal number or a fraction P/Q";
    return std::nullopt;
  }
  Rational q{mpz_class{std::string(unsigned_num)}, mpz_class{std::string(den)}};
  q.canonicalize();
  if (num[0] == '-') q = -q;
  return q;
}

std::string read_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(FileLoc{path, 0, 0}, "unreadable_file", "is a directory, not a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(FileLoc{path, 0, 0}, "unreadable_file", "cannot read the " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace penumbra::csv
