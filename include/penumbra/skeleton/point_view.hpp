#pragma once
// The view of every polygon from one point, read from that point's part of the Visibility Skeleton:
// the EV arcs through the point (lines through it meeting an edge, paper sec. 2, [DDP97]) and their
// end nodes (VV: the point and a vertex; VEE: the point and two edges), stored per polygon as in
// DDP98's vertex -> polygon links (paper sec. 2.1, sec. 4.2.1: "the arcs of the skeleton stored in
// the point-polygon link"). Built lazily, for one point on request, as the solver asks for it.
//
// How (docs/design.md, "Views from the skeleton"): every plane through the point and a scene edge
// is one swath plane. Its pencil of lines is split at the directions of the vertices in the plane and
// of the points where other edges pierce it (the candidate nodes); between two consecutive
// directions, inside an edge's span, one exact line (their sum) is traced. For each side of the
// plane the trace says which polygons lines just on that side reach first (the limit, decided by
// exact first-order keys); a polygon reached on one side only has that arc on its boundary. Geometry
// is computed only on single lines, exactly, as the paper requires; nothing is clipped.
//
// Polygons whose interiors cross (interpenetrating geometry) meet along creases; creases are edges
// for this purpose (their lines and end points are nodes), so views behind a crossing are exact too.

#include "penumbra/exact/point.hpp"
#include "penumbra/skeleton/predicates_mode.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"
#include "penumbra/view/visible_region.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <vector>

namespace penumbra {

/// A segment where the interiors of two polygons cross (not an edge of either).
struct Crease {
  Point_3 a, b;
  std::array<int, 2> polygons{};
};

/// An EV arc of a point: the lines through the point, in the plane with normal `plane_normal`,
/// between the node directions `from` and `to` (counter-clockwise about plane_normal, less than a
/// half turn apart), meeting the edges in `edges` that lie in that plane.
struct PointViewArc {
  Vector_3 plane_normal;
  Vector_3 from, to;
  std::vector<int> edges; ///< skeleton edge indices (>= 0) and creases (-1 - crease index)
  /// The polygons lines just on each side reach first (index 0: the -plane_normal side, 1: the +
  /// side), sorted; several when they are reached at the same point (coplanar polygons); empty: none.
  std::array<std::vector<int>, 2> extremities;
};

/// One point's part of the skeleton.
struct PointView {
  Point_3 viewpoint;
  std::vector<PointViewArc> arcs; ///< only arcs that bound some polygon's visible region
  /// Per polygon Q (the balanced tree keyed by Q of sec. 2.1): the arcs bounding Q's visible region,
  /// each with the side (0 or 1, as in `extremities`) on which Q is seen.
  std::map<int, std::vector<std::pair<int, int>>> arcs_of;
  std::size_t planes = 0, lines_traced = 0; ///< swath planes examined, exact lines traced
  /// Inexact predicates only: traced lines found through a vertex, or along a face's side with the
  /// face edge-on (impossible exactly: each is a node the predicates missed); the contact is dropped.
  std::size_t inconsistencies = 0;
};

/// A directed segment of a region's boundary.
struct ChainSegment {
  Point_3 a, b;
  friend bool operator==(const ChainSegment&, const ChainSegment&) = default;
};

/// The boundary of a region as a canonical 1-chain: segments on one line merged, opposite ones
/// cancelled, sorted. Two regions of a plane are the same set (up to measure zero) exactly when their
/// canonical chains are equal. Exact.
std::vector<ChainSegment> canonical_chain(const std::vector<ChainSegment>& segments);
std::vector<ChainSegment> canonical_chain(const std::vector<std::vector<Point_3>>& loops);


class PointViewer {
public:
  /// Precondition: `scene` outlives the viewer. Finds the creases (O(F^2) exact plane-pair tests
  /// after a box test).
  explicit PointViewer(const SkeletonScene& scene, Predicates predicates = Predicates::exact);

  const SkeletonScene& skeleton_scene() const { return *m_scene; }
  const std::vector<Crease>& creases() const { return m_creases; }

  /// The point's arcs and its per-polygon links. Exact. Cost: O(E (V + E)) exact tests for the
  /// candidate nodes of the E swath planes, then one exact trace (BVH candidates) per arc candidate.
  PointView view(const Point_3& p) const;

  /// The visible part of polygon `source` from the view's point, read from its arcs: loops on the
  /// source's plane (outer counter-clockwise about its normal, holes clockwise), every vertex tagged
  /// with the stabbing line that generates it, as view/visible_region.hpp defines them. Empty unless
  /// the point is strictly in front of the source (one-sided, like ExactViewer).
  /// Throws std::logic_error if the arcs do not close into loops (a broken invariant).
  VisibleRegion visible_region(const PointView& view, int source) const;
  VisibleRegion visible_region(int source, const Point_3& p) const { return visible_region(view(p), source); }

private:
  struct Trace; // one view's work, in steps
  struct Segment {
    Point_3 a, b;
    std::vector<int> faces;
    int id = 0; ///< skeleton edge index, or -1 - crease index
  };
  const SkeletonScene* m_scene;
  Predicates m_predicates;
  std::vector<Crease> m_creases;
  std::vector<Segment> m_segments; ///< edges, then creases
  std::vector<Point_3> m_points;   ///< scene vertices, then crease end points
  /// The same rounded to double, for filters that decide a sign only when rounding cannot change it
  std::vector<std::array<double, 3>> m_points_d, m_vertices_d;
  std::vector<std::array<std::array<double, 3>, 2>> m_segments_d;
  /// The segments' end points' enclosures, for the interval filters
  std::vector<std::array<IntervalVector_3, 2>> m_segments_iv;
};

} // namespace penumbra
