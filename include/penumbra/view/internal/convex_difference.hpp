#pragma once
// The last step of an exact view (paper sec. 4.2.1, 5.3): the source element minus the union of
// its blockers' projections, in the source's 2D frame. Every cutter is convex (a blocker triangle
// clipped to the pyramid), so the difference needs no general Boolean operation: each convex piece
// of what is left is cut by the cutter's edge lines and the pieces outside it are kept; the pieces'
// edges then form a 1-chain whose interior edges cancel, and what remains is walked into loops.
// Exact (rational constructions, interval-filtered signs), with the regularized semantics of a
// Boolean difference: zero-width gaps and slivers leave nothing. The general Boolean difference
// (exact/polygon_2.hpp, CGAL) is the independent check.

#include "penumbra/exact/point.hpp"

#include <vector>

namespace penumbra::internal {

/// The closure of (∪ source_pieces) minus the union of `cutters`, as boundary loops with the region
/// on their left: outer boundaries counter-clockwise, holes clockwise. source_pieces: convex
/// polygons with disjoint interiors (a convex source, or the triangles of a non-convex one);
/// cutters: convex polygons. Either orientation, repeated and collinear points allowed; pieces or
/// cutters of zero area add or remove nothing. In the loops, collinear vertices are merged (a vertex
/// is where the boundary turns, where two loops touch, or an input vertex on a straight stretch).
/// Where the boundary touches itself at a point, a hole stays a loop of its own and two parts of
/// the region touching there are one loop, as CGAL's Boolean operations give them.
/// Cost: O(k) exact splits of each piece a cutter overlaps (k the cutter's sides), after interval
/// box and separating-edge tests, then one exact pass over the pieces' edges.
std::vector<std::vector<Point_2>> subtract_convex(const std::vector<std::vector<Point_2>>& source_pieces,
                                                  const std::vector<std::vector<Point_2>>& cutters);

} // namespace penumbra::internal
