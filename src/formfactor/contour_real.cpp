#include "penumbra/formfactor/contour_real.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace penumbra {

namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// The contour sum Σ γ_i n·(R_{i+1} × R_i)/|R_{i+1} × R_i| over one loop of vectors from p, the
/// loop clipped (Sutherland-Hodgman, on the fly, no buffer) to the receiver's front half-space
/// n·R >= 0 unless `clip` is false; the clipped loop's edges along the tangent plane are summed like
/// the others.
double loop_sum(std::span<const Vec3> loop, const Vec3& n, bool clip = true) {
  std::size_t k = loop.size();
  if (k < 3) return 0;
  double sum = 0;
  // The clipped loop's vertices, in order: each kept vertex, and a crossing point on each edge
  // that crosses the tangent plane; consecutive pairs make its edges
  bool have_first = false;
  Vec3 first{}, prev{};
  auto add = [&](const Vec3& v) {
    if (!have_first) {
      first = v;
      have_first = true;
    } else {
      Vec3 c = cross(v, prev);
      double len = std::sqrt(dot(c, c));
      if (len != 0) sum += std::atan2(len, dot(prev, v)) * dot(n, c) / len;
    }
    prev = v;
  };
  for (std::size_t i = 0; i < k; ++i) {
    const Vec3 &a = loop[i], &b = loop[(i + 1) % k];
    if (!clip) {
      add(a);
      continue;
    }
    double da = dot(n, a), db = dot(n, b);
    if (da >= 0) add(a);
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) {
      double t = da / (da - db);
      add({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
  }
  if (have_first) add(first);
  return sum;
}

} // namespace

double contour_form_factor_real(std::span<const Vec3> source, const Vec3& source_normal, const Vec3& p, const Vec3& n) {
  if (source.size() < 3 || source.size() > 8) throw std::invalid_argument("contour_form_factor_real: 3 to 8 vertices");
  if (dot(source_normal, sub(p, source[0])) <= 0) return 0; // behind the one-sided source
  std::array<Vec3, 8> r;
  for (std::size_t i = 0; i < source.size(); ++i) r[i] = sub(source[i], p);
  return std::max(0.0, loop_sum(std::span<const Vec3>(r.data(), source.size()), n) / (2 * std::numbers::pi));
}

StoredContour::StoredContour(std::vector<std::vector<Vec3>> loops, bool in_front) : m_in_front(in_front) {
  for (const std::vector<Vec3>& loop : loops) {
    m_start.push_back(m_r.size());
    m_r.insert(m_r.end(), loop.begin(), loop.end());
  }
  m_start.push_back(m_r.size());
}

StoredContour StoredContour::preclipped(std::vector<std::vector<Vec3>> loops) {
  StoredContour c(std::move(loops), true);
  c.m_preclipped = true;
  return c;
}

double StoredContour::form_factor(const Vec3& normal) const {
  if (!m_in_front) return 0;
  double len = std::sqrt(dot(normal, normal));
  if (len == 0) throw std::invalid_argument("StoredContour::form_factor: zero normal");
  Vec3 n{normal[0] / len, normal[1] / len, normal[2] / len};
  double sum = 0;
  for (std::size_t l = 0; l + 1 < m_start.size(); ++l)
    sum += loop_sum(std::span<const Vec3>(m_r.data() + m_start[l], m_start[l + 1] - m_start[l]), n, !m_preclipped);
  return std::max(0.0, sum / (2 * std::numbers::pi));
}

} // namespace penumbra
