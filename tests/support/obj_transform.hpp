#pragma once
// Exact motions of OBJ text, for invariance properties over scene files: every vertex is moved by an
// ExactTransform (its decimal text parsed exactly, the image written back exactly), and when the
// transform is a mirror every face's winding is reversed, so that the result is the same scene up to
// a motion (same polygons, same front sides, same contacts). Line structure is kept, so diagnostics
// keep their line numbers.

#include "penumbra/exact/rational.hpp"
#include "support/generators.hpp"

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra::test {

namespace detail {

inline std::vector<std::string> split_tokens(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

inline Rational parse_exact(const std::string& token) {
  DecimalParse p = parse_decimal(token);
  if (p.status != DecimalStatus::ok) throw std::invalid_argument("transform_obj_text: not a decimal: " + token);
  return p.value;
}

} // namespace detail

/// `text` with every `v` line replaced by the exact image of its point under `t` (a homogeneous
/// weight is divided out first; a vertex colour is kept) and, if `t.is_mirror()`, every `f`/`fo` line's references
/// reversed. Other lines are kept verbatim. Images are written with to_string(Rational), which is exact because t
/// scales by powers of two and shifts by integers, so decimals stay decimals. Limits: backslash continuation lines are
/// not supported (throws std::invalid_argument).
inline std::string transform_obj_text(std::string_view text, const ExactTransform& t) {
  std::string out;
  out.reserve(text.size() + text.size() / 4);
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    bool has_newline = end != std::string_view::npos;
    std::string_view line = text.substr(pos, has_newline ? end - pos : std::string_view::npos);
    pos = has_newline ? end + 1 : text.size();
    bool cr = !line.empty() && line.back() == '\r';
    if (cr) line.remove_suffix(1);
    std::string_view content = line.substr(0, line.find('#'));
    std::size_t last = content.find_last_not_of(" \t");
    if (last != std::string_view::npos && content[last] == '\\')
      throw std::invalid_argument("transform_obj_text: continuation lines are not supported");
    std::vector<std::string> tok = detail::split_tokens(content);
    std::string replaced;
    if (!tok.empty() && tok[0] == "v" && (tok.size() == 4 || tok.size() == 5 || tok.size() == 7)) {
      // Move the point exactly
      Point_3 p{detail::parse_exact(tok[1]), detail::parse_exact(tok[2]), detail::parse_exact(tok[3])};
      if (tok.size() == 5) {
        Rational w = detail::parse_exact(tok[4]);
        p = {p.x / w, p.y / w, p.z / w};
      }
      Point_3 q = t(p);
      replaced = "v " + to_string(q.x) + " " + to_string(q.y) + " " + to_string(q.z);
      if (tok.size() == 7) replaced += " " + tok[4] + " " + tok[5] + " " + tok[6]; // a vertex colour stays
      if (replaced.find('/') != std::string::npos)
        throw std::invalid_argument("transform_obj_text: image is not a terminating decimal: " + replaced);
    } else if (!tok.empty() && (tok[0] == "f" || tok[0] == "fo") && t.is_mirror()) {
      // Reverse the winding so the front stays the front after the mirror
      replaced = tok[0];
      for (std::size_t i = tok.size() - 1; i >= 1; --i) replaced += " " + tok[i];
    } else {
      replaced = std::string(line);
    }
    out += replaced;
    if (cr) out += '\r';
    if (has_newline) out += '\n';
  }
  return out;
}

} // namespace penumbra::test
