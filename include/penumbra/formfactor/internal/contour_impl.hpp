#pragma once
// The contour formula in two steps: an exact step (position, tags, clipping to the receiver's
// half-space, the vectors R_i = V_i - p) shared by every precision, and an evaluation step templated
// on the number type. Not API: contour.hpp and contour_mpfr.hpp are.

#include "penumbra/formfactor/contour.hpp"

#include <cmath>
#include <span>
#include <vector>

namespace penumbra::internal {

/// The exact part of a contour evaluation: every loop clipped to n·R >= 0, as vectors R_i = V_i - p.
struct PreparedContour {
  PointPosition position = PointPosition::in_front;
  DegeneracySet tags;
  bool clipped = false;
  std::vector<std::vector<Vector_3>> loops; ///< only the first `loop_count` are in use (storage is reused)
  std::size_t loop_count = 0;
  /// The loops hold a one-sided limit's directions (prepare_limit_contour), evaluated whatever the
  /// position says.
  bool limit_directions = false;
};

/// Fill `out` (reusing its storage). Throws std::invalid_argument for a zero normal.
/// Exact. Cost: O(total vertices) Rational operations.
void prepare_contour(const Point_3& plane_point, const Vector_3& source_normal,
                     std::span<const std::vector<Point_3>> loops, const Point_3& p, const Vector_3& n,
                     PreparedContour& out);

/// The one-sided limit as p = v + δu, δ -> 0+ (contour.hpp limit_form_factor): if v is strictly in
/// front, exactly prepare_contour at v; if v is in the source's plane and u·source_normal > 0, the
/// loops clipped to n·(X - v) >= 0, then each R_i replaced by its limit direction (-u where V_i = v,
/// and -u inserted inside an edge whose line passes through v with v strictly inside it), with
/// `limit_directions` set; otherwise nothing to evaluate. Throws std::invalid_argument for a zero
/// normal or u. Exact. Cost: O(total vertices) Rational operations.
void prepare_limit_contour(const Point_3& plane_point, const Vector_3& source_normal,
                           std::span<const std::vector<Point_3>> loops, const Point_3& v, const Vector_3& n,
                           const Vector_3& u, PreparedContour& out);

/// What the evaluation needs of a number type: the rounding of a Rational and π.
template <class T>
struct RealTraits;

template <>
struct RealTraits<double> {
  static double from_rational(const Rational& q) { return to_real(q); }
  static double pi() { return 3.141592653589793238462643383279502884; }
};

/// a*b - c*d. For double, Kahan's algorithm with fused multiply-adds: error within 1.5 ulp of the
/// result however much the two products cancel (Jeannerod, Louvet, Muller 2013).
template <class T>
inline T difference_of_products(const T& a, const T& b, const T& c, const T& d) {
  return T(a * b - c * d);
}

template <>
inline double difference_of_products<double>(const double& a, const double& b, const double& c, const double& d) {
  double w = c * d;
  double e = std::fma(-c, d, w);
  double f = std::fma(a, b, -w);
  return f + e;
}

/// The contour sum and the sum of its terms' magnitudes (both divided by 2π), which bounds its
/// rounding error: cancellation between the terms is what costs accuracy.
template <class T>
struct ContourSum {
  T value;
  T magnitude;
};

/// Σ over all edges of γ_i N̂·(R_{i+1} × R_i)/|R_{i+1} × R_i|, divided by 2π: the form factor of a
/// prepared contour (0 unless the point is in front of the source).
/// Exact: no; each R_i coordinate is rounded once from its exact value, then the arithmetic is T's.
template <class T>
ContourSum<T> evaluate_contour(const PreparedContour& c, const Vector_3& n) {
  using std::atan2;
  using std::sqrt;
  using Tr = RealTraits<T>;
  if ((c.position != PointPosition::in_front && !c.limit_directions) || c.loop_count == 0) return {T(0), T(0)};
  const T nx = Tr::from_rational(n.x), ny = Tr::from_rational(n.y), nz = Tr::from_rational(n.z);
  const T n_length = sqrt(T(nx * nx + ny * ny + nz * nz));
  T sum(0), magnitude(0);
  std::vector<T> r; // rounded R_i, 3 per vertex
  for (std::size_t l = 0; l < c.loop_count; ++l) {
    const std::vector<Vector_3>& loop = c.loops[l];
    const std::size_t m = loop.size();
    if (m < 2) continue;
    // Round each exact R_i once
    r.resize(3 * m);
    for (std::size_t i = 0; i < m; ++i) {
      r[3 * i] = Tr::from_rational(loop[i].x);
      r[3 * i + 1] = Tr::from_rational(loop[i].y);
      r[3 * i + 2] = Tr::from_rational(loop[i].z);
    }
    // Add each edge's angle, weighted by the cosine between N and the normal of the plane (p, edge)
    for (std::size_t i = 0; i < m; ++i) {
      const T* a = &r[3 * i];
      const T* b = &r[3 * ((i + 1) % m)];
      // g = R_{i+1} x R_i
      const T gx = difference_of_products(b[1], a[2], b[2], a[1]);
      const T gy = difference_of_products(b[2], a[0], b[0], a[2]);
      const T gz = difference_of_products(b[0], a[1], b[1], a[0]);
      const T g_length = sqrt(T(gx * gx + gy * gy + gz * gz));
      if (g_length == 0) continue; // zero-length edge (or p on its line): contributes 0
      const T ab = T(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
      const T gamma = atan2(g_length, ab);
      const T cosine = T(nx * gx + ny * gy + nz * gz) / g_length;
      const T term = T(gamma * cosine);
      sum += term;
      magnitude += term < 0 ? T(-term) : term;
    }
  }
  const T scale = T(2 * Tr::pi() * n_length);
  return {T(sum / scale), T(magnitude / scale)};
}

} // namespace penumbra::internal
