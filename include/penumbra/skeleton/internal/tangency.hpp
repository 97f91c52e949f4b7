#pragma once
// Exact tangency (silhouette) tests of the Visibility Skeleton (paper sec. 2, DDP97 sec. 3): a line
// through a vertex, or meeting an edge at an interior point, is a generator only if it does not
// locally cross the sheet of faces there.

#include "penumbra/exact/quadratic_number.hpp"
#include "penumbra/skeleton/internal/exact3.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"

#include <string_view>

namespace penumbra {

enum class Tangency {
  crossing, ///< the line passes from one side of the local sheet to the other: blocked there
  tangent,  ///< the line touches the sheet only there
  grazing,  ///< tangent as a limit: the line lies in the plane of a face at the contact (Degenerate)
};

std::string_view to_string(Tangency t);

/// Tangency of the line through vertex v with direction d (either orientation).
/// Rule: open fans never separate (a thin polygon's vertex is always touched); a closed convex
/// fan is crossed iff d or -d points strictly into its cone; a closed flat fan iff d leaves its
/// plane; a closed non-convex fan (saddle) iff the half circle from d to -d through a generic
/// direction crosses it an odd number of times. A line in the plane of a fan's face is decided as
/// the limit of lines off that plane (grazing), and a non-convex fan is then taken as not crossed.
/// Polygons that pass through the vertex without having it as a vertex (touching) are not part of
/// the fan: the line trace sees them as faces met at that point.
/// Exact: signs of dot products of degree 3 (rational d) or in QuadraticNumber.
Tangency vertex_tangency(const SkeletonScene& scene, int v, const Vector_3& d);
Tangency vertex_tangency(const SkeletonScene& scene, int v, const QuadraticVector_3& d);
/// Inexact mode: the same rule with the line's signs in double (fan classification stays exact).
Tangency vertex_tangency(const SkeletonScene& scene, int v, const internal::Double3& d);

/// Tangency of a line with direction d meeting edge e at an interior point: crossing iff two of
/// e's faces lie strictly on opposite sides of the plane through the line and e; grazing iff the
/// line lies in the plane of one of e's faces (and is not crossing); tangent otherwise. A boundary
/// edge of a thin polygon is tangent whenever the line leaves the polygon's plane.
/// Precondition: d is not parallel to e. Exact.
Tangency edge_tangency(const SkeletonScene& scene, int e, const Vector_3& d);

Tangency edge_tangency(const SkeletonScene& scene, int e, const QuadraticVector_3& d);
Tangency edge_tangency(const SkeletonScene& scene, int e, const internal::Double3& d);

/// Landing (line_trace.hpp): whether the ray from a crossing vertex or edge in direction d runs in
/// the free space in front of the objects there, so that a free segment may end at that contact.
/// Each closed sheet is asked once: a flat one needs d strictly in front of its plane; a convex
/// object corner (the cone K behind every face) needs d strictly outside K, in front of some face;
/// any other sheet (a room's corner seen from inside, a saddle, faces oriented inconsistently)
/// needs d strictly in front of all its faces. An edge's faces form one sheet, or at an edge of
/// more faces (objects touching along it) one wedge per object with two faces there; an object's
/// single face there is the side of a thin polygon and never blocks. Precondition: the line is
/// crossing there (where one sheet is crossed, as at a lone corner, the rules agree with "in front
/// of every face"). Exact.
bool lands_from(const SkeletonScene& scene, int v_or_e, bool is_vertex, const Vector_3& d);
bool lands_from(const SkeletonScene& scene, int v_or_e, bool is_vertex, const QuadraticVector_3& d);
bool lands_from(const SkeletonScene& scene, int v_or_e, bool is_vertex, const internal::Double3& d);

} // namespace penumbra
