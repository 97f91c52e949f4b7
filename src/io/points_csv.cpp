#include "penumbra/io/points_csv.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace penumbra {

namespace {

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

/// One decimal field, exactly; nullopt and a reason otherwise.
std::optional<Rational> field(std::string_view text, std::string* why) {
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

} // namespace

std::optional<std::array<Rational, 3>> parse_triple(std::string_view text, std::string* why) {
  std::vector<std::string_view> parts = split(text, ',');
  if (parts.size() != 3) {
    if (why) *why = "needs three comma-separated numbers, got " + std::to_string(parts.size()) + " field(s)";
    return std::nullopt;
  }
  std::array<Rational, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    std::optional<Rational> v = field(parts[i], why);
    if (!v) return std::nullopt;
    out[i] = *v;
  }
  return out;
}

std::vector<CsvPoint> parse_points_csv(std::string_view text, const std::string& name) {
  std::vector<CsvPoint> rows;
  std::vector<Diagnostic> problems;
  int line_no = 0;
  bool first_row = true;
  while (!text.empty()) {
    // Next physical line
    std::size_t k = text.find('\n');
    std::string_view line = trim(text.substr(0, k));
    text = k == std::string_view::npos ? std::string_view{} : text.substr(k + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    FileLoc loc{name, line_no, 1};
    std::vector<std::string_view> parts = split(line, ',');
    std::array<Rational, 6> v;
    std::string why;
    bool ok = parts.size() == 6;
    if (!ok) why = "a row needs six comma-separated numbers x,y,z,nx,ny,nz; this one has " + std::to_string(parts.size());
    for (std::size_t i = 0; ok && i < 6; ++i) {
      std::optional<Rational> f = field(parts[i], &why);
      if (!f) ok = false;
      else v[i] = *f;
    }
    // A first row none of whose fields is a number is a header ("x,y,z,nx,ny,nz")
    bool header = first_row && !ok && std::all_of(parts.begin(), parts.end(), [](std::string_view f) {
      return parse_decimal(f).status == DecimalStatus::syntax;
    });
    first_row = false;
    if (header) continue;
    if (!ok) {
      problems.push_back({Severity::error, "syntax", loc, why});
      continue;
    }
    CsvPoint row{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, loc};
    if (row.n.is_zero()) {
      problems.push_back({Severity::error, "zero_normal", loc, "the normal (nx, ny, nz) is zero"});
      continue;
    }
    rows.push_back(std::move(row));
    if (problems.size() >= 20) break;
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  if (rows.empty()) throw InputError(FileLoc{name, 0, 0}, "no_points", "the file has no point rows (x,y,z,nx,ny,nz)");
  return rows;
}

std::vector<CsvPoint> read_points_csv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(FileLoc{path, 0, 0}, "unreadable_file", "is a directory, not a points file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(FileLoc{path, 0, 0}, "unreadable_file", "cannot read the points file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_points_csv(ss.str(), path);
}

} // namespace penumbra
