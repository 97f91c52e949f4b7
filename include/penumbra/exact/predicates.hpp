#pragma once
// Orientation-type predicates on exact points. Each returns a sign, never a bool where a zero case
// exists (STYLE.md "Names").

#include "penumbra/exact/point.hpp"

#include <span>

namespace penumbra {

enum class Sign : int { negative = -1, zero = 0, positive = 1 };

inline Sign sign_of(const Rational& q) { return static_cast<Sign>(sgn(q) > 0 ? 1 : (sgn(q) < 0 ? -1 : 0)); }

/// Side of d relative to the plane through a, b, c: sign of det[b-a, c-a, d-a].
/// Positive when d lies on the side the counter-clockwise normal (b-a)x(c-a) points to.
/// Exact: degree 3. Degenerate: zero iff the four points are coplanar (or a, b, c collinear).
Sign orientation(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d);

/// Orientation of c relative to the directed line a->b in 2D: positive = left turn.
/// Exact: degree 2, filtered (interval arithmetic decides first; GMP only where it cannot).
/// Degenerate: zero iff collinear.
Sign orientation(const Point_2& a, const Point_2& b, const Point_2& c);

/// Whether a, b, c lie on one line (including coincident points).
/// Exact: degree 2 (cross product is zero).
bool collinear(const Point_3& a, const Point_3& b, const Point_3& c);

/// Twice the vector area of a closed polygon (Newell's formula: sum of p_i x p_{i+1}). For a planar
/// polygon its direction is the counter-clockwise normal and its length twice the area.
/// Exact: degree 2.
Vector_3 newell_normal(std::span<const Point_3> polygon);

/// Twice the signed area of a 2D polygon (positive when counter-clockwise). Exact: degree 2.
Rational signed_area_2x(std::span<const Point_2> polygon);
/// Its sign, exact, filtered as orientation is.
Sign area_sign(std::span<const Point_2> polygon);

/// Whether every turn of a simple 2D polygon is to one side or straight (a convex polygon,
/// collinear vertices allowed). Exact, filtered as orientation is.
bool weakly_convex(std::span<const Point_2> polygon);

/// Relation of a point to a closed segment that it is known to be collinear with.
enum class OnSegment { before, at_start, inside, at_end, after };

/// Position of c relative to the closed segment [a, b], assuming a, b, c collinear and a != b.
OnSegment locate_on_segment(const Point_3& a, const Point_3& b, const Point_3& c);

} // namespace penumbra
