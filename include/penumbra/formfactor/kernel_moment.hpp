#pragma once
// Where the point-to-polygon kernel puts its weight: the centroid of a region weighted by the
// differential form factor K(x, y) = cos θx cos θy / (π r²) seen from x. A gather that takes a
// source element's radiosity as its area mean is wrong to first order when the radiosity varies
// over the element and the kernel favours one side of it (a ceiling point above a floor lit in the
// middle sees the bright middle more than the mean says); B(centroid) of the linear part is right
// to first order (paper sec. 4.2.1 gathers B of the element; this is its correction). Numerical
// quadrature in double, adaptive toward x: a transcendental quantity, never fed to a predicate.

#include "penumbra/formfactor/contour_real.hpp"

#include <optional>
#include <span>
#include <vector>

namespace penumbra {

/// The kernel-weighted centroid ∫ K y dA / ∫ K dA over the region (loops counter-clockwise about
/// the unit source normal, holes clockwise: each loop is fanned into signed triangles), seen from x
/// with unit normal n. K is clipped to the front of x's tangent plane. Empty if the region has no
/// weight (x in or behind the source's plane, nothing in front of x, no loops).
/// Cost: a 3-point rule on each fan triangle, split into four where it is large against its
/// distance from x, at most 6 levels (about 10 evaluations a triangle far away, a few hundred next
/// to x).
std::optional<Vec3> kernel_centroid(std::span<const std::vector<Vec3>> loops, const Vec3& source_normal, const Vec3& x,
                                    const Vec3& n);

} // namespace penumbra
