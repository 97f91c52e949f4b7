#include "penumbra/io/points_csv.hpp"

#include "penumbra/io/internal/csv_text.hpp"

#include <algorithm>

namespace penumbra {

using csv::split;
using csv::trim;

std::optional<std::array<Rational, 3>> parse_triple(std::string_view text, std::string* why) {
  std::vector<std::string_view> parts = split(text, ',');
  if (parts.size() != 3) {
    if (why) *why = "needs three comma-separated numbers, got " + std::to_string(parts.size()) + " field(s)";
    return std::nullopt;
  }
  std::array<Rational, 3> out;
  for (std::size_t i = 0; i < 3; ++i) {
    std::optional<Rational> v = csv::decimal_field(parts[i], why);
    if (!v) return std::nullopt;
    out[i] = *v;
  }
  return out;
}

namespace {

/// Positions of the columns x, y, z, nx, ny, nz in a header that names all six once; then those
/// of exact_x, exact_y, exact_z if it names all three once (else the first three again).
std::optional<std::array<std::size_t, 9>> named_columns(const std::vector<std::string_view>& names) {
  static const char* wanted[] = {"x", "y", "z", "nx", "ny", "nz", "exact_x", "exact_y", "exact_z"};
  auto find = [&](const char* name) -> std::optional<std::size_t> {
    auto it = std::find(names.begin(), names.end(), std::string_view(name));
    if (it == names.end() || std::count(names.begin(), names.end(), std::string_view(name)) != 1) return std::nullopt;
    return static_cast<std::size_t>(it - names.begin());
  };
  std::array<std::size_t, 9> at{};
  for (std::size_t k = 0; k < 9; ++k) {
    std::optional<std::size_t> column = find(wanted[k]);
    if (!column && k < 6) return std::nullopt;
    if (!column) return std::array<std::size_t, 9>{at[0], at[1], at[2], at[3], at[4], at[5], at[0], at[1], at[2]};
    at[k] = *column;
  }
  return at;
}

} // namespace

std::vector<CsvPoint> parse_points_csv(std::string_view text, const std::string& name) {
  std::vector<CsvPoint> rows;
  std::vector<Diagnostic> problems;
  int line_no = 0;
  bool first_row = true;
  std::array<std::size_t, 9> columns{0, 1, 2, 3, 4, 5, 0, 1, 2}; ///< where x, y, z, nx, ny, nz, and the exact position are
  bool exact_columns = false;                                    ///< the position from exact_x, exact_y, exact_z
  std::size_t fields = 6;                                        ///< fields a row has
  while (!text.empty()) {
    // Next physical line
    std::size_t k = text.find('\n');
    std::string_view line = trim(text.substr(0, k));
    text = k == std::string_view::npos ? std::string_view{} : text.substr(k + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    FileLoc loc{name, line_no, 1};
    std::vector<std::string_view> parts = split(line, ',');
    // A first row none of whose fields is a number is a header ("x,y,z,nx,ny,nz"); one naming
    // those six among other columns (export-reference's) picks them by name
    bool header = first_row && std::all_of(parts.begin(), parts.end(), [](std::string_view f) {
                    return parse_decimal(f).status == DecimalStatus::syntax;
                  });
    first_row = false;
    if (header) {
      std::optional<std::array<std::size_t, 9>> named = named_columns(parts);
      if (named) columns = *named, fields = parts.size(), exact_columns = columns[6] != columns[0];
      continue;
    }
    std::array<Rational, 6> v;
    std::string why;
    bool ok = parts.size() == fields;
    if (!ok)
      why = fields == 6
                ? "a row needs six comma-separated numbers x,y,z,nx,ny,nz; this one has " + std::to_string(parts.size())
                : "the row has " + std::to_string(parts.size()) + " fields, the header " + std::to_string(fields);
    for (std::size_t i = 0; ok && i < 6; ++i) {
      const bool exact = exact_columns && i < 3;
      std::optional<Rational> f = exact ? csv::rational_field(parts[columns[i + 6]], &why)
                                        : csv::decimal_field(parts[columns[i]], &why);
      if (!f)
        ok = false;
      else
        v[i] = *f;
    }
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
  return parse_points_csv(csv::read_file(path, "points file"), path);
}

} // namespace penumbra
