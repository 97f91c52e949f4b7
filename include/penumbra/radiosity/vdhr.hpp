#pragma once
// The paper's solver: visibility-driven hierarchical radiosity (paper sec. 3-5, 6.1, Fig. 7, 12, 14).
//
// Every scene polygon carries a hierarchy of constrained Delaunay triangulations (mesh module);
// radiosity lives at its vertices and is linear over its leaves. Light is gathered AT VERTICES with
// exact point-to-element form factors: the exact view of each source element from the vertex
// (view module, from the complete blocker list of the polygon-polygon link it belongs to), then the
// contour formula on the stored view. Polygon-polygon links (receiver node, source node) carry the
// blocker list and the refinement decisions; a vertex gathers, for each source polygon linked to
// the leaves around it, from the finest tiling of that source the links there ask for.
//
//   computeCoarseLighting  gather + pull at the original vertices, `coarse_passes` times
//   while not converged:   refine links (perceptual oracle, sec. 6.1, 6.3): receiver refinement
//                          subdivides the receiver node (regular grid, sec. 6.2), source
//                          refinement links the receiver to the source's children
//                          gather at every vertex, pull (Fig. 12)
//
// The visibility oracle (sec. 6.3, Fig. 23) reads the skeleton's events between the link's two
// polygons (skeleton/events.hpp): a link is refined for visibility where an event of a blocker in
// its complete list crosses the receiver node and its estimated shadow ΔB is visible. Subdivision
// is regular in the first two iterations; from the third a node crossed by visible events is cut
// along the highest-ranked of them, inserted exactly as constrained segments (sec. 6.2, Fig. 22).
// A vertex on an event has provenance `event` and the event's generators, coded as
// radiosity/internal/event_oracle.hpp's GeneratorCode says (contacts: the touching polygon's number,
// coded `polygon`).

#include "penumbra/exact/degeneracy.hpp"
#include "penumbra/io/report.hpp"
#include "penumbra/mesh/hierarchical_triangulation.hpp"
#include "penumbra/radiosity/solution.hpp"
#include "penumbra/radiosity/tone_map.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

struct VdhrOptions {
  double eps = 0.02;        ///< ε_percep: visible difference, as a fraction of the display's maximum (paper sec. 6.1)
  double min_area = 1e-4;   ///< smallest element, as a fraction of the scene's total area
  double tolerance = 1e-3;  ///< stop when no vertex's radiosity changes by more than this · max ρH (reflected)
  int max_iterations = 30;  ///< refinement iterations after the coarse lighting (0: coarse lighting only)
  int coarse_passes = 3;    ///< gather/pull passes at the original vertices (paper sec. 4.1)
  int threads = 2;
  /// 0: exact views. N > 0: a link with a non-empty blocker list gets N shadow rays per (vertex,
  /// source element) instead of its exact view (`--ff rays:N`, to measure what exactness buys);
  /// unoccluded links keep their exact contour, as hsa91's shaft culling does.
  int ff_rays = 0;
  std::uint64_t seed = 1;   ///< of the rays: each (vertex, source, element) draws from its own stream
  /// 0: form factors in double. BITS > 0: each exact view's form factor evaluated in MPFR at BITS
  /// bits (`--precision mpfr:BITS`) and rounded once to double for the gather; the largest
  /// difference from the double evaluation is reported.
  unsigned mpfr_bits = 0;
  /// `--predicates inexact`: the floating-point geometry mode, to measure what exactness costs and
  /// buys (DESIGN.md sec. 3). The skeleton's nodes are traced in double, and a link with a
  /// non-empty blocker list gets its views from DoubleViewer (clipping, projection and the
  /// subtraction in double; a boundary vertex steps 2^-15 of the scene's size along u, as with
  /// rays); a view that rounding breaks (a clipped point in the viewpoint's plane) falls back to
  /// the exact view and is counted. Meshes, blocker lists and unoccluded views stay exact.
  bool inexact = false;
  /// Insert the maxima of the sources' unoccluded radiosity on the receivers before the first
  /// refinement (paper sec. 6.2.1); `--no-maxima` turns it off, to show what it buys.
  bool maxima = true;
  /// Cut receivers along the visible events from the third iteration (paper sec. 6.2);
  /// `--no-discontinuities` keeps every subdivision regular (the oracle still reads the events).
  bool discontinuities = true;
  ToneMapOptions tone;      ///< Ward's operator for the perceptual oracle
};

/// One mesh vertex as the solver left it, in the solver's doubles (the PLY has float32).
struct VdhrVertex {
  int polygon = 0;          ///< index into Scene::polygons
  VertexId id = 0;          ///< in that polygon's hierarchy
  Point_3 position;         ///< exact
  Provenance provenance;
  Rgb radiosity{};          ///< B = E + ρ H
  Rgb irradiance{};         ///< H, gathered
  double form_factor_sum = 0; ///< Σ over every gathered source element of F(v, element)
  std::size_t sources = 0;  ///< source elements gathered from
};

/// A leaf triangle of the final mesh, exactly: its polygon and corners (indices into VdhrResult::vertices).
struct VdhrLeaf {
  int polygon = 0;
  std::array<std::size_t, 3> corners{};
};

/// A constrained segment of a polygon's mesh (a contact or a discontinuity piece), exact, in 3D.
struct VdhrConstraint {
  int polygon = 0;
  Point_3 a, b;
  Provenance provenance;
};

struct VdhrStats {
  int iterations = 0;
  bool converged = false;
  std::string stop_reason;
  double last_change = 0;
  std::uint64_t vertices = 0, leaves = 0;
  std::uint64_t polygon_polygon_links = 0, point_polygon_links = 0;
  std::uint64_t views = 0, views_unoccluded = 0, view_vertices = 0;
  /// Over the exact views: the polygons of their blocker lists looked at, and those that removed
  /// something from the source (the rest lie outside the view's pyramid or behind the source)
  std::uint64_t view_candidates = 0, view_blockers = 0;
  std::uint64_t views_by_rays = 0, rays = 0; ///< --ff rays:N: the (vertex, element) pairs estimated by rays, and the rays cast
  std::uint64_t views_mpfr = 0;        ///< --precision mpfr: views whose form factor MPFR evaluated
  std::uint64_t views_double_only = 0; ///< --precision mpfr: limit views in the source's plane, double only
  double mpfr_max_difference = 0;      ///< the largest |F_mpfr - F_double| over those views
  std::uint64_t views_inexact = 0;        ///< --predicates inexact: views computed in double
  std::uint64_t views_inexact_failed = 0; ///< of those, views rounding broke (the exact view stood in)
  std::uint64_t receiver_refinements = 0, source_refinements = 0;
  std::uint64_t pairs_facing = 0, pairs_facing_away = 0, pairs_unoccluded = 0, pairs_maybe_occluded = 0;
  std::uint64_t pairs_hidden = 0;   ///< facing pairs the skeleton's pair query rules out (no link)
  std::uint64_t maxima = 0;         ///< light maxima inserted as vertices (provenance maximum)
  std::uint64_t event_pairs = 0;        ///< (source, receiver) polygon pairs whose events the oracle read
  std::uint64_t event_pairs_failed = 0; ///< of those, pairs the event finder failed on (refined wherever something may block)
  std::uint64_t discontinuity_segments = 0;             ///< event pieces inserted as constrained segments
  std::uint64_t coincident_discontinuity_segments = 0;  ///< of those, pieces of events with several generator sets
  std::uint64_t discontinuity_segments_skipped = 0;     ///< pieces the mesh refused (not inside the node)
  std::uint64_t skeleton_nodes = 0; ///< nodes of the Visibility Skeleton the pair query read
  std::uint64_t pairs_black_receiver = 0; ///< ordered pairs skipped: the receiver reflects nothing (Kd = 0)
  std::uint64_t contact_segments = 0;     ///< contact segments and flush outlines made mesh constraints
  std::uint64_t contact_segments_skipped = 0; ///< contact witnesses not inside the polygon: not inserted
  DegeneracyCounts degeneracies;          ///< tags of the views' vertices
  std::vector<std::pair<std::string, double>> timings;
};

struct VdhrResult {
  SolutionMesh mesh;
  VdhrStats stats;
  std::vector<VdhrVertex> vertices;
  std::vector<VdhrLeaf> leaves;             ///< the leaves of every polygon's hierarchy
  std::vector<VdhrConstraint> constraints;  ///< as inserted, polygon by polygon
  std::vector<EffectDecision> effects;
  EnergyBalance energy;
  std::array<double, 3> emitted_rgb{}, absorbed_rgb{}, escaped_rgb{};
  /// A_a F_ab per ordered pair of polygon indices (a receives from b), integrated over a's leaves
  /// from the vertex form factors. Reciprocity says A_a F_ab = A_b F_ba.
  std::map<std::pair<int, int>, double> area_form_factors;
};

/// Progress messages, one line each.
using VdhrProgress = std::function<void(const std::string&)>;

/// Solve. Throws std::invalid_argument for absurd options (eps <= 0, min_area outside (0, 1),
/// tolerance <= 0, max_iterations < 0, coarse_passes < 1, threads < 1).
VdhrResult solve_vdhr(const Scene& scene, const VdhrOptions& options, const VdhrProgress& progress = {});

} // namespace penumbra
