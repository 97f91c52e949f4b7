#pragma once
// Visibility events on a receiver (paper sec. 6.2-6.3): the curves of a receiver polygon where the
// view of a source polygon changes, read off the Visibility Skeleton's arcs between the two
// (sec. 2.1: the arcs of a polygon pair are exactly the one-parameter families of lines leaving
// the source and landing on the receiver with a visual event's generators). Each arc's lines hit
// the receiver's plane along a curve: a segment for a pencil (EV: a vertex and an edge; Fv, FE:
// lines in a face's plane through a point) and a conic for a regulus (EEE: three skew edges).
// Geometry is exact: segment end points are rational, conics have rational coefficients, end
// points coming from E4 lines are in Q(sqrt r); the polyline given for insertion into a mesh has
// exact rational vertices on the conic. docs/design.md, "Events on a receiver".

#include "penumbra/exact/degeneracy.hpp"
#include "penumbra/exact/point.hpp"
#include "penumbra/exact/quadratic_number.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/skeleton/arcs.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace penumbra {

class ExactViewer;

/// What an event bounds, by the one-sided limits of the source's view on its two sides (exact
/// areas, ExactViewer::limit_region): a side seeing none of the source makes it an umbra boundary
/// (a hard edge, lit on one side and dark on the other, is one), else a side seeing all of it a
/// light boundary. Degenerate: on lines in a blocker's plane (Fv and FE events) the face seen
/// edge-on shrinks to nothing from both sides, so such an event inside a penumbra can be a light
/// boundary of zero width.
enum class EventKind : std::uint8_t {
  umbra_boundary,   ///< one side sees none of the source: the umbra's edge
  light_boundary,   ///< one side sees all of it, the other part: the outer edge of the penumbra
  penumbra_interior ///< both sides see part of it
};
std::string_view to_string(EventKind k);

enum class EventShape : std::uint8_t {
  segment, ///< a pencil's lines: a straight segment
  conic,   ///< a regulus's lines: an arc of a conic
};
std::string_view to_string(EventShape s);

/// Where a generator lies: on the source polygon (its vertex, edge or plane), or elsewhere.
enum class GeneratorRole : std::uint8_t { source, blocker };
std::string_view to_string(GeneratorRole r);

struct EventGenerator {
  enum class Kind : std::uint8_t { vertex, edge, plane } kind = Kind::vertex;
  int index = 0; ///< scene vertex, skeleton edge, or the smallest-index face of the plane
  GeneratorRole role = GeneratorRole::blocker;
  friend auto operator<=>(const EventGenerator&, const EventGenerator&) = default;
};

/// The receiver's plane as a(x) u + b(x) v + origin, u and v orthogonal and rational: conic
/// coefficients are in (a, b).
struct ReceiverFrame {
  Point_3 origin;
  Vector_3 u, v;
  Point_2 coordinates(const Point_3& x) const; ///< exact, for x in the plane
};

/// An end point of an event: exact (rational, or in Q(sqrt r) when it comes from an E4 line), and
/// the rational point a mesh takes for it (the same point unless `rounded`).
struct EventEnd {
  QuadraticPoint_3 exact;
  Point_3 rational;
  /// The exact end is irrational: `rational` is the point of the event's curve at the dyadic
  /// parameter nearest the E4 line's on the first edge, rounded towards the event's interior,
  /// with the fewest bits (8 or more) that put it within the polyline tolerance of the exact end.
  bool rounded = false;
  int node = -1; ///< the skeleton node whose line ends the event there; -1 at a crossing or a clip
  /// Another event crosses or ends on this one here, and the piece's kind may change: a segment
  /// is cut at the exact crossing point; a conic at the polyline vertex nearest it (exactly on
  /// the conic, within one polyline piece of the crossing).
  bool crossing = false;
};

/// One piece of an arc's curve on the receiver: between its end nodes, or between points where
/// other events cross it (the view of the source changes combinatorially only there, so one kind
/// holds along the piece).
struct ReceiverEvent {
  ArcSupport support;         ///< the arc's swath: its type and generators (unset for a node's event)
  std::array<int, 2> nodes{}; ///< the arc's end nodes
  /// Not an arc but a node whose line lies in the receiver's plane (through a vertex the receiver
  /// shares with its blockers, or where the receiver's plane meets the source's): the receiver's
  /// points of its free segment, a segment. -1 for an arc's event.
  int node = -1;
  /// Not an arc but the segment where this polygon passes through the receiver (interpenetrating
  /// polygons, scene/contacts.hpp's crossing): the edge of the part it hides. -1 otherwise.
  int crossing_polygon = -1;
  EventShape shape = EventShape::segment;
  EventKind kind = EventKind::penumbra_interior;
  std::vector<EventGenerator> generators; ///< the support's and the arc's extra contacts, sorted
  std::array<EventEnd, 2> ends;
  Point_3 sample; ///< an exact point of the event's interior (the arc's traced line on the receiver)
  /// Conics: c[0] a^2 + c[1] ab + c[2] b^2 + c[3] a + c[4] b + c[5] = 0 in the receiver's frame,
  /// integer coefficients with no common factor. Empty for segments.
  std::vector<Rational> conic;
  /// Exact rational points from ends[0].rational to ends[1].rational on the curve (two for a
  /// segment); between two consecutive vertices the curve is within `polyline_bound` of the chord
  /// (measured at the parameter midpoint of each piece).
  std::vector<Point_3> polyline;
  std::vector<Rational> polyline_parameters; ///< conics: each vertex's transversal, by where it meets the first edge
  double polyline_bound = 0;
  std::vector<Degeneracy> tags; ///< the arc's, and coincident_discontinuities when merged; sorted
  /// Other arcs giving the same curve (reported once): their supports and end nodes.
  std::vector<std::pair<ArcSupport, std::array<int, 2>>> coincident;
};

struct ReceiverEvents {
  int source = -1, receiver = -1;
  ReceiverFrame frame;
  std::vector<ReceiverEvent> events;
  std::size_t arcs = 0;        ///< arcs between the two found (after the tie rule below)
  std::size_t on_boundary = 0; ///< dropped: the curve lies on the receiver's boundary or is a point
  std::size_t coincident = 0;  ///< arcs merged into another event with the same curve
  /// dropped: every line meets a generator lying in the receiver's plane whose polygons all lie
  /// in that plane (coplanar polygons do not hide the receiver's points: the view does not change)
  std::size_t in_receiver_plane = 0;
  /// Segment ends moved onto the receiver's boundary: an arc's end node fell outside it, so the
  /// node finder missed the line through the receiver's edge (degenerate lattice scenes; counted
  /// so that it is seen, skeleton --check's gaps list most such scenes)
  std::size_t clipped = 0;
  std::size_t plane_nodes = 0; ///< events of nodes lying in the receiver's plane (convex receivers)
  std::size_t pieces = 0;      ///< events after cutting the curves where others cross them
  bool facing = false;         ///< some point of each is strictly in front of the other
  bool kinds = true;           ///< the events' kinds were classified (else each is penumbra_interior)
};

/// Events between polygons of one scene, with the lazy arcs shared between requests.
class EventFinder {
public:
  /// `viewer` classifies kinds (views at sample points); `contacts` name the polygons an arc may
  /// be filed under where it lands on the source or the receiver at a point they share.
  EventFinder(const SkeletonScene& scene, const SkeletonNodes& nodes, const ExactViewer& viewer,
              const std::vector<Contact>& contacts);
  /// The same reading the arcs from `arcs` (over the same scene and nodes), which finders on
  /// several threads may share.
  EventFinder(const SkeletonScene& scene, const SkeletonNodes& nodes, const ExactViewer& viewer,
              const std::vector<Contact>& contacts, std::shared_ptr<LazyArcs> arcs);
  ~EventFinder();
  EventFinder(EventFinder&&) noexcept;
  EventFinder& operator=(EventFinder&&) noexcept;

  /// Every visual event between polygon `source` and polygon `receiver` (indices into
  /// Scene::polygons) on the receiver: the arcs whose lines leave the source's closed region
  /// and land on the receiver's. The skeleton files a line landing where polygons meet under
  /// one of them; this takes the arcs of the source's and the receiver's neighbours and contact
  /// partners too and keeps those whose lines reach both at the free segment's ends, so the
  /// answer does not depend on polygon order. `tolerance` is the polyline's (a length; callers
  /// pass a fraction of the receiver's diameter). Without `kinds`, no piece's kind is classified
  /// (each stays penumbra_interior; ReceiverEvents::kinds says so): what a caller that only needs
  /// the curves and their generators asks, since the kinds cost one exact view per piece.
  /// Exact; cost: the lazy arcs of the polygons named, one exact view per event (its kind).
  ReceiverEvents between(int source, int receiver, double tolerance, bool kinds = true);
  /// The polygons whose arcs between(·, receiver) reads (LazyArcs::ending_on): the receiver and
  /// the polygons in contact with it. Preparing them (LazyArcs::prepare) makes between() a reader.
  std::vector<int> polygons_read(int receiver) const;

private:
  struct State;
  std::unique_ptr<State> m;
};

/// The stabbing line of an event at a point x of its curve (paper sec. 5.3, "Treating
/// degeneracies": a mesh vertex on an event records it): through x and the pencil's centre (EV: its
/// vertex; Fv: its vertex; FE: where its edge pierces the plane), the regulus's transversal
/// through x (the planes through x and the first two edges meet in it), or the node's line. Exact.
/// nullopt for a crossing polygon's event (no line: a contact) or where the construction
/// degenerates (x at the pencil's centre, or on an edge's line).
struct StabbingLine {
  Point_3 point;
  Vector_3 direction;
};
std::optional<StabbingLine> stabbing_line(const SkeletonScene& scene, const SkeletonNodes& nodes,
                                          const ReceiverEvent& e, const Point_3& x);

/// The diameter of a polygon (rounded): the default polyline tolerance is 1e-6 of it.
double polygon_diameter(const Scene& scene, int polygon);

} // namespace penumbra
