#pragma once
// The visibility oracle and the discontinuities of the vdhr solver (paper sec. 6.2, 6.3, Fig. 22,
// Fig. 23). The skeleton's events between a source polygon and a receiver polygon
// (skeleton/events.hpp) are taken into the receiver mesh's 2D frame, exactly: the oracle asks
// which of them cross a receiver triangle and how much shadow each may cast there; the
// subdivision inserts the pieces of the highest-ranked ones inside the triangle as constrained
// segments. Only the ranking is estimated (in double); which events cross a triangle and the
// segments inserted are exact.

#include "penumbra/exact/point.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/mesh/hierarchical_triangulation.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/skeleton/events.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace penumbra {

class ExactViewer;
class Skeleton;
struct Scene;

namespace internal {

/// A generator of a mesh vertex on a visual event, coded into a Provenance generator: the kind in
/// the top two bits, the index below (scene vertex, skeleton edge, smallest-index face of a
/// plane, polygon number for contacts).
enum class GeneratorCode : std::uint32_t { vertex = 0, edge = 1, plane = 2, polygon = 3 };
constexpr std::uint32_t encode_generator(GeneratorCode kind, std::uint32_t index) {
  return (static_cast<std::uint32_t>(kind) << 30) | index;
}
constexpr GeneratorCode generator_kind(std::uint32_t code) { return static_cast<GeneratorCode>(code >> 30); }
constexpr std::uint32_t generator_index(std::uint32_t code) { return code & ((1u << 30) - 1); }

/// One visibility event as the oracle and the mesh take it.
struct OracleEvent {
  std::vector<Point_2> path;         ///< exact, in the receiver mesh's frame: a segment's ends, a conic's polyline
  std::array<Vec3, 2> ends{};        ///< the curve's ends in 3D (double), where ΔB is estimated
  std::vector<int> blocker_polygons; ///< the polygons its blocker generators lie on, sorted
  /// The blocker generators as 3D segments (a vertex as a segment of length 0): l1 is measured to them
  std::vector<std::array<Vec3, 2>> blocker_parts;
  double blocker_diameter = 0; ///< D(b): the largest diameter of those polygons
  bool coincident = false;     ///< reported for several generator sets at once
  /// The source polygon and the event's place among the pair's: with the receiver, a key that
  /// does not depend on memory (the ranking breaks ties by it)
  int source = -1;
  std::size_t index = 0;
  Provenance provenance; ///< event, with the coded generators
};

/// The events of each (source, receiver) polygon pair, built on first request.
class EventOracle {
public:
  /// `skeleton` and `viewer` must outlive the oracle. `frames` gives each polygon's mesh frame
  /// (the coordinate axis dropped, and whether the two kept are swapped: exact/point.hpp project).
  EventOracle(const Scene& scene, Skeleton& skeleton, const ExactViewer& viewer,
              std::vector<std::pair<int, bool>> frames);
  ~EventOracle();

  /// The events of `source` on `receiver` (polygon indices), those with a blocker generator
  /// (the others bound no shadow: a contact, already a constraint). Throws what the event finder
  /// throws (std::runtime_error on a configuration it cannot classify).
  /// Exact; cost on first request: EventFinder::between without the kinds.
  const std::vector<OracleEvent>& events(int source, int receiver);

  /// Find the events of every listed (source, receiver) pair not known yet, on `threads` threads,
  /// each with an event finder of its own. The events are those events() finds for the pair alone,
  /// whatever the thread count; a pair the finder fails on is remembered, and events() throws its
  /// error for it.
  void prefetch(std::vector<std::pair<int, int>> pairs, unsigned threads, const ProgressSink* progress = nullptr);

  std::size_t pairs() const { return m_cache.size(); }

private:
  OracleEvent convert(const ReceiverEvent& e, int receiver) const;
  /// The pair's events, found by `finder` (EventFinder::between without the kinds).
  std::vector<OracleEvent> find(EventFinder& finder, int source, int receiver) const;

  const Scene& m_scene;
  Skeleton& m_skeleton;
  const ExactViewer& m_viewer;
  std::vector<std::pair<int, bool>> m_frames;
  std::shared_ptr<LazyArcs> m_arcs;                     ///< every finder's, traced on the threads by prefetch()
  std::vector<std::unique_ptr<EventFinder>> m_finders; ///< the first for events(); one per thread for prefetch()
  std::vector<double> m_diameters;                     ///< per polygon
  std::map<std::pair<int, int>, std::vector<OracleEvent>> m_cache;
  std::map<std::pair<int, int>, std::string> m_failed; ///< pairs prefetch() could not classify, with the error
};

/// Whether the event's curve has a point in the open triangle (exact).
bool meets_interior(const OracleEvent& e, const std::array<Point_2, 3>& triangle);

/// The pieces of the event's curve in the closed triangle that have a point in its open interior
/// (exact rational clipping), to insert as constrained segments.
std::vector<std::array<Point_2, 2>> pieces_inside(const OracleEvent& e, const std::array<Point_2, 3>& triangle);

/// The paper's shadow estimate for an event and a link (sec. 6.3, Fig. 23), as the factor of the
/// unoccluded transfer B_unoc that ΔB is: at each end x of the event, with l1 the distance from x
/// to the blocker and l2 to the source element, the blocker's diameter projected on the source
/// D_proj = D(b) l2 / l1 hides occlu = min(1, D_proj^2 / A_s) of it, and the penumbra is
/// D_pen = D(s) l1 / l2 wide, so that the variation across the receiver element is shadow where
/// D_pen < D(r), else shadow D(r) / D_pen. The larger of the two ends.
double shadow_factor(const OracleEvent& e, std::span<const Vec3> source, double source_area, double receiver_diameter);

/// The largest distance between two of the points.
double diameter(std::span<const Vec3> points);

} // namespace internal
} // namespace penumbra
