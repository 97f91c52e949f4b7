#pragma once
// The maximal free segment along a candidate stabbing line (paper sec. 2: "the nodes are determined
// with a ray-casting operation"; sec. 2.2: grazing contacts detected by a modified point-in-polygon
// test). Exact: every face the BVH proposes is decided by exact plane and point-in-polygon signs.

#include "penumbra/skeleton/internal/exact3.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace penumbra {

/// The line p + t·d, t real, with coordinates in N (Rational or QuadraticNumber).
template <class N>
struct TraceLine {
  typename internal::Exact3<N>::Point p;
  typename internal::Exact3<N>::Vector d; ///< never zero
};

/// What the line meets along the free segment through its generators.
template <class N>
struct TraceResult {
  /// A face is crossed at an interior point, or the sheet is crossed at a vertex or an edge, at a
  /// parameter of the closed generator span [span_lo, span_hi]: the generators do not see each other.
  /// Except at an end of a span of positive length where the span's side leaves the block to the
  /// front of every face making it (the line enters the object, or lands on a face, at a generator):
  /// the free segment then ends at that generator.
  bool blocked = false;
  /// Ends of the maximal free segment containing the span (nullopt: it runs to infinity).
  std::optional<N> lo, hi;
  /// The polygon hit at each end, -1 for null (at infinity). Where several polygons are hit at the
  /// same point (a crossing at an edge or vertex), the first by SkeletonScene::face_rank.
  int extremity_lo = -1, extremity_hi = -1;
  /// Tangent contacts strictly inside the free segment, and the contacts at its ends: vertices the
  /// line passes through; edges it meets at an interior point, not lying in the plane of one of
  /// their faces (those are part of a face-plane constraint and listed only as in_plane_edges);
  /// faces whose plane holds the line and that the line meets inside the free segment. All sorted.
  std::vector<int> vertices, edges, in_plane_edges, plane_faces;
  /// Parameters of `vertices` and `edges` contacts (same order).
  std::vector<N> vertex_t, edge_t;
  /// Some vertex contact is tangent only as a limit (grazing).
  bool grazing_vertex = false;
  /// The free segment ends at a vertex or edge contact (listed among `vertices` or `edges`, with
  /// the end's parameter): a generator at that extremity.
  bool lo_at_generator = false, hi_at_generator = false;
  /// Candidate faces, and those the interval filter left to the exact test (equal without it).
  std::uint32_t filtered_faces = 0, exact_faces = 0;
};

/// Trace the line through the scene and find the free segment containing [span_lo, span_hi].
/// Faces whose plane holds the line never block (grazing, paper sec. 2.2); faces crossed at an
/// interior point block; contacts with a vertex or edge block iff the sheet is crossed there
/// (tangency.hpp). With use_bvh the faces tested are those faces_near_line() proposes, each first
/// through an interval filter that decides the faces certainly missed or crossed (the exact test
/// only where a sign is uncertain or zero); otherwise all faces, exactly, without the filter (the
/// independent reference in tests).
/// Precondition: span_lo <= span_hi; `ref0`, `ref1` are two points of the line (doubles) well
/// apart, used only to query the BVH. Cost: O(log F + k) candidate faces, each O(its vertices).
template <class N>
TraceResult<N> trace_line(const SkeletonScene& scene, const TraceLine<N>& line, const N& span_lo, const N& span_hi,
                          const std::array<double, 3>& ref0, const std::array<double, 3>& ref1, bool use_bvh);

extern template TraceResult<Rational> trace_line(const SkeletonScene&, const TraceLine<Rational>&, const Rational&,
                                                 const Rational&, const std::array<double, 3>&,
                                                 const std::array<double, 3>&, bool);
/// Inexact mode: every sign of the trace in double from rounded coordinates.
extern template TraceResult<double> trace_line(const SkeletonScene&, const TraceLine<double>&, const double&,
                                               const double&, const std::array<double, 3>&,
                                               const std::array<double, 3>&, bool);
extern template TraceResult<QuadraticNumber> trace_line(const SkeletonScene&, const TraceLine<QuadraticNumber>&,
                                                        const QuadraticNumber&, const QuadraticNumber&,
                                                        const std::array<double, 3>&, const std::array<double, 3>&,
                                                        bool);

} // namespace penumbra

namespace penumbra::internal {

/// What the interval filter decides about a candidate face.
enum class FaceFilter {
  miss,   ///< certainly not met (parallel off its plane, or crossing its plane outside it)
  blocks, ///< certainly crossed inside, strictly within the span: the line is blocked
  below,  ///< certainly crossed inside, strictly before the span
  above,  ///< certainly crossed inside, strictly after the span
  unsure, ///< some sign is uncertain or zero (a contact, a degeneracy): decided exactly
};

struct FilteredFace {
  FaceFilter kind = FaceFilter::unsure;
  Interval t;        ///< an enclosure of the crossing's parameter, when has_t
  bool has_t = false; ///< the line certainly crosses the plane (also when unsure: inside or not is undecided)
};

/// The exact face test of trace_line evaluated in interval arithmetic for the line p + t d: the same
/// signs in the same order, so every certain outcome is the exact one; blocks, below and above
/// place the crossing relative to the span [span_lo, span_hi]. No allocation.
FilteredFace filter_face(const SkeletonScene& s, int f, const IntervalVector_3& p, const IntervalVector_3& d,
                         const Interval& span_lo, const Interval& span_hi);

} // namespace penumbra::internal

namespace penumbra {

/// For a line lying in the plane of face f: the smallest and largest parameter of its common points
/// with the closed face (the hull of the contact; exact for convex faces), or nullopt if it misses.
/// Precondition: the line lies in the face's plane. Exact.
template <class N>
std::optional<std::pair<N, N>> in_plane_extent(const SkeletonScene& scene, int f, const TraceLine<N>& line);

extern template std::optional<std::pair<Rational, Rational>> in_plane_extent(const SkeletonScene&, int,
                                                                             const TraceLine<Rational>&);
extern template std::optional<std::pair<QuadraticNumber, QuadraticNumber>>
in_plane_extent(const SkeletonScene&, int, const TraceLine<QuadraticNumber>&);

} // namespace penumbra
