#pragma once
// Field splitting and exact decimal fields shared by the CSV readers (points, radiance samples).

#include "penumbra/exact/rational.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra::csv {

/// s without leading and trailing blanks, tabs and a carriage return.
std::string_view trim(std::string_view s);

/// The fields of s between `sep`, each trimmed; an empty s is one empty field.
std::vector<std::string_view> split(std::string_view s, char sep);

/// One decimal field, exactly; nullopt and a reason in *why otherwise (not a number, NaN,
/// infinite, beyond the range of a double).
std::optional<Rational> decimal_field(std::string_view text, std::string* why);

/// One exact rational field: a decimal (as decimal_field) or "P/Q" with P an optionally signed
/// integer and Q a positive one, as `penumbra export-reference` writes exact coordinates; nullopt
/// and a reason in *why otherwise.
std::optional<Rational> rational_field(std::string_view text, std::string* why);

/// Calls row(line_number, line) for each line of text that is neither blank nor a '#' comment,
/// trimmed; stops early when row returns false. Line numbers are 1-based.
template <class Row>
void for_each_row(std::string_view text, const Row& row) {
  int line_no = 0;
  while (!text.empty()) {
    std::size_t k = text.find('\n');
    std::string_view line = trim(text.substr(0, k));
    text = k == std::string_view::npos ? std::string_view{} : text.substr(k + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    if (!row(line_no, line)) return;
  }
}

/// The whole file as bytes. Throws InputError (unreadable_file) naming the path when it is a
/// directory or cannot be read; `what` says what the file was meant to be ("points file").
std::string read_file(const std::string& path, const std::string& what);

} // namespace penumbra::csv
