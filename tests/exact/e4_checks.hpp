#pragma once
// Independent checks of lines through four lines (tests/exact and fuzz/fuzz_lines.cpp): incidence of
// every reported transversal with all four generators, exactly, and the count of transversals from
// the Klein quadric on the Plücker null space (a method that shares nothing with the quadratic).
#include "penumbra/exact/lines_through_four.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <string>

namespace penumbra::e4_checks {

inline PluckerLine line_of(const E4Generator& g) { return PluckerLine::through(g.p, g.q); }

/// Empty if every reported transversal has a non-zero direction, side 0 with all four generators,
/// and meets each where it says (or is parallel to it when it says infinity); else what failed.
inline std::string meets_all_problem(const E4Result& r, const std::array<E4Generator, 4>& g) {
  for (std::size_t k = 0; k < r.lines.size(); ++k) {
    const E4Line& t = r.lines[k];
    std::string line = "transversal " + std::to_string(k);
    if (t.direction.is_zero()) return line + ": zero direction";
    for (std::size_t i = 0; i < 4; ++i) {
      std::string gen = line + ", generator " + std::to_string(i);
      if (side(t, line_of(g[i])) != Sign::zero) return gen + ": side is not 0";
      if (t.t[i].has_value() != t.meets[i].has_value()) return gen + ": t and meets disagree";
      if (t.meets[i]) {
        if (!cross(*t.meets[i] - t.point, t.direction).is_zero()) return gen + ": meeting point off the transversal";
        if (!cross(*t.meets[i] - lift(g[i].p), lift(g[i].q - g[i].p)).is_zero())
          return gen + ": meeting point off the generator";
      } else if (!cross(t.direction, lift(g[i].q - g[i].p)).is_zero()) {
        return gen + ": said to meet at infinity but not parallel";
      }
    }
  }
  return {};
}

// An independent count (Teller & Hohmeyer): the transversals are the real points of the Klein
// quadric d·m = 0 on the null space of the four linear conditions side(L, L_i) = d·m_i + m·d_i = 0.
// With a 2-dimensional null space spanned by U, V, the quadric on U + sV has discriminant
// B(U,V)² - Q(U)Q(V); its sign counts the lines as f's discriminant does. nullopt when the null space
// is larger or the quadric vanishes on it.
inline std::optional<Sign> klein_discriminant_sign(const std::array<E4Generator, 4>& g) {
  std::array<std::array<Rational, 6>, 4> rows;
  for (std::size_t i = 0; i < 4; ++i) {
    PluckerLine l = line_of(g[i]);
    rows[i] = {l.m.x, l.m.y, l.m.z, l.d.x, l.d.y, l.d.z};
  }
  // Reduced row echelon form
  std::array<int, 4> pivot{};
  std::size_t rank = 0;
  for (int col = 0; col < 6 && rank < 4; ++col) {
    std::size_t r = rank;
    while (r < 4 && sgn(rows[r][static_cast<std::size_t>(col)]) == 0) ++r;
    if (r == 4) continue;
    std::swap(rows[r], rows[rank]);
    Rational inv = 1 / rows[rank][static_cast<std::size_t>(col)];
    for (Rational& x : rows[rank]) x *= inv;
    for (std::size_t o = 0; o < 4; ++o) {
      if (o == rank || sgn(rows[o][static_cast<std::size_t>(col)]) == 0) continue;
      Rational factor = rows[o][static_cast<std::size_t>(col)];
      for (std::size_t c = 0; c < 6; ++c) rows[o][c] -= factor * rows[rank][c];
    }
    pivot[rank++] = col;
  }
  if (rank != 4) return std::nullopt;
  // Null space basis from the two free columns
  std::array<std::array<Rational, 6>, 2> basis{};
  std::size_t n = 0;
  for (int col = 0; col < 6; ++col) {
    if (std::find(pivot.begin(), pivot.end(), col) != pivot.end()) continue;
    basis[n][static_cast<std::size_t>(col)] = 1;
    for (std::size_t r = 0; r < 4; ++r)
      basis[n][static_cast<std::size_t>(pivot[r])] = -rows[r][static_cast<std::size_t>(col)];
    ++n;
  }
  auto bilinear = [](const std::array<Rational, 6>& x, const std::array<Rational, 6>& y) {
    Rational b = x[0] * y[3] + x[1] * y[4] + x[2] * y[5] + y[0] * x[3] + y[1] * x[4] + y[2] * x[5];
    return Rational(b / 2);
  };
  Rational qu = bilinear(basis[0], basis[0]), qv = bilinear(basis[1], basis[1]), b = bilinear(basis[0], basis[1]);
  if (sgn(qu) == 0 && sgn(qv) == 0 && sgn(b) == 0) return std::nullopt;
  return sign_of(b * b - qu * qv);
}

} // namespace penumbra::e4_checks
