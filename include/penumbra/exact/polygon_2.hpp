#pragma once
// Exact 2D polygon operations, backed by CGAL's exact kernel (Epeck) and Boolean set operations.
// CGAL stays inside src/exact/polygon_2.cpp: this header is all a caller sees.

#include "penumbra/exact/point.hpp"

#include <span>
#include <vector>

namespace penumbra {

/// Whether a closed polygon (vertices in order, no repeated closing vertex) is simple: no two
/// edges meet except consecutive ones at their shared vertex. A repeated vertex makes it non-simple.
/// Exact: yes (CGAL::Polygon_2::is_simple, a sweep: O(n log n)).
bool is_simple(std::span<const Point_2> polygon);

enum class BoundedSide { outside = -1, on_boundary = 0, inside = 1 };

/// Position of p relative to a simple polygon (either orientation).
/// Exact: yes. Degenerate: on_boundary when p lies on an edge or is a vertex. Cost: O(n).
BoundedSide bounded_side(std::span<const Point_2> polygon, const Point_2& p);

/// Area of the regularized intersection of two simple polygons (either orientation): positive
/// iff their interiors overlap. Touching along edges or at points gives 0.
/// Exact: yes (CGAL Boolean set operations on Epeck).
Rational intersection_area(std::span<const Point_2> a, std::span<const Point_2> b);

/// A polygon with holes in 2D: outer boundary counter-clockwise, holes clockwise, each loop without
/// a repeated closing vertex.
struct PolygonWithHoles_2 {
  std::vector<Point_2> outer;
  std::vector<std::vector<Point_2>> holes;
};

/// The regularized difference a \ (c_1 ∪ ... ∪ c_n): what is left of polygon a once every cutter
/// is removed. a is simple (either orientation); each cutter is a simple polygon (either
/// orientation) of non-zero area. The pieces come in CGAL's order, which is deterministic for the
/// same input. Parts of zero area (a cutter's edge along a's boundary) vanish.
/// Exact: yes (CGAL Boolean set operations on Epeck; cutters are joined first, then subtracted).
/// Cost: O((n + k) log n) for n input edges and k intersections; a few ms for tens of cutters.
std::vector<PolygonWithHoles_2> difference(std::span<const Point_2> a, const std::vector<std::vector<Point_2>>& cutters);

/// The convex hull of a point set, counter-clockwise, without collinear points.
/// Exact: yes (CGAL convex_hull_2 on Epeck). Cost: O(n log n).
std::vector<Point_2> convex_hull(std::span<const Point_2> points);

} // namespace penumbra
