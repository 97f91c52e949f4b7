#pragma once
// The contour formula on floating-point geometry, for the baseline solver (hsa91), whose elements
// are not exact views: the same formula as contour.hpp, with R_i formed in double. Not exact; its
// agreement with the exact evaluation is tested (tests/formfactor/test_contour_real.cpp).
// Ref: [BRW89]; paper sec. 4.2.1, Fig. 9.

#include <array>
#include <span>

namespace penumbra {

using Vec3 = std::array<double, 3>;

/// Point-to-polygon form factor from p with unit normal n to the convex polygon `source` (vertices
/// counter-clockwise about its unit normal `source_normal`), one-sided both ways: 0 unless p is in
/// front of the source's plane; the part of the source behind p's tangent plane is clipped away.
/// At most 8 source vertices. Cost: about 20 ns a vertex.
double contour_form_factor_real(std::span<const Vec3> source, const Vec3& source_normal, const Vec3& p, const Vec3& n);

} // namespace penumbra
