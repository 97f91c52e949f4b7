#pragma once
// The contour formula on floating-point geometry, for the baseline solver (hsa91), whose elements
// are not exact views: the same formula as contour.hpp, with R_i formed in double. Not exact; its
// agreement with the exact evaluation is tested (tests/formfactor/test_contour_real.cpp).
// Ref: [BRW89]; paper sec. 4.2.1, Fig. 9.

#include <array>
#include <span>
#include <vector>

namespace penumbra {

using Vec3 = std::array<double, 3>;

/// Point-to-polygon form factor from p with unit normal n to the convex polygon `source` (vertices
/// counter-clockwise about its unit normal `source_normal`), one-sided both ways: 0 unless p is in
/// front of the source's plane; the part of the source behind p's tangent plane is clipped away.
/// At most 8 source vertices. Cost: about 20 ns a vertex.
double contour_form_factor_real(std::span<const Vec3> source, const Vec3& source_normal, const Vec3& p, const Vec3& n);

/// A region's contour seen from one point, cached in double for the form factors the solver asks
/// of a stored view (paper sec. 5.3: gathering at a vertex): each R_i = V_i - p formed exactly and
/// rounded once, by the caller. The region's geometry stays exact in the view; this holds numbers
/// only. The sum is the contour formula's (contour.hpp), the receiver's tangent-plane clip in
/// double. Cost: about 20 ns a vertex, no allocation per query.
class StoredContour {
public:
  StoredContour() = default;
  /// `loops`: each loop's R_i in order (outer loops counter-clockwise about the source's normal,
  /// holes clockwise, as VisibleRegion gives them); `in_front`: p strictly in front of the source.
  StoredContour(std::vector<std::vector<Vec3>> loops, bool in_front);
  /// A one-sided limit's contour at a vertex in the source's plane (store_limit_contour): each
  /// loop's limit directions, already clipped exactly to the front of the receiver normal it was
  /// built for. form_factor(n) must be given that normal (any positive multiple) and sums the loops
  /// as they are: clipping again in double would cut the edges that pass through the viewpoint.
  static StoredContour preclipped(std::vector<std::vector<Vec3>> loops);
  /// F from the viewpoint with normal n (any length, not zero) to the region.
  double form_factor(const Vec3& n) const;
  std::size_t vertex_count() const { return m_r.size(); }

private:
  std::vector<Vec3> m_r;            ///< every loop's vectors, one after the other
  std::vector<std::size_t> m_start; ///< where each loop starts in m_r, plus the end
  bool m_in_front = false;
  bool m_preclipped = false; ///< the loops are a limit's directions, clipped at construction
};

} // namespace penumbra
