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

} // namespace

double contour_form_factor_real(std::span<const Vec3> source, const Vec3& source_normal, const Vec3& p, const Vec3& n) {
  if (source.size() < 3 || source.size() > 8) throw std::invalid_argument("contour_form_factor_real: 3 to 8 vertices");
  if (dot(source_normal, sub(p, source[0])) <= 0) return 0; // behind the one-sided source

  // Vectors to the vertices, clipped to the receiver's front half-space n·R >= 0
  std::array<Vec3, 16> r;
  std::size_t m = 0;
  std::size_t k = source.size();
  for (std::size_t i = 0; i < k; ++i) {
    Vec3 a = sub(source[i], p), b = sub(source[(i + 1) % k], p);
    double da = dot(n, a), db = dot(n, b);
    if (da >= 0) r[m++] = a;
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) {
      double t = da / (da - db);
      r[m++] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
    }
  }
  if (m < 3) return 0;

  // Σ γ_i n·(R_{i+1} × R_i)/|R_{i+1} × R_i|, γ_i = atan2(|R_i × R_{i+1}|, R_i·R_{i+1})
  double sum = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3& a = r[i];
    const Vec3& b = r[(i + 1) % m];
    Vec3 c = cross(b, a);
    double len = std::sqrt(dot(c, c));
    if (len == 0) continue;
    sum += std::atan2(len, dot(a, b)) * dot(n, c) / len;
  }
  return std::max(0.0, sum / (2 * std::numbers::pi));
}

} // namespace penumbra
