#pragma once
// The exact point-to-polygon form factor by the contour formula of Baum, Rushmeier and Winget
// [BRW89], for a region of a source's plane given as boundary loops (a visible region is a polygon
// with holes). Geometry is exact (Rational); only the final sum is evaluated in Real (double) or, in
// contour_mpfr.hpp, in MPFR.
// Ref: paper sec. 4.2.1, Fig. 9; DESIGN.md sec. 3 (values layer), sec. 4 (tags), sec. 6 (one-sided).

#include "penumbra/exact/degeneracy.hpp"
#include "penumbra/exact/point.hpp"

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra {

struct Scene;
struct Polygon;

/// A region of a source polygon's plane: what the contour formula integrates over.
///
/// `normal` is the source's front direction (any positive multiple; Polygon::normal will do) and
/// `plane_point` any point of its plane. Each loop is a closed sequence of exact points on that plane
/// (no repeated closing vertex). Outer boundaries run counter-clockwise about `normal` (seen from the
/// front), holes clockwise, so the formula simply adds every loop; the loops of a polygon with holes
/// as CGAL gives them (outer CCW, holes CW) satisfy this. No loops means an empty region (F = 0).
struct Region3 {
  Point_3 plane_point;
  Vector_3 normal;
  std::vector<std::vector<Point_3>> loops;
};

/// The whole of a scene polygon as a one-loop region.
Region3 whole_polygon(const Scene& scene, const Polygon& polygon);

/// A small set of degeneracy tags (one bit per penumbra::Degeneracy), free of allocation.
class DegeneracySet {
public:
  DegeneracySet() = default;
  DegeneracySet(std::initializer_list<Degeneracy> ds) {
    for (Degeneracy d : ds) add(d);
  }
  void add(Degeneracy d) { m_bits = static_cast<std::uint16_t>(m_bits | bit(d)); }
  bool has(Degeneracy d) const { return (m_bits & bit(d)) != 0; }
  bool empty() const { return m_bits == 0; }
  /// The tags present, in enum order (deterministic).
  std::vector<Degeneracy> list() const;
  /// Add each tag present to a report's counts.
  void count_into(DegeneracyCounts& counts) const;
  friend bool operator==(const DegeneracySet&, const DegeneracySet&) = default;

private:
  static std::uint16_t bit(Degeneracy d) { return static_cast<std::uint16_t>(1u << static_cast<unsigned>(d)); }
  std::uint16_t m_bits = 0;
};

/// Where the receiver point lies relative to the source's plane and the region's edges.
/// Decided exactly. Only `in_front` can give a non-zero form factor.
enum class PointPosition {
  in_front,     ///< strictly on the front side of the source's plane: the formula applies
  behind,       ///< strictly behind: F = 0, the source emits from its front only (DESIGN.md sec. 6)
  in_plane,     ///< in the plane, on no edge's line: F = 0 (cos at the source is 0); point_on_source_plane
  on_edge_line, ///< in the plane, on the line of an edge, at no vertex: F = 0; + point_on_source_edge
  at_vertex,    ///< in the plane and equal to a loop vertex: F = 0; point_on_source_plane + point_on_source_edge
};

std::string_view to_string(PointPosition p);

/// The result of one contour evaluation in number type T.
template <class T>
struct ContourResult {
  T value{};     ///< the form factor, in [0, 1] up to evaluation rounding
  T magnitude{}; ///< Σ|term_i|/2π >= value: the sum's condition (see contour_form_factor)
  PointPosition position = PointPosition::in_front;
  DegeneracySet tags;   ///< point_on_source_plane, point_on_source_edge, grazing
  bool clipped = false; ///< the receiver's tangent plane cut the region (exactly)
};

/// Point-to-region form factor from the receiver point p with normal n (need not be unit) to the
/// region, by the contour formula
///     F = (1/2π) Σ_i γ_i N̂·(R_{i+1} × R_i)/|R_{i+1} × R_i|,   R_i = V_i - p,
/// summed over the edges of every loop, with γ_i = atan2(|R_i × R_{i+1}|, R_i·R_{i+1}) (accurate at
/// grazing angles, where acos of a dot product near ±1 is not).
///
/// One-sided both ways:
/// - the source emits from its front only: F = 0 unless p is strictly in front of its plane;
/// - the receiver receives on its front only: the loops are first clipped exactly (Rational) to the
///   closed half-space n·(X - p) >= 0, so a source straddling the receiver's plane is handled.
///
/// Exact: position, tags and clipping are exact; each R_i is formed exactly and rounded once
/// (to_real), so no cancellation happens in double when p is far from the origin. The sum is then
/// evaluated in double, cross products with fused multiply-adds. Bound (measured against MPFR-256
/// on random and grazing configurations, docs/formfactor.md):
///     |value - F| <= 8 u magnitude,  u = 2^-53
/// (magnitude <= 1 for a convex region, so <= 1e-15 there). An absolute bound: when F is much smaller than `magnitude`
/// (the terms cancel: p just off the source's plane, a small source far off the normal) the relative error is about u
/// magnitude / F. Degenerate (explicit rules, tagged):
/// - p in the source's plane: F = 0, point_on_source_plane; on an edge's line also
///   point_on_source_edge (an edge's line lies in the plane, so that is the only way p can meet it);
///   position says which (in_plane, on_edge_line, at_vertex).
/// - an edge with R_i × R_{i+1} = 0 (a zero-length edge) contributes 0.
/// - a region vertex exactly in the receiver's tangent plane (the sight line grazes the receiver):
///   tag grazing; the clip keeps the vertex, and F is continuous there.
/// Throws std::invalid_argument if n or region.normal is zero.
/// Cost: O(total loop vertices) exact operations, plus one atan2 per edge: about 5 µs for a quad,
/// nearly all of it GMP (docs/formfactor.md).
ContourResult<Real> contour_form_factor(const Region3& region, const Point_3& p, const Vector_3& n);

/// The same, for loops given without a Region3 (the view module's output, say).
ContourResult<Real> contour_form_factor(const Point_3& plane_point, const Vector_3& source_normal,
                                        std::span<const std::vector<Point_3>> loops, const Point_3& p,
                                        const Vector_3& n);

/// The one-sided limit of the form factor as the receiver point p = v + δu tends to v (δ -> 0+),
/// u pointing into the receiver (its interior near a boundary vertex v), the region being the
/// limit region (ExactViewer::limit_region). The contour formula is invariant under positive
/// scaling of each R_i, so the limit is the formula on the limit DIRECTIONS: V_i - v if V_i != v,
/// -u if V_i = v; an edge whose line passes through v with v strictly inside it (R_i, R_{i+1}
/// antiparallel) contributes γ = π with plane normal unit(u × (V_{i+1} - V_i)), since
/// (A - δu) × (B - δu) = -δ (A - B) × u when A × B = 0 (A = V_{i+1} - v, B = V_i - v); an edge on
/// a line through v with v outside it contributes 0 (γ -> 0). The receiver's clip is the closed
/// half-space n·(X - v) >= 0 (n·u = 0 when u lies in the receiver's plane; if n·u < 0, a loop lying
/// wholly in the tangent plane is kept, as the clip at v + δu keeps it for every δ).
/// - v strictly in front of the source: exactly contour_form_factor at v.
/// - v behind, or in the source's plane with u·source_normal <= 0: 0.
/// - v in the source's plane with u·source_normal > 0: the limit above, non-zero although
///   `position` is in_plane, on_edge_line or at_vertex (with their tags); if v is outside the
///   region's closed loops it is 0 up to rounding (the terms cancel: cos at the source tends to 0).
/// Exact: position, tags, clipping, every equality and collinearity (Rational); the sum in double,
/// each direction formed exactly and rounded once. Throws std::invalid_argument for a zero n,
/// source normal or u. Cost: contour_form_factor's.
ContourResult<Real> limit_form_factor(const Point_3& plane_point, const Vector_3& source_normal,
                                      std::span<const std::vector<Point_3>> loops, const Point_3& v, const Vector_3& n,
                                      const Vector_3& u);
ContourResult<Real> limit_form_factor(const Region3& region, const Point_3& v, const Vector_3& n, const Vector_3& u);

/// How form factor values are evaluated: `double` (mpfr_bits == 0) or MPFR with at least
/// `mpfr_bits` bits of precision (--precision mpfr:BITS).
struct Precision {
  unsigned mpfr_bits = 0;
  bool is_double() const { return mpfr_bits == 0; }
  friend bool operator==(const Precision&, const Precision&) = default;
};

/// Parse "double" or "mpfr:BITS" (BITS in [16, 100000]); nullopt for anything else.
std::optional<Precision> parse_precision(std::string_view text);

/// A form factor evaluated at a chosen precision, for the CLI and reports.
struct FormFactorValue {
  Real value = 0;                  ///< the value at the chosen precision, rounded to double
  Real difference_from_double = 0; ///< (value at the chosen precision) - (double evaluation); 0 for double
  std::string text;                ///< the value in decimal, all digits the precision carries
  PointPosition position = PointPosition::in_front;
  DegeneracySet tags;
  bool clipped = false;
};

/// contour_form_factor evaluated at `precision`; for MPFR also evaluated in double, and the
/// difference reported (DESIGN.md sec. 3: "the report states the difference"). The exact part
/// (position, clipping) is done once.
FormFactorValue form_factor(const Region3& region, const Point_3& p, const Vector_3& n, Precision precision);

} // namespace penumbra
