#pragma once
// The exact view of a source polygon from a point: the part of the source visible from P, as a
// polygon with holes on the source's plane, every vertex tagged with the stabbing line through P
// that generates it. This is the independent reference method (`--method exact`): blockers are
// clipped to the pyramid (P, source), projected centrally from P onto the source's plane, and their
// union is subtracted from the source with exact 2D Boolean operations. The skeleton (paper sec. 2)
// obtains the same regions faster; tests compare the two.
// Ref: paper sec. 4.2.1 (point-polygon links, Fig. 9), sec. 5.3 (view updates); DESIGN.md sec. 3, 4.

#include "penumbra/exact/degeneracy.hpp"
#include "penumbra/exact/point.hpp"
#include "penumbra/view/element.hpp"

#include <array>
#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace penumbra {

struct Scene;

/// A scene element that, with P, determines a stabbing line through a region vertex.
struct ViewGenerator {
  enum class Kind {
    source_vertex,  ///< vertex `index` of the source polygon
    source_edge,    ///< edge (index, index+1) of the source polygon
    blocker_vertex, ///< vertex `index` of polygon `polygon` (its projection from P)
    blocker_edge,   ///< edge (index, index+1) of polygon `polygon` (its projection from P)
    blocker_plane,  ///< polygon `polygon` crosses the source's plane: the line where they meet
  };
  Kind kind = Kind::source_vertex;
  int polygon = 0; ///< index into Scene::polygons
  int index = 0;   ///< vertex or edge index within that polygon (unused for blocker_plane)
  friend bool operator==(const ViewGenerator&, const ViewGenerator&) = default;
};

std::string_view to_string(ViewGenerator::Kind k);

/// What a region vertex is, by the stabbing line through P that generates it.
enum class RegionVertexKind {
  source_vertex,  ///< a vertex of the source, seen unoccluded
  blocker_vertex, ///< VV: the line through P and a blocker vertex, meeting the source's interior
  edge_crossing,  ///< VEE: the line through P and two edges (blocker-blocker or blocker-source)
  degenerate,     ///< several coincide at once (see tags): P and two vertices aligned, three edges, ...
};

std::string_view to_string(RegionVertexKind k);

struct RegionVertex {
  Point_3 point; ///< exact, on the source's plane
  RegionVertexKind kind = RegionVertexKind::source_vertex;
  std::vector<ViewGenerator> generators; ///< distinct elements, sorted by (kind, polygon, index)
  std::vector<Degeneracy> tags;          ///< for degenerate vertices: which coincidence (enum order)
};

/// Sort and deduplicate rv's generators, then set its kind and tags from what the stabbing line
/// meets: `vertices` distinct vertex positions, `edges` distinct edge lines and creases (including the
/// `plane_lines` lines where a blocker's plane crosses the source's). One vertex alone, or two edges
/// alone, is generic; anything else is degenerate: aligned_vertices (two or more vertices),
/// many_edges (three or more edges, no vertex), grazing (a vertex and an edge), touching (a plane
/// line). Shared by the exact viewer and the skeleton's point views.
void classify_region_vertex(RegionVertex& rv, std::size_t vertices, std::size_t edges, int plane_lines);

/// The visible part of a source from a point: loops on the source's plane, outer boundaries
/// counter-clockwise about the source's normal, holes clockwise (so the contour formula adds them).
struct VisibleRegion {
  int source = 0; ///< the source's polygon (source vertex and edge generators index the source element's points)
  Point_3 viewpoint;
  std::vector<std::vector<RegionVertex>> loops; ///< empty: nothing of the source is visible
  bool unoccluded = false;                      ///< no blocker removed anything: the region is the source
  int candidates = 0;                           ///< polygons the BVH returned
  int blockers = 0;                             ///< of those, polygons that cut the pyramid with area
  std::vector<int> blocker_polygons;            ///< those polygons, in increasing order

  /// The loops as bare points (what formfactor::contour_form_factor takes).
  std::vector<std::vector<Point_3>> point_loops() const;
  /// Twice the region's vector area (sum of the loops' Newell normals): along the source's normal,
  /// of length twice the visible area. Exact; compare regions exactly with it.
  Vector_3 vector_area_2x() const;
  /// The visible area, rounded (a square root of the exact squared length).
  Real area() const;
  std::size_t vertex_count() const;
  /// Count of each vertex kind, indexed by RegionVertexKind.
  std::array<int, 4> kind_counts() const;
  DegeneracyCounts degeneracies() const;
  /// Invariants: every vertex on the source plane, at least one generator, a kind consistent with
  /// its generators, loops of at least 3 vertices. Exact.
  bool is_valid(std::ostream* why = nullptr) const;
};

/// Where P lies relative to the source's plane: only `in_front` can see anything of its front.
enum class ViewpointSide { in_front, in_plane, behind };

/// Which rule gave a one-sided limit view (ExactViewer::limit_region; docs/design.md, "Gathering at
/// boundary vertices: one-sided limits").
enum class LimitRule {
  ordinary,        ///< v strictly in front of the source and in no blocker's closed polygon: the view from v
  touching,        ///< v strictly in front, in the closed polygon of some blockers: their shadows near v
  in_source_plane, ///< v in the source's plane and u strictly toward its front: sight lines along the plane
  away,            ///< v behind the source, or in its plane with u not strictly toward its front: empty
};

std::string_view to_string(LimitRule r);

/// The limit, as δ -> 0+, of the visible region of a source from v + δu.
struct LimitRegion {
  VisibleRegion region; ///< viewpoint v; blockers: those that removed something in the limit
  LimitRule rule = LimitRule::ordinary;
  std::vector<int> touching;    ///< blockers whose closed polygon contains v, in increasing order
  std::vector<Degeneracy> tags; ///< what made the limit differ from the view at v (enum order, distinct):
                                ///< touching (v on a blocker), grazing (a blocker seen edge-on in the limit
                                ///< too, or a zero-area shadow dropped), point_on_source_plane,
                                ///< point_on_source_edge (v on a source element edge's line)
};

/// How a blocker's cutters are formed; both give the same regions, exactly.
enum class ViewConstruction {
  /// A blocker wholly between P's plane parallel to the source and the source's plane is projected
  /// whole, and its triangles overlapping the source's hull are the cutters; others as below
  project_then_clip,
  /// Every blocker triangle clipped to the pyramid in 3D, then projected (the construction of
  /// paper sec. 4.2.1, Fig. 9; kept to check the default against)
  clip_then_project,
};

/// Builds exact views of a scene's polygons. Construction triangulates every polygon and builds a
/// bounding-volume hierarchy over them (once per scene); queries are then independent and const.
class ExactViewer {
public:
  explicit ExactViewer(const Scene& scene, ViewConstruction construction = ViewConstruction::project_then_clip);
  ~ExactViewer();
  ExactViewer(ExactViewer&&) noexcept;
  ExactViewer& operator=(ExactViewer&&) noexcept;

  /// The part of polygon `source` visible from p, blocked by every other polygon (occlusion is
  /// two-sided, DESIGN.md sec. 6). If p is not strictly in front of the source, the region is empty.
  /// Exact: every predicate and every region vertex. Explicit rules for degenerate cases:
  /// - a polygon coplanar with the source (a ceiling around a flush light) does not block: it meets
  ///   each sight line only at its end on the source;
  /// - a polygon whose plane contains p (the receiver's own polygon, a face seen edge-on) does not
  ///   block: its projection has no area;
  /// - a blocker touching the pyramid only along an edge or at a point removes nothing.
  /// Cost: a BVH query, then O(k) exact clipping for k candidate triangles and one exact Boolean
  /// difference (about a few ms for tens of blockers: the reference method, not the solver's).
  VisibleRegion visible_region(int source, const Point_3& p) const;
  /// The same for a source element (a triangle of a source's hierarchy, or a whole polygon), with
  /// the same rules: the reference for element views.
  VisibleRegion visible_region(const Element& source, const Point_3& p) const;
  /// The view of a source element blocked by the listed polygons only (the solver's view update,
  /// paper sec. 5.3: a complete blocker list of a link, ShaftCuller::blocker_list, gives the view
  /// from the whole scene). No BVH query; an empty list is the unoccluded fast path.
  VisibleRegion visible_region(const Element& source, const Point_3& p, std::span<const int> blockers) const;

  /// The one-sided limit, as δ -> 0+, of the region of `source` visible from v + δu, blocked by
  /// the listed polygons: what a receiver's interior sees at its boundary vertex v when u points
  /// into the receiver (the solver passes u = centroid of the receiver element - v). No numeric
  /// offset: every rule is an exact predicate at v (docs/design.md derives them).
  /// - v strictly in front of the source, in no listed polygon's closed region: the view from v.
  /// - v strictly in front, v in blocker B's closed polygon: B's shadow is the source points x
  ///   strictly beyond B's plane (away from u) with, for each edge of B through v, x on B's side of
  ///   the plane through that edge's line and u (the plane through the edge and v + δu, for every
  ///   δ); per triangle of B holding v, each a convex cutter. u in B's plane: no effect (edge-on).
  ///   Blockers not holding v are projected from v as in visible_region.
  /// - v in the source's plane, u·n_source <= 0: empty (rule away). u·n_source > 0: blockers
  ///   holding v as above; every other blocker triangle T with a vertex strictly in front that
  ///   meets the plane in a segment c removes {x : the open segment (v, x) crosses c}, dropped
  ///   (tag grazing) when c's line passes through v.
  /// Exact. Degenerate: see LimitRegion::tags. Throws std::invalid_argument if u is zero.
  /// Cost: visible_region's, plus O(t) exact clips of the source for t blocker triangles at v.
  LimitRegion limit_region(const Element& source, const Point_3& v, const Vector_3& u,
                           std::span<const int> blockers) const;
  /// The same, blocked by every polygon the BVH returns around the source and v (the reference).
  LimitRegion limit_region(const Element& source, const Point_3& v, const Vector_3& u) const;

  ViewpointSide side(int source, const Point_3& p) const;
  const Scene& scene() const;

private:
  VisibleRegion view(const Element& source, const Point_3& p, std::optional<std::span<const int>> blockers) const;
  LimitRegion limit(const Element& source, const Point_3& v, const Vector_3& u,
                    std::optional<std::span<const int>> blockers) const;
  std::vector<int> candidates(const Element& source, const Point_3& p,
                              std::optional<std::span<const int>> blockers) const;
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

} // namespace penumbra
