#include "penumbra/radiosity/vdhr.hpp"

#include "penumbra/radiosity/internal/event_oracle.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour_mpfr.hpp"
#include "penumbra/formfactor/contour_real.hpp"
#include "penumbra/formfactor/kernel_moment.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/formfactor/ray_caster.hpp"
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/mesh/push_pull.hpp"
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/skeleton/skeleton.hpp"
#include "penumbra/view/double_view.hpp"
#include "penumbra/view/shaft.hpp"
#include "penumbra/view/visible_region.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace penumbra {

namespace {

using Clock = std::chrono::steady_clock;

double mean(const Rgb& c) { return (c[0] + c[1] + c[2]) / 3; }

/// A well-mixed 64-bit stream key from a combination of indices (point_seed's splitmix64).
std::uint64_t mix(std::uint64_t z) { return point_seed(z, 0); }

Vec3 to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
Vec3 to_vec(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }

double length(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return length({u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]}) / 2;
}

/// Whether two counter-clockwise triangles share interior (a set of positive area). Exact:
/// convex polygons overlap with area unless an edge line of one has the other in its closed outer
/// half-plane (separating axes in 2D).
bool interiors_meet(const std::array<Point_2, 3>& a, const std::array<Point_2, 3>& b) {
  auto separated_by = [](const std::array<Point_2, 3>& t, const std::array<Point_2, 3>& other) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Point_2 &p = t[k], &q = t[(k + 1) % 3];
      bool all_outside = true;
      for (const Point_2& o : other) all_outside = all_outside && orientation(p, q, o) != Sign::positive;
      if (all_outside) return true;
    }
    return false;
  };
  return !separated_by(a, b) && !separated_by(b, a);
}

/// One scene polygon: its hierarchy, in the 2D frame of the coordinate plane its normal is most
/// nearly along (orientation kept, so counter-clockwise corners are counter-clockwise about the normal).
struct PolygonMesh {
  int index = 0;
  int axis = 2;
  bool flip = false;
  Vector_3 normal;
  Rational offset; ///< the plane is normal · X = offset
  Vec3 unit_normal{};
  Rgb rho{}, emission{}; ///< reflectance; emitted radiosity E = π L_e
  HierarchicalTriangulation h;
  std::vector<Point_3> lifted;     ///< per VertexId: the exact 3D point
  std::vector<int> vertex;         ///< per VertexId: index into Solver::m_vertices
  std::vector<std::vector<Real>> node_b; ///< per NodeId: pulled radiosity (3 channels)
  std::vector<Vec3> node_centre;          ///< per NodeId: area centroid
  std::vector<std::array<Vec3, 3>> node_slope; ///< per NodeId and channel: area mean of the leaves' gradients of B
  std::vector<std::vector<int>> links_at; ///< per NodeId: links received there

  PolygonMesh(int i, const Polygon& p, std::vector<Point_2> flat, int ax, bool fl)
      : index(i), axis(ax), flip(fl), normal(p.normal), h(flat) {}

  Point_3 lift(const Point_2& q) const {
    Rational a = q.x, b = q.y;
    if (flip) std::swap(a, b);
    // project() keeps (y,z), (z,x) or (x,y); solve the plane for the dropped coordinate
    Point_3 p;
    switch (axis) {
    case 0: p.y = a, p.z = b, p.x = (offset - normal.y * p.y - normal.z * p.z) / normal.x; break;
    case 1: p.z = a, p.x = b, p.y = (offset - normal.z * p.z - normal.x * p.x) / normal.y; break;
    default: p.x = a, p.y = b, p.z = (offset - normal.x * p.x - normal.y * p.y) / normal.z; break;
    }
    return p;
  }
  /// The same in double, for the maxima's search.
  Vec3 lift(const std::array<double, 2>& q) const {
    const Vec3 n{to_real(normal.x), to_real(normal.y), to_real(normal.z)};
    const double d = to_real(offset), a = flip ? q[1] : q[0], b = flip ? q[0] : q[1];
    switch (axis) {
    case 0: return {(d - n[1] * a - n[2] * b) / n[0], a, b};
    case 1: return {b, (d - n[2] * a - n[0] * b) / n[1], a};
    default: return {a, b, (d - n[0] * a - n[1] * b) / n[2]};
    }
  }
  std::array<Point_2, 3> corners_2d(NodeId n) const {
    const auto& c = h.corners(n);
    return {h.vertex(c[0]).position, h.vertex(c[1]).position, h.vertex(c[2]).position};
  }
  double area(NodeId n) const {
    if (n == h.root()) return 0; // not asked: links start at level 0
    const auto& c = h.corners(n);
    return triangle_area(to_vec(lifted[c[0]]), to_vec(lifted[c[1]]), to_vec(lifted[c[2]]));
  }
  Rgb b_of(NodeId n) const { return {node_b[n][0], node_b[n][1], node_b[n][2]}; }
  /// The radiosity a viewpoint gathers from node n: the mean, corrected by the node's slope to the
  /// point its kernel weighs (exact for B linear over n), never below 0.
  Rgb b_seen(NodeId n, const std::optional<Vec3>& weighted_centre) const {
    Rgb b = b_of(n);
    if (!weighted_centre) return b;
    Vec3 d{(*weighted_centre)[0] - node_centre[n][0], (*weighted_centre)[1] - node_centre[n][1],
           (*weighted_centre)[2] - node_centre[n][2]};
    for (std::size_t c = 0; c < 3; ++c)
      b[c] = std::max(0.0, b[c] + node_slope[n][c][0] * d[0] + node_slope[n][c][1] * d[1] + node_slope[n][c][2] * d[2]);
    return b;
  }
};

/// A view computed at a vertex: its form factor, and where in the source element its kernel
/// weighs (empty where it cannot be said: a one-sided limit in the source's plane).
struct ViewValue {
  double ff = 0;
  std::optional<Vec3> weighted_centre;
};

/// What the oracle measures of a link's geometry alone (a node's triangle never changes), kept
/// from its first decision: later iterations only weigh it by the current radiosity.
struct LinkMeasures {
  double disk = 0, f_centre = 0;  ///< disk-disk estimate; unoccluded form factor at the receiver's centre
  std::optional<double> interpolation; ///< the radiometric oracle's form factor error, once asked
  bool near = false, can_split_r = false;
  std::vector<int> source_vertices; ///< the source element's corners as vertex records (-1: none)
  std::vector<Vec3> source;         ///< the source element's points
  double area_s = 0, receiver_diameter = 0;
};

/// A polygon-polygon link (paper sec. 4.2.3): the receiver node gathers from the source node.
struct Link {
  int receiver = 0, source = 0; ///< mesh (= scene polygon) indices
  NodeId r = 0, s = 0;
  bool alive = true;
  std::vector<int> blockers; ///< complete blocker list of (receiver node, source node)
  std::optional<LinkMeasures> measures; ///< filled by the oracle's first look
};

/// A point-polygon link of one vertex (paper sec. 4.2.1): the form factor of its exact view.
struct PointLink {
  int source = 0;
  NodeId s = 0;
  double ff = 0;
};

struct Vertex {
  int mesh = 0;
  VertexId id = 0;
  Point_3 p;
  /// The symbolic direction into the receiver (toward the centroid of the first leaf holding the
  /// vertex when it was made): a vertex on the polygon's boundary, or on another polygon, gathers
  /// the one-sided limit of the form factors from v + δu, δ -> 0+, the same direction for every
  /// source, so that the limits add up as the values inside do.
  Vector_3 u;
  bool boundary = false;
  bool on_other = false; ///< in the closed region of another polygon too (a contact): a one-sided limit
  Rgb b{}, b_previous{}, h{};
  std::map<std::pair<int, NodeId>, ViewValue> cache; ///< every view computed here, by (source, node)
  std::vector<PointLink> gathered;                ///< the current tiling's elements and form factors
  double ff_sum = 0;
};

/// What one thread's views met: tags, sizes, and how their form factors were evaluated.
struct ViewCounters {
  DegeneracyCounts tags;
  std::uint64_t region_vertices = 0, unoccluded = 0, by_rays = 0, rays = 0, mpfr = 0, double_only = 0;
  std::uint64_t inexact = 0, inexact_failed = 0;
  std::uint64_t candidates = 0, blockers = 0; ///< polygons of the lists looked at; those that removed something
  double mpfr_max_difference = 0;
};

/// A view to compute: vertex, source element, the link whose blocker list is complete for it.
struct ViewRequest {
  int vertex = 0, source = 0, link = 0;
  NodeId s = 0;
};

class Solver {
public:
  Solver(const Scene& scene, const VdhrOptions& o, const VdhrProgress& progress)
      : m_scene(scene), m_o(o), m_progress(progress), m_viewer(scene), m_shafts(scene) {
    if (o.ff_rays > 0) m_rays = std::make_unique<RayCaster>(scene);
    if (o.inexact) m_double = std::make_unique<DoubleViewer>(scene);
  }

  VdhrResult run();

private:
  // --- Meshes -------------------------------------------------------------------------------

  void build_meshes() {
    for (std::size_t i = 0; i < m_scene.polygons.size(); ++i) {
      const Polygon& p = m_scene.polygons[i];
      const Material& mat = m_scene.materials[static_cast<std::size_t>(p.material)];
      int axis = dominant_axis(p.normal);
      const Rational& c = axis == 0 ? p.normal.x : axis == 1 ? p.normal.y : p.normal.z;
      bool flip = sgn(c) < 0;
      std::vector<Point_3> pts = m_scene.points_of(p);
      std::vector<Point_2> flat;
      for (const Point_3& v : pts) flat.push_back(project(v, axis, flip));
      PolygonMesh m(static_cast<int>(i), p, flat, axis, flip);
      m.offset = dot(p.normal, pts[0] - Point_3{0, 0, 0});
      Vec3 n = to_vec(p.normal);
      double len = length(n);
      m.unit_normal = {n[0] / len, n[1] / len, n[2] / len};
      m.rho = mat.kd;
      for (std::size_t k = 0; k < 3; ++k) m.emission[k] = std::numbers::pi * mat.ke[k];
      m_meshes.push_back(std::move(m));
      m_total_area += p.area;
    }
    m_contacts = find_contacts(m_scene);
    insert_contacts();
    for (PolygonMesh& m : m_meshes) add_new_vertices(m);
  }

  /// The Visibility Skeleton's nodes and the pair query read off them (paper sec. 4.1): which
  /// polygon pairs no line joins, so that they get no link.
  void find_visible_pairs() {
    SkeletonOptions options;
    options.predicates = m_o.inexact ? Predicates::inexact : Predicates::exact;
    options.threads = static_cast<unsigned>(m_o.threads);
    options.progress = m_progress;
    m_skeleton = std::make_unique<Skeleton>(m_scene, options, m_contacts);
    m_stats.skeleton_nodes = m_skeleton->nodes().nodes().size();
    m_pairs = m_skeleton->visible_pairs();
  }

  /// Where two polygons touch, the radiosity of each may jump (paper sec. 7.1: a box on a floor
  /// darkens the floor under it, not beside it): every contact segment inside a polygon, and the
  /// outline of a coplanar polygon flush with it, become constrained segments of its level-0 CDT,
  /// so that no triangle interpolates across them. Exact; the vertices record the touching polygon.
  void insert_contacts() {
    auto insert = [&](PolygonMesh& m, int other, const Point_3& a, const Point_3& b) {
      Point_2 a2 = project(a, m.axis, m.flip), b2 = project(b, m.axis, m.flip);
      if (a2 == b2) return;
      Provenance why{ProvenanceKind::event,
                     {internal::encode_generator(internal::GeneratorCode::polygon,
                                                 static_cast<std::uint32_t>(m_scene.polygons[static_cast<std::size_t>(other)].number))}};
      try {
        m.h.insert_segment(a2, b2, why);
        ++m_stats.contact_segments;
      } catch (const std::invalid_argument&) {
        // The contact's witness segment is not inside this polygon (it runs along a notch of a
        // non-convex one, or only its ends touch): left out, and counted
        ++m_stats.contact_segments_skipped;
      }
    };
    for (const Contact& c : m_contacts) {
      for (auto [receiver, other] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
        PolygonMesh& m = m_meshes[static_cast<std::size_t>(receiver)];
        if (c.kind == ContactKind::segment && c.locus.size() == 2) {
          insert(m, other, c.locus[0], c.locus[1]);
        } else if (c.kind == ContactKind::overlap) {
          // The other polygon's edges that lie in this one (a light in its ceiling)
          std::vector<Point_2> outline;
          for (const Point_3& q : m_scene.points_of(m_scene.polygons[static_cast<std::size_t>(receiver)]))
            outline.push_back(project(q, m.axis, m.flip));
          std::vector<Point_3> pts = m_scene.points_of(m_scene.polygons[static_cast<std::size_t>(other)]);
          auto inside = [&](const Point_3& q) {
            return bounded_side(outline, project(q, m.axis, m.flip)) != BoundedSide::outside;
          };
          for (std::size_t k = 0; k < pts.size(); ++k)
            if (inside(pts[k]) && inside(pts[(k + 1) % pts.size()]) && is_convex_outline(outline))
              insert(m, other, pts[k], pts[(k + 1) % pts.size()]);
        }
      }
    }
  }

  /// Whether a simple polygon is convex (exact): then a segment with both ends in it lies in it.
  static bool is_convex_outline(const std::vector<Point_2>& q) {
    int sign = 0;
    for (std::size_t k = 0; k < q.size(); ++k) {
      int o = static_cast<int>(orientation(q[k], q[(k + 1) % q.size()], q[(k + 2) % q.size()]));
      if (o != 0 && sign != 0 && o != sign) return false;
      if (o != 0) sign = o;
    }
    return true;
  }

  /// Vertex records for the vertices the hierarchy gained; their radiosity starts as the linear
  /// interpolation in their home triangle (the lazy wavelet's ΔB = 0) until they gather.
  void add_new_vertices(PolygonMesh& m) {
    std::size_t first = m.lifted.size();
    if (first == m.h.vertex_count()) return;
    std::vector<NodeId> home = first == 0 ? std::vector<NodeId>{} : vertex_homes(m.h);
    for (VertexId v = static_cast<VertexId>(first); v < m.h.vertex_count(); ++v) {
      m.lifted.push_back(m.lift(m.h.vertex(v).position));
      Vertex x;
      x.mesh = m.index;
      x.id = v;
      x.p = m.lifted.back();
      x.b = m.emission;
      place(m, x);
      if (!home.empty() && home[v] != m.h.root()) {
        std::array<Rational, 3> w = barycentric(m.h, home[v], m.h.vertex(v).position);
        const auto& c = m.h.corners(home[v]);
        for (std::size_t k = 0; k < 3; ++k) {
          x.b[k] = 0;
          for (std::size_t i = 0; i < 3; ++i) x.b[k] += to_real(w[i]) * m_vertices[static_cast<std::size_t>(m.vertex[c[i]])].b[k];
        }
      }
      m.vertex.push_back(static_cast<int>(m_vertices.size()));
      m_vertices.push_back(std::move(x));
    }
  }

  /// The vertex's direction into its polygon, and whether it needs one-sided limits: on the
  /// polygon's boundary, or in the closed region of another polygon (a contact, a coplanar face).
  void place(const PolygonMesh& m, Vertex& x) const {
    const Point_2& q = m.h.vertex(x.id).position;
    std::vector<Point_3> pts = m_scene.points_of(m_scene.polygons[static_cast<std::size_t>(m.index)]);
    for (std::size_t k = 0; k < pts.size() && !x.boundary; ++k) {
      const Point_3 &a = pts[k], &b = pts[(k + 1) % pts.size()];
      x.boundary = collinear(a, b, x.p) && dot(x.p - a, b - a) >= 0 && dot(x.p - b, a - b) >= 0;
    }
    // The polygons standing on it here (not in its plane): the limit is taken on their front side,
    // the side that can be seen (a floor vertex at a box's foot takes the floor's value beside the
    // box, not under it)
    std::vector<const Polygon*> standing;
    for (int other : polygons_containing(m_scene, x.p)) {
      if (other == m.index) continue;
      x.boundary = true;
      x.on_other = true;
      const Polygon& o = m_scene.polygons[static_cast<std::size_t>(other)];
      if (!cross(o.normal, m.normal).is_zero()) standing.push_back(&o);
    }
    auto in_front = [&](const Vector_3& u) {
      return std::all_of(standing.begin(), standing.end(), [&](const Polygon* o) { return sgn(dot(o->normal, u)) > 0; });
    };
    // Toward the centre of a leaf around the vertex, the first in front of every standing polygon
    std::vector<NodeId> around = m.h.locate(q);
    for (NodeId leaf : around) {
      std::array<Point_2, 3> c = m.corners_2d(leaf);
      Point_2 centre{(c[0].x + c[1].x + c[2].x) / 3, (c[0].y + c[1].y + c[2].y) / 3};
      Vector_3 u = m.lift(centre) - x.p;
      if (leaf == around.front()) x.u = u;
      if (in_front(u)) {
        x.u = u;
        return;
      }
    }
    // At a box's corner no leaf's centre may lie in the wedge in front of both faces: take the sum
    // of their normals, in the receiver's plane, if it points into a leaf
    Vector_3 sum{0, 0, 0};
    for (const Polygon* o : standing) sum = sum + (o->normal - (dot(o->normal, m.normal) / dot(m.normal, m.normal)) * m.normal);
    if (standing.empty() || !in_front(sum)) return;
    const Point_2 ahead = project(x.p + sum, m.axis, m.flip);
    for (NodeId leaf : around) {
      const auto& c = m.h.corners(leaf);
      for (std::size_t k = 0; k < 3; ++k) {
        if (c[k] != x.id) continue;
        const Point_2 &a = m.h.vertex(c[(k + 1) % 3]).position, &b = m.h.vertex(c[(k + 2) % 3]).position;
        if (orientation(q, a, ahead) == Sign::positive && orientation(q, ahead, b) == Sign::positive) {
          x.u = sum;
          return;
        }
      }
    }
  }

  Element element(const PolygonMesh& m, NodeId n) const {
    if (n == m.h.root()) return Element::whole(m_scene, m.index);
    const auto& c = m.h.corners(n);
    return Element{m.index, {m.lifted[c[0]], m.lifted[c[1]], m.lifted[c[2]]}};
  }

  // --- Links --------------------------------------------------------------------------------

  /// Link receiver node r to source node s, its blocker list from `candidates` (the list of a link
  /// whose nodes hold these: complete for them too) or, without, from the whole scene.
  int add_link(int receiver, NodeId r, int source, NodeId s, const std::vector<int>* candidates) {
    if (std::optional<int> existing = find_link(receiver, r, source, s)) return *existing;
    auto t0 = Clock::now();
    Element re = element(m_meshes[static_cast<std::size_t>(receiver)], r), se = element(m_meshes[static_cast<std::size_t>(source)], s);
    std::vector<int> blockers;
    if (!candidates) blockers = m_shafts.blocker_list(re, se);
    else if (!candidates->empty()) blockers = m_shafts.blocker_list(re, se, *candidates);
    m_seconds_lists += std::chrono::duration<double>(Clock::now() - t0).count();
    return add_listed_link(receiver, r, source, s, std::move(blockers));
  }

  /// The live link from source node s to receiver node r, if there is one.
  std::optional<int> find_link(int receiver, NodeId r, int source, NodeId s) const {
    const PolygonMesh& m = m_meshes[static_cast<std::size_t>(receiver)];
    if (m.links_at.size() <= r) return std::nullopt;
    for (int l : m.links_at[r])
      if (m_links[static_cast<std::size_t>(l)].alive && m_links[static_cast<std::size_t>(l)].source == source &&
          m_links[static_cast<std::size_t>(l)].s == s)
        return l; // already there (links re-homed from two dead nodes)
    return std::nullopt;
  }

  /// Link receiver node r to source node s with the blocker list given (complete for them).
  int add_listed_link(int receiver, NodeId r, int source, NodeId s, std::vector<int> blockers) {
    if (std::optional<int> existing = find_link(receiver, r, source, s)) return *existing;
    PolygonMesh& m = m_meshes[static_cast<std::size_t>(receiver)];
    if (m.links_at.size() <= r) m.links_at.resize(static_cast<std::size_t>(r) + 1);
    Link link;
    link.receiver = receiver;
    link.source = source;
    link.r = r;
    link.s = s;
    link.blockers = std::move(blockers);
    m_links.push_back(std::move(link));
    int id = static_cast<int>(m_links.size()) - 1;
    m.links_at[r].push_back(id);
    return id;
  }

  /// What one receiver's initial links need: per linked (source, level-0 node), the blocker list;
  /// and the pair counts, each unordered pair counted from its smaller polygon.
  struct ReceiverLinks {
    std::vector<std::tuple<int, NodeId, std::vector<int>>> links; ///< (source, receiver node, blocker list)
    std::uint64_t facing_away = 0, facing = 0, hidden = 0, unoccluded = 0, maybe_occluded = 0, black = 0;
  };

  /// Receiver a's initial links, each node's list from the pair's (exact shaft tests; const, so
  /// that receivers can be taken on threads).
  ReceiverLinks receiver_links(std::size_t a) const {
    ReceiverLinks out;
    const std::size_t np = m_meshes.size();
    for (std::size_t b = 0; b < np; ++b) {
      if (a == b) continue;
      if (!can_exchange(m_scene, static_cast<int>(a), static_cast<int>(b))) {
        out.facing_away += a < b;
        continue;
      }
      if (a < b) ++out.facing;
      if (!m_pairs.may_see(static_cast<int>(a), static_cast<int>(b))) {
        out.hidden += a < b;
        continue;
      }
      std::vector<int> pair_list = m_shafts.potential_blockers(static_cast<int>(a), static_cast<int>(b));
      if (a < b) ++(pair_list.empty() ? out.unoccluded : out.maybe_occluded);
      const PolygonMesh& r = m_meshes[a];
      if (mean(r.rho) <= 0) {
        ++out.black;
        continue;
      }
      const Element se = element(m_meshes[b], m_meshes[b].h.root());
      for (NodeId n : r.h.nodes_at_level(0)) {
        std::vector<int> list = pair_list.empty() ? std::vector<int>{} : m_shafts.blocker_list(element(r, n), se, pair_list);
        out.links.emplace_back(static_cast<int>(b), n, std::move(list));
      }
    }
    return out;
  }

  /// Initial links (paper sec. 4.1): every level-0 triangle of a receiver to every polygon in
  /// front of it that is in front of the receiver and that the skeleton's pair query does not
  /// rule out; no link to a receiver that reflects nothing. Receivers on the threads, links added
  /// in receiver order (the same links whatever the thread count).
  void initial_links() {
    const std::size_t np = m_meshes.size();
    std::vector<ReceiverLinks> found(np);
    PhaseProgress meter(&m_progress, "vdhr initial links", np, "receivers");
    auto t0 = Clock::now();
    parallel_for(np, static_cast<unsigned>(m_o.threads), [&](std::size_t a, unsigned) {
      found[a] = receiver_links(a);
      meter.advance();
    });
    m_seconds_lists += std::chrono::duration<double>(Clock::now() - t0).count();
    for (std::size_t a = 0; a < np; ++a) {
      ReceiverLinks& f = found[a];
      m_stats.pairs_facing_away += f.facing_away;
      m_stats.pairs_facing += f.facing;
      m_stats.pairs_hidden += f.hidden;
      m_stats.pairs_unoccluded += f.unoccluded;
      m_stats.pairs_maybe_occluded += f.maybe_occluded;
      m_stats.pairs_black_receiver += f.black;
      for (auto& [b, n, list] : f.links)
        add_listed_link(static_cast<int>(a), n, b, m_meshes[static_cast<std::size_t>(b)].h.root(), std::move(list));
    }
  }

  // --- Gather at vertices (paper sec. 4.2.1, Fig. 12) ---------------------------------------

  /// The source elements a vertex gathers from: for each source polygon linked to a node holding
  /// the vertex, the finest tiling the links there ask for (a link to a node and one to its
  /// descendant give the descendant's siblings too), each with a link whose blocker list is
  /// complete for it (its source node holds the element, its receiver node the vertex).
  std::vector<ViewRequest> tiling(int vi) const {
    const Vertex& v = m_vertices[static_cast<std::size_t>(vi)];
    const PolygonMesh& m = m_meshes[static_cast<std::size_t>(v.mesh)];
    std::set<NodeId> chain;
    for (NodeId leaf : m.h.locate(m.h.vertex(v.id).position))
      for (std::optional<NodeId> n = leaf; n; n = m.h.parent(*n)) chain.insert(*n);
    std::map<int, std::map<NodeId, int>> asked; // source -> node -> link
    for (NodeId n : chain) {
      if (n >= m.links_at.size()) continue;
      for (int l : m.links_at[n]) {
        const Link& link = m_links[static_cast<std::size_t>(l)];
        if (link.alive) asked[link.source].emplace(link.s, l);
      }
    }
    std::vector<ViewRequest> out;
    for (auto& [source, nodes] : asked) {
      const HierarchicalTriangulation& h = m_meshes[static_cast<std::size_t>(source)].h;
      // Replace every node that has an asked descendant by its children, until none has
      for (bool changed = true; changed;) {
        changed = false;
        for (auto it = nodes.begin(); it != nodes.end(); ++it) {
          bool ancestor = false;
          for (const auto& [other, link] : nodes) {
            if (other == it->first) continue;
            for (std::optional<NodeId> up = h.parent(other); up && !ancestor; up = h.parent(*up)) ancestor = *up == it->first;
            if (ancestor) break;
          }
          if (!ancestor) continue;
          NodeId n = it->first;
          int link = it->second;
          nodes.erase(it);
          for (NodeId c : h.children(n)) nodes.emplace(c, link);
          changed = true;
          break;
        }
      }
      for (const auto& [node, link] : nodes) out.push_back({vi, source, link, node});
    }
    return out;
  }

  ViewValue compute_view(const ViewRequest& q, ViewCounters& counts) const {
    const Vertex& v = m_vertices[static_cast<std::size_t>(q.vertex)];
    const PolygonMesh& src = m_meshes[static_cast<std::size_t>(q.source)];
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(v.mesh)];
    const Link& link = m_links[static_cast<std::size_t>(q.link)];
    if (m_rays && !link.blockers.empty()) {
      // --ff rays:N: the inexact comparison, from this pair's own stream of samples
      std::uint64_t stream = mix(mix(mix(m_o.seed ^ static_cast<std::uint64_t>(q.vertex)) ^ static_cast<std::uint64_t>(q.source)) ^ q.s);
      const Point_3 at = inexact_viewpoint(v);
      RayEstimate e = m_rays->estimate(element(src, q.s), at, rec.normal, m_o.ff_rays, stream, Visibility::occluded, v.mesh);
      counts.rays += e.rays;
      ++counts.by_rays;
      return {e.value, e.value > 0 ? std::optional<Vec3>(Vec3{e.weighted_centre[0], e.weighted_centre[1], e.weighted_centre[2]})
                                   : std::nullopt};
    }
    if (m_double && !link.blockers.empty()) {
      // --predicates inexact: the view in double; the exact one below if rounding broke it
      const bool list_complete = !v.boundary || heads_into(rec, link.r, v);
      DoubleRegion view = m_double->view(element(src, q.s), inexact_viewpoint(v),
                                         list_complete ? std::optional<std::span<const int>>(link.blockers) : std::nullopt);
      ++counts.inexact;
      if (!view.failed) {
        ViewValue value = double_view_value(view, src, rec);
        // As the exact limit does: a vertex in the source's plane gathers the element's mean
        if (v.boundary && m_viewer.side(q.source, v.p) != ViewpointSide::in_front) value.weighted_centre.reset();
        return value;
      }
      ++counts.inexact_failed;
    }
    if (!v.boundary) {
      VisibleRegion view = m_viewer.visible_region(element(src, q.s), v.p, link.blockers);
      count_view(view, counts);
      return {form_factor(view, src, rec, store_contour(view).form_factor(rec.unit_normal), counts),
              weighted_centre(view, src, rec)};
    }
    // A boundary vertex: the one-sided limit from inside its polygon. The link's list is complete
    // for the points of its receiver node; where v + δu lies beside the node, the whole scene blocks
    LimitRegion limit = heads_into(rec, link.r, v) ? m_viewer.limit_region(element(src, q.s), v.p, v.u, link.blockers)
                                                   : m_viewer.limit_region(element(src, q.s), v.p, v.u);
    count_view(limit.region, counts);
    for (Degeneracy g : limit.tags) counts.tags.add(g);
    const bool in_front = limit.rule == LimitRule::ordinary || limit.rule == LimitRule::touching;
    const double f = store_limit_contour(limit.region, src.normal, rec.normal, v.u).form_factor(rec.unit_normal);
    if (!in_front) { // the limit directions of a vertex in the source's plane: no MPFR path
      counts.double_only += m_o.mpfr_bits > 0 && f != 0;
      return {f, std::nullopt};
    }
    return {form_factor(limit.region, src, rec, f, counts), weighted_centre(limit.region, src, rec)};
  }

  /// Where the inexact modes (rays, double views) look from: v itself, or for a boundary vertex,
  /// which lies in its neighbours' planes where their point form factors vanish, a small step
  /// along u, since neither can take the one-sided limit: an offset, acceptable only because these
  /// modes are the inexact comparison. The step, 2^-15 of the scene's size, balances the step's
  /// own error (F moves with the viewpoint) against rounding, which grows as the viewpoint nears
  /// a neighbour's plane (docs/design.md, "--predicates inexact").
  Point_3 inexact_viewpoint(const Vertex& v) const {
    if (!v.boundary) return v.p;
    const Vec3 ud = to_vec(v.u);
    return v.p + Rational(0x1.0p-15 * std::sqrt(m_total_area) / length(ud)) * v.u;
  }

  /// A double view's form factor and kernel-weighted centre.
  static ViewValue double_view_value(const DoubleRegion& view, const PolygonMesh& src, const PolygonMesh& rec) {
    std::vector<std::vector<Vec3>> r;
    for (const std::vector<Vec3>& loop : view.loops) {
      r.emplace_back();
      for (const Vec3& x : loop) r.back().push_back({x[0] - view.viewpoint[0], x[1] - view.viewpoint[1], x[2] - view.viewpoint[2]});
    }
    double f = StoredContour(std::move(r), true).form_factor(rec.unit_normal);
    return {f, f > 0 ? kernel_centroid(view.loops, src.unit_normal, view.viewpoint, rec.unit_normal) : std::nullopt};
  }

  /// The form factor of a view from a viewpoint strictly in front: `in_double` as computed, or with
  /// --precision mpfr:BITS the contour formula in MPFR, rounded once (exact geometry both ways).
  double form_factor(const VisibleRegion& view, const PolygonMesh& src, const PolygonMesh& rec, double in_double,
                     ViewCounters& counts) const {
    if (m_o.mpfr_bits == 0 || view.loops.empty()) return in_double;
    std::vector<std::vector<Point_3>> loops = view.point_loops();
    MpfrContourResult r =
        contour_form_factor_mpfr(loops.front().front(), src.normal, loops, view.viewpoint, rec.normal, m_o.mpfr_bits);
    ++counts.mpfr;
    counts.mpfr_max_difference = std::max(counts.mpfr_max_difference, std::abs(r.value_as_double - in_double));
    return r.value_as_double;
  }

  /// The kernel-weighted centroid of a view's region, from its viewpoint (strictly in front).
  static std::optional<Vec3> weighted_centre(const VisibleRegion& view, const PolygonMesh& src, const PolygonMesh& rec) {
    std::vector<std::vector<Vec3>> loops;
    for (const std::vector<Point_3>& loop : view.point_loops()) {
      loops.emplace_back();
      for (const Point_3& p : loop) loops.back().push_back(to_vec(p));
    }
    return kernel_centroid(loops, src.unit_normal, to_vec(view.viewpoint), rec.unit_normal);
  }

  /// Whether v + δu lies in triangle node r for every small δ > 0: v in its closed triangle, and u
  /// pointing strictly inside across every edge whose line holds v. Exact, in the 2D frame.
  static bool heads_into(const PolygonMesh& m, NodeId r, const Vertex& v) {
    std::array<Point_2, 3> c = m.corners_2d(r);
    const Point_2& q = m.h.vertex(v.id).position;
    Point_2 ahead = project(v.p + v.u, m.axis, m.flip);
    for (std::size_t k = 0; k < 3; ++k) {
      Sign side = orientation(c[k], c[(k + 1) % 3], q);
      if (side == Sign::negative) return false;
      if (side == Sign::zero && orientation(c[k], c[(k + 1) % 3], ahead) != Sign::positive) return false;
    }
    return true;
  }

  static void count_view(const VisibleRegion& view, ViewCounters& counts) {
    DegeneracyCounts d = view.degeneracies();
    for (Degeneracy g : DegeneracyCounts::all()) counts.tags.add(g, d[g]);
    counts.region_vertices += view.vertex_count();
    counts.unoccluded += view.unoccluded;
    counts.candidates += static_cast<std::uint64_t>(view.candidates);
    counts.blockers += static_cast<std::uint64_t>(view.blockers);
  }

  /// Views not computed yet, on all threads; each request writes its own slot.
  void compute_views(const std::vector<ViewRequest>& todo, std::vector<ViewValue>& ff) {
    ff.assign(todo.size(), ViewValue{});
    const std::size_t threads = static_cast<std::size_t>(std::max(1, std::min<int>(m_o.threads, static_cast<int>(todo.size()))));
    std::vector<ViewCounters> counts(threads);
    PhaseProgress meter(&m_progress, "vdhr views", todo.size(), "views");
    parallel_for(
        todo.size(), static_cast<unsigned>(threads),
        [&](std::size_t i, unsigned t) {
          ff[i] = compute_view(todo[i], counts[t]);
          meter.advance();
        },
        // MPFR keeps constants (π, atan's tables) per thread: free them before the thread ends
        [&](unsigned) {
          if (m_o.mpfr_bits > 0) mpfr_free_cache();
        });
    for (const ViewCounters& c : counts) {
      for (Degeneracy g : DegeneracyCounts::all()) m_stats.degeneracies.add(g, c.tags[g]);
      m_stats.view_vertices += c.region_vertices;
      m_stats.view_candidates += c.candidates;
      m_stats.view_blockers += c.blockers;
      m_stats.views_unoccluded += c.unoccluded;
      m_stats.views_by_rays += c.by_rays;
      m_stats.views_inexact += c.inexact;
      m_stats.views_inexact_failed += c.inexact_failed;
      m_stats.rays += c.rays;
      m_stats.views_mpfr += c.mpfr;
      m_stats.views_double_only += c.double_only;
      m_stats.mpfr_max_difference = std::max(m_stats.mpfr_max_difference, c.mpfr_max_difference);
    }
    m_stats.views += todo.size();
  }


  /// Gather at every vertex from its tiling (views computed once per vertex and element), then
  /// B = E + ρ H. Returns the largest change of a vertex's radiosity relative to the largest
  /// reflected radiosity ρ H: relative to max B, a bright light (the Cornell box's is 50 times its
  /// walls) would stop the iteration while the interreflection is still far from converged.
  double gather() {
    // Which elements each vertex gathers from, and the views still missing
    std::vector<ViewRequest> todo;
    std::vector<std::vector<ViewRequest>> wanted(m_vertices.size());
    for (std::size_t vi = 0; vi < m_vertices.size(); ++vi) {
      const Vertex& v = m_vertices[vi];
      if (mean(m_meshes[static_cast<std::size_t>(v.mesh)].rho) <= 0) continue;
      wanted[vi] = tiling(static_cast<int>(vi));
      for (const ViewRequest& q : wanted[vi])
        if (!v.cache.count({q.source, q.s})) todo.push_back(q);
    }
    std::vector<ViewValue> ff;
    auto t0 = Clock::now();
    compute_views(todo, ff);
    m_seconds_views += std::chrono::duration<double>(Clock::now() - t0).count();
    for (std::size_t i = 0; i < todo.size(); ++i)
      m_vertices[static_cast<std::size_t>(todo[i].vertex)].cache.emplace(std::make_pair(todo[i].source, todo[i].s), ff[i]);
    // Sum with the radiosity pulled to each source element
    double change = 0, b_max = 0;
    for (std::size_t vi = 0; vi < m_vertices.size(); ++vi) {
      Vertex& v = m_vertices[vi];
      const PolygonMesh& m = m_meshes[static_cast<std::size_t>(v.mesh)];
      v.b_previous = v.b;
      v.h = {0, 0, 0};
      v.ff_sum = 0;
      v.gathered.clear();
      for (const ViewRequest& q : wanted[vi]) {
        const ViewValue& seen = v.cache.at({q.source, q.s});
        v.gathered.push_back({q.source, q.s, seen.ff});
        const PointLink& pl = v.gathered.back();
        Rgb bs = m_meshes[static_cast<std::size_t>(q.source)].b_seen(q.s, seen.weighted_centre);
        for (std::size_t c = 0; c < 3; ++c) v.h[c] += pl.ff * bs[c];
        v.ff_sum += pl.ff;
      }
      for (std::size_t c = 0; c < 3; ++c) {
        v.b[c] = m.emission[c] + m.rho[c] * v.h[c];
        change = std::max(change, std::abs(v.b[c] - v.b_previous[c]));
        b_max = std::max(b_max, m.rho[c] * v.h[c]);
      }
    }
    pull_all();
    return b_max > 0 ? change / b_max : 0;
  }

  /// Pull (Fig. 12): every node's radiosity, the area-weighted mean of its leaves' corner means.
  void pull_all() {
    for (PolygonMesh& m : m_meshes) {
      VertexField<Real> f(m.h.vertex_count(), 3);
      for (VertexId v = 0; v < m.h.vertex_count(); ++v)
        for (std::size_t c = 0; c < 3; ++c) f.at(v, c) = m_vertices[static_cast<std::size_t>(m.vertex[v])].b[c];
      m.node_b = pull(m.h, f);
      slopes(m);
    }
  }

  /// Every node's area centroid and slope: a leaf's gradient of its linear B, a subdivided node's
  /// the area mean of its children's (what a linear fit over it sees; a peak inside averages out).
  void slopes(PolygonMesh& m) const {
    m.node_centre.assign(m.node_b.size(), Vec3{0, 0, 0});
    m.node_slope.assign(m.node_b.size(), std::array<Vec3, 3>{});
    auto visit = [&](auto& self, NodeId n) -> double {
      if (m.h.is_leaf(n)) {
        const auto& c = m.h.corners(n);
        std::array<Vec3, 3> p;
        for (std::size_t k = 0; k < 3; ++k) p[k] = to_vec(m.lifted[c[k]]);
        const Vec3 e1{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]}, e2{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
        const Vec3 nrm{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        const double n2 = nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2];
        for (std::size_t i = 0; i < 3; ++i) m.node_centre[n][i] = (p[0][i] + p[1][i] + p[2][i]) / 3;
        if (!(n2 > 0)) return 0;
        for (std::size_t k = 0; k < 3; ++k) {
          // ∇λ_k = n × (p_{k+2} - p_{k+1}) / |n|²
          const Vec3& a = p[(k + 1) % 3];
          const Vec3& b = p[(k + 2) % 3];
          const Vec3 e{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
          const Vec3 g{(nrm[1] * e[2] - nrm[2] * e[1]) / n2, (nrm[2] * e[0] - nrm[0] * e[2]) / n2, (nrm[0] * e[1] - nrm[1] * e[0]) / n2};
          const Rgb& bk = m_vertices[static_cast<std::size_t>(m.vertex[c[k]])].b;
          for (std::size_t ch = 0; ch < 3; ++ch)
            for (std::size_t i = 0; i < 3; ++i) m.node_slope[n][ch][i] += bk[ch] * g[i];
        }
        return std::sqrt(n2) / 2;
      }
      double area = 0;
      for (NodeId kid : m.h.children(n)) {
        const double a = self(self, kid);
        area += a;
        for (std::size_t i = 0; i < 3; ++i) m.node_centre[n][i] += a * m.node_centre[kid][i];
        for (std::size_t ch = 0; ch < 3; ++ch)
          for (std::size_t i = 0; i < 3; ++i) m.node_slope[n][ch][i] += a * m.node_slope[kid][ch][i];
      }
      if (area > 0) {
        for (std::size_t i = 0; i < 3; ++i) m.node_centre[n][i] /= area;
        for (std::size_t ch = 0; ch < 3; ++ch)
          for (std::size_t i = 0; i < 3; ++i) m.node_slope[n][ch][i] /= area;
      }
      return area;
    };
    visit(visit, m.h.root());
  }

  // --- Refinement (paper sec. 5, 6.3) -------------------------------------------------------

  /// Display value (Ward's operator, ε_percep units) of a radiosity difference ρ ⊙ ΔB.
  double visible(const Rgb& rho, const Rgb& b, double ff) const {
    Rgb radiance;
    for (std::size_t c = 0; c < 3; ++c) radiance[c] = rho[c] * b[c] * ff / std::numbers::pi;
    return m_tone->display_value(m_tone->luminance(radiance));
  }

  /// The source element's points in double, for the oracle's unoccluded form factors.
  std::vector<Vec3> real_points(const PolygonMesh& src, NodeId s) const {
    std::vector<Vec3> pts;
    for (const Point_3& p : element(src, s).points) pts.push_back(to_vec(p));
    return pts;
  }

  /// Unoccluded point form factor from x (on the receiver) to a source element, in double.
  static double unoccluded(const PolygonMesh& rec, const Vec3& x, const PolygonMesh& src, std::span<const Vec3> pts) {
    // contour_form_factor_real takes at most 8 vertices: fan a larger (convex) element, the
    // contour integral being additive over the fan's triangles
    if (pts.size() <= 8) return contour_form_factor_real(pts, src.unit_normal, x, rec.unit_normal);
    double f = 0;
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
      std::array<Vec3, 3> t{pts[0], pts[k], pts[k + 1]};
      f += contour_form_factor_real(t, src.unit_normal, x, rec.unit_normal);
    }
    return f;
  }

  /// Whether a polygon's own emission already shows as full white in every channel: then nothing
  /// it receives can change what is seen, and its links are not refined.
  bool saturated(const PolygonMesh& m) const {
    Rgb radiance{m.emission[0] / std::numbers::pi, m.emission[1] / std::numbers::pi, m.emission[2] / std::numbers::pi};
    Rgb shown = m_tone->display_unclamped(radiance);
    return std::min({shown[0], shown[1], shown[2]}) >= 1;
  }

  enum class Split { none, receiver, source };

  /// What the oracle measures of a link, in double: the receiver's corners and centre, the source
  /// element's points, both areas, the disk-disk estimate and the unoccluded form factor at the centre.
  struct LinkGeometry {
    std::array<Vec3, 3> corner{};
    Vec3 centre{};
    std::vector<Vec3> source;
    double area_r = 0, area_s = 0, disk = 0, f_centre = 0;
    bool near = false; ///< closer than their sizes: the disk formula's cosines at the centres say little
  };

  LinkGeometry geometry(const Link& l) const {
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    const PolygonMesh& src = m_meshes[static_cast<std::size_t>(l.source)];
    LinkGeometry g;
    const auto& rc = rec.h.corners(l.r);
    for (std::size_t k = 0; k < 3; ++k) g.corner[k] = to_vec(rec.lifted[rc[k]]);
    for (std::size_t i = 0; i < 3; ++i) g.centre[i] = (g.corner[0][i] + g.corner[1][i] + g.corner[2][i]) / 3;
    g.source = real_points(src, l.s);
    g.area_r = rec.area(l.r);
    g.area_s = l.s == src.h.root() ? m_scene.polygons[static_cast<std::size_t>(src.index)].area : src.area(l.s);
    double r2 = 0;
    g.disk = disk_estimate(g.centre, rec.unit_normal, g.source, src.unit_normal, g.area_s, r2);
    g.near = r2 < 4 * (g.area_r + g.area_s);
    g.f_centre = unoccluded(rec, g.centre, src, g.source);
    return g;
  }

  /// Disk-disk estimate [HSA91] of the form factor from a receiver point (normal n_r) to a source
  /// of area a_s, between the point and the source's vertex centroid; r2 gets their squared distance.
  static double disk_estimate(const Vec3& x, const Vec3& n_r, std::span<const Vec3> source, const Vec3& n_s, double a_s,
                              double& r2) {
    Vec3 sc{0, 0, 0};
    for (const Vec3& p : source)
      for (std::size_t i = 0; i < 3; ++i) sc[i] += p[i] / static_cast<double>(source.size());
    Vec3 d{sc[0] - x[0], sc[1] - x[1], sc[2] - x[2]};
    r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double r = std::sqrt(r2);
    double cos_r = std::max(0.0, (d[0] * n_r[0] + d[1] * n_r[1] + d[2] * n_r[2]) / r);
    double cos_s = std::max(0.0, -(d[0] * n_s[0] + d[1] * n_s[1] + d[2] * n_s[2]) / r);
    return a_s * cos_r * cos_s / (std::numbers::pi * r2 + a_s);
  }

  /// The radiometric oracle: the largest difference between the unoccluded form factor at the
  /// receiver's centre and edge midpoints and its linear interpolation from the corners.
  static double interpolation_error(const PolygonMesh& rec, const PolygonMesh& src, const LinkGeometry& g) {
    std::array<double, 3> fc;
    for (std::size_t k = 0; k < 3; ++k) fc[k] = unoccluded(rec, g.corner[k], src, g.source);
    double worst = std::abs(g.f_centre - (fc[0] + fc[1] + fc[2]) / 3);
    for (std::size_t k = 0; k < 3; ++k) {
      Vec3 mid;
      for (std::size_t i = 0; i < 3; ++i) mid[i] = (g.corner[k][i] + g.corner[(k + 1) % 3][i]) / 2;
      worst = std::max(worst, std::abs(unoccluded(rec, mid, src, g.source) - (fc[k] + fc[(k + 1) % 3]) / 2));
    }
    return worst;
  }

  /// How far the radiosity of a subdivided source node strays from its mean: its parts' means and
  /// its corners' values (a vertex gathers the mean, so a receiver close to a dark corner of a
  /// bright wall would see it bright). Zero for a leaf: it cannot be refined.
  Rgb source_spread(const PolygonMesh& src, NodeId s, const std::vector<int>& corners) const {
    Rgb spread{0, 0, 0};
    const auto& kids = src.h.children(s);
    if (kids.empty()) return spread;
    Rgb bs = src.b_of(s);
    auto widen = [&](const Rgb& b) {
      for (std::size_t c = 0; c < 3; ++c) spread[c] = std::max(spread[c], std::abs(b[c] - bs[c]));
    };
    for (NodeId k : kids) widen(src.b_of(k));
    for (int v : corners)
      if (v >= 0) widen(m_vertices[static_cast<std::size_t>(v)].b);
    return spread;
  }

  /// A link's geometric measures, computed on the oracle's first look at it.
  LinkMeasures& measures(Link& l) const {
    if (l.measures) return *l.measures;
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    const PolygonMesh& src = m_meshes[static_cast<std::size_t>(l.source)];
    LinkGeometry g = geometry(l);
    LinkMeasures m;
    m.disk = g.disk;
    m.f_centre = g.f_centre;
    m.near = g.near;
    m.can_split_r = g.area_r / 4 >= m_min_area && rec.h.level(l.r) < 16;
    m.source = g.source;
    m.area_s = g.area_s;
    m.receiver_diameter = internal::diameter(g.corner);
    for (const Point_3& p : element(src, l.s).points) {
      std::optional<VertexId> v = src.h.find_vertex(project(p, src.axis, src.flip));
      m.source_vertices.push_back(v ? src.vertex[*v] : -1);
    }
    l.measures = std::move(m);
    return *l.measures;
  }

  /// An event a receiver node may be cut along, with its estimated ΔB (display units).
  struct RankedEvent {
    double delta_b = 0;
    const internal::OracleEvent* event = nullptr;
  };

  /// The events of the link's polygon pair, or nullptr where the event finder failed on them
  /// (counted; the link then falls back to refining wherever something may block).
  internal::EventOracle& event_oracle() {
    if (!m_events) {
      std::vector<std::pair<int, bool>> frames;
      for (const PolygonMesh& m : m_meshes) frames.emplace_back(m.axis, m.flip);
      m_events = std::make_unique<internal::EventOracle>(m_scene, *m_skeleton, m_viewer, std::move(frames));
    }
    return *m_events;
  }

  const std::vector<internal::OracleEvent>* pair_events(const Link& l) {
    if (m_event_failures.count({l.source, l.receiver})) return nullptr;
    auto t0 = Clock::now();
    try {
      const std::vector<internal::OracleEvent>& e = event_oracle().events(l.source, l.receiver);
      m_seconds_events += std::chrono::duration<double>(Clock::now() - t0).count();
      return &e;
    } catch (const std::exception&) {
      m_event_failures.insert({l.source, l.receiver});
      ++m_stats.event_pairs_failed;
      return nullptr;
    }
  }

  /// The visibility oracle (paper sec. 6.3, Fig. 23): the events between the link's polygons
  /// that a blocker of its complete list generates, that cross the receiver node's interior, and
  /// whose shadow ΔB = B_unoc · shadow_factor is visible; pruned as early as each estimate allows
  /// (the unoccluded estimate, then ΔB, then the exact crossing test). nullopt: no events known.
  std::optional<std::vector<RankedEvent>> visible_events(const Link& l, double unoccluded) {
    const std::vector<internal::OracleEvent>* events = pair_events(l);
    if (!events) return std::nullopt;
    std::vector<RankedEvent> out;
    if (unoccluded <= m_o.eps) return out;
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    const LinkMeasures& g = *l.measures;
    const std::array<Point_2, 3> tri = rec.corners_2d(l.r);
    for (const internal::OracleEvent& e : *events) {
      bool listed = std::any_of(e.blocker_polygons.begin(), e.blocker_polygons.end(), [&](int b) {
        return std::binary_search(l.blockers.begin(), l.blockers.end(), b);
      });
      if (!listed) continue; // the list is complete: this blocker meets no segment between the elements
      double delta_b = unoccluded * internal::shadow_factor(e, g.source, g.area_s, g.receiver_diameter);
      if (delta_b <= m_o.eps) continue;
      if (!internal::meets_interior(e, tri)) continue;
      out.push_back({delta_b, &e});
    }
    return out;
  }

  /// Where an object stands on the receiver, its foot is a discontinuity of the radiosity itself
  /// (lit beside the object, dark under it), and a vertex on it carries the outside's one-sided
  /// limit: a node with such a corner interpolates that value over whatever lies on the other
  /// side, which no event crossing its interior reveals. The spread of the form factors its
  /// corners gathered from the link's source, if a corner is such a vertex (else 0).
  double contact_spread(const Link& l) const {
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    const auto& c = rec.h.corners(l.r);
    bool contact = false;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (VertexId id : c) {
      const Vertex& v = m_vertices[static_cast<std::size_t>(rec.vertex[id])];
      contact = contact || v.on_other;
      double f = 0;
      for (const PointLink& p : v.gathered)
        if (p.source == l.source) f += p.ff;
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    return contact ? hi - lo : 0;
  }

  /// The perceptual oracle for one link (paper sec. 6.3): the disk-disk estimate prunes; the
  /// radiometric oracle compares the unoccluded form factor at the centre and edge midpoints with
  /// its linear interpolation; the visibility oracle refines a link crossed by an event whose
  /// shadow would be visible (`events` gets them, for the discontinuities); a subdivided source
  /// whose radiosity varies visibly is refined.
  /// Whether the oracle looks further at a link: its receiver can still take light, and the
  /// disk-disk estimate of its transfer is visible (or the elements are too near for it).
  bool worth_a_look(Link& l) {
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    if (saturated(rec)) return false;
    const LinkMeasures& g = measures(l);
    return g.near || visible(rec.rho, m_meshes[static_cast<std::size_t>(l.source)].b_of(l.s), g.disk) >= m_o.eps;
  }

  Split oracle(Link& l, std::vector<RankedEvent>& events) {
    const PolygonMesh& rec = m_meshes[static_cast<std::size_t>(l.receiver)];
    const PolygonMesh& src = m_meshes[static_cast<std::size_t>(l.source)];
    if (!worth_a_look(l)) return Split::none;
    Rgb bs = src.b_of(l.s);
    LinkMeasures& g = measures(l);
    if (g.can_split_r) {
      // The events first, whatever else asks for the split: a node cut for any reason is cut
      // along the visible events that cross it
      if (!l.blockers.empty()) {
        const double unoccluded = visible(rec.rho, bs, std::max(g.f_centre, g.disk));
        std::optional<std::vector<RankedEvent>> seen = visible_events(l, unoccluded);
        if (!seen && unoccluded > m_o.eps) return Split::receiver; // no events: wherever something may block
        if (seen && !seen->empty()) {
          events = std::move(*seen);
          return Split::receiver;
        }
        if (visible(rec.rho, bs, contact_spread(l)) > m_o.eps) return Split::receiver;
      }
      if (!g.interpolation) g.interpolation = interpolation_error(rec, src, geometry(l));
      if (visible(rec.rho, bs, *g.interpolation) > m_o.eps) return Split::receiver;
    }
    if (visible(rec.rho, source_spread(src, l.s, g.source_vertices), std::max(g.disk, g.f_centre)) > m_o.eps)
      return Split::source;
    return Split::none;
  }

  /// At most this many discontinuities cut one receiver node per iteration, the highest ΔB first
  /// (the paper's ranking, sec. 6.3): more would make slivers of triangles the next iterations
  /// can still cut where they matter.
  static constexpr std::size_t kInsertionsPerNode = 3;

  /// Cut receiver node n of mesh m along the pieces of its highest-ranked events inside it (all
  /// its sources together; each event once), exactly. False if no piece went in (the caller
  /// splits n regularly instead).
  bool insert_discontinuities(PolygonMesh& m, NodeId n, std::vector<RankedEvent> ranked) {
    std::sort(ranked.begin(), ranked.end(), [](const RankedEvent& a, const RankedEvent& b) {
      if (a.delta_b != b.delta_b) return a.delta_b > b.delta_b;
      return std::pair{a.event->source, a.event->index} < std::pair{b.event->source, b.event->index};
    });
    const std::array<Point_2, 3> tri = m.corners_2d(n);
    std::set<const internal::OracleEvent*> done;
    bool any = false;
    for (const RankedEvent& r : ranked) {
      if (done.size() == kInsertionsPerNode || !m.h.is_alive(n)) break;
      if (!done.insert(r.event).second) continue;
      for (const std::array<Point_2, 2>& piece : internal::pieces_inside(*r.event, tri)) {
        if (!m.h.is_alive(n)) break;
        try {
          m.h.insert_segment(piece[0], piece[1], r.event->provenance, n);
          ++m_stats.discontinuity_segments;
          m_stats.coincident_discontinuity_segments += r.event->coincident;
          any = true;
        } catch (const std::invalid_argument&) {
          ++m_stats.discontinuity_segments_skipped; // not inside the node after all: counted, never hidden
        }
      }
    }
    return any;
  }

  /// One round of refineLinks (Fig. 14, 22): decide every link, subdivide the receivers asked
  /// for, move the links to the children, and re-home the links whose nodes a retriangulation
  /// replaced. Subdivision is regular (at the edge midpoints) in the first two iterations; from
  /// the third, a node crossed by visible events is cut along them (sec. 6.2), unless
  /// discontinuities are off. Returns the links refined.
  /// The events of every polygon pair whose links the oracle will read them for this iteration,
  /// found on the threads ahead of the oracle's serial pass (the same events, whatever the count).
  void prefetch_events() {
    auto t0 = Clock::now();
    std::vector<std::pair<int, int>> pairs;
    for (Link& l : m_links)
      if (l.alive && !l.blockers.empty() && worth_a_look(l) && measures(l).can_split_r) pairs.emplace_back(l.source, l.receiver);
    if (pairs.empty()) return;
    event_oracle().prefetch(std::move(pairs), static_cast<unsigned>(m_o.threads), &m_progress);
    m_seconds_events += std::chrono::duration<double>(Clock::now() - t0).count();
  }

  /// Replace each refined link by links to the children of the node split: their blocker lists,
  /// each from the parent's complete list, on the threads; then, in decision order, each parent
  /// killed and its children linked, as one add_link after another would (a child link already
  /// there, perhaps the parent of a later decision, is kept and not doubled).
  void move_links_to_children(const std::vector<std::pair<int, Split>>& decisions) {
    struct ChildLink {
      int receiver = 0, source = 0;
      NodeId r = 0, s = 0;
      std::vector<int> blockers;
    };
    struct Move {
      int link = 0;
      Split split = Split::none;
      std::size_t first = 0, end = 0; ///< its children in `children`
    };
    std::vector<ChildLink> children;
    std::vector<Move> moves;
    for (const auto& [l, s] : decisions) {
      const Link& link = m_links[static_cast<std::size_t>(l)];
      if (!link.alive) continue;
      const HierarchicalTriangulation& rh = m_meshes[static_cast<std::size_t>(link.receiver)].h;
      const HierarchicalTriangulation& sh = m_meshes[static_cast<std::size_t>(link.source)].h;
      if (!rh.is_alive(link.r) || !sh.is_alive(link.s)) continue; // re-homed below
      std::vector<NodeId> kids = s == Split::receiver ? rh.children(link.r) : sh.children(link.s);
      if (kids.empty()) continue;
      moves.push_back({l, s, children.size(), children.size() + kids.size()});
      for (NodeId k : kids)
        children.push_back(s == Split::receiver ? ChildLink{link.receiver, link.source, k, link.s, {}}
                                                : ChildLink{link.receiver, link.source, link.r, k, {}});
    }
    auto t0 = Clock::now();
    parallel_for(moves.size(), static_cast<unsigned>(m_o.threads), [&](std::size_t i, unsigned) {
      const std::vector<int>& parent = m_links[static_cast<std::size_t>(moves[i].link)].blockers;
      if (parent.empty()) return;
      for (std::size_t k = moves[i].first; k < moves[i].end; ++k) {
        ChildLink& c = children[k];
        c.blockers = m_shafts.blocker_list(element(m_meshes[static_cast<std::size_t>(c.receiver)], c.r),
                                           element(m_meshes[static_cast<std::size_t>(c.source)], c.s), parent);
      }
    });
    m_seconds_lists += std::chrono::duration<double>(Clock::now() - t0).count();
    for (const Move& m : moves) {
      kill(m.link);
      ++(m.split == Split::receiver ? m_stats.receiver_refinements : m_stats.source_refinements);
      for (std::size_t k = m.first; k < m.end; ++k) {
        ChildLink& c = children[k];
        add_listed_link(c.receiver, c.r, c.source, c.s, std::move(c.blockers));
      }
    }
  }

  std::uint64_t refine(int iteration) {
    std::vector<std::pair<int, Split>> decisions;
    std::map<std::pair<int, NodeId>, std::vector<RankedEvent>> cuts; // (receiver, node) -> events
    prefetch_events();
    for (std::size_t l = 0; l < m_links.size(); ++l) {
      if (!m_links[l].alive) continue;
      std::vector<RankedEvent> events;
      Split s = oracle(m_links[l], events);
      if (s == Split::none) continue;
      decisions.emplace_back(static_cast<int>(l), s);
      if (!events.empty()) {
        auto& c = cuts[{m_links[l].receiver, m_links[l].r}];
        c.insert(c.end(), events.begin(), events.end());
      }
    }
    const bool discontinuities = m_o.discontinuities && iteration >= 3;
    // Subdivide the receiver nodes, polygon by polygon
    std::map<int, std::set<NodeId>> subdivide;
    for (const auto& [l, s] : decisions)
      if (s == Split::receiver) subdivide[m_links[static_cast<std::size_t>(l)].receiver].insert(m_links[static_cast<std::size_t>(l)].r);
    for (auto& [mi, nodes] : subdivide) {
      PolygonMesh& m = m_meshes[static_cast<std::size_t>(mi)];
      for (NodeId n : nodes) {
        if (!m.h.is_alive(n) || !m.h.is_leaf(n)) continue;
        auto cut = cuts.find({mi, n});
        if (discontinuities && cut != cuts.end() && insert_discontinuities(m, n, cut->second)) continue;
        std::array<Point_2, 3> c = m.corners_2d(n);
        for (std::size_t k = 0; k < 3; ++k) {
          if (!m.h.is_alive(n)) break;
          Point_2 mid{(c[k].x + c[(k + 1) % 3].x) / 2, (c[k].y + c[(k + 1) % 3].y) / 2};
          m.h.insert_point(mid, Provenance{ProvenanceKind::grid, {}}, n);
        }
      }
      add_new_vertices(m);
    }
    move_links_to_children(decisions);
    rehome_dead_links();
    pull_all(); // the new nodes' radiosity, from their vertices' interpolated values
    return decisions.size();
  }

  // --- Light maxima (paper sec. 6.2.1) -----------------------------------------------------

  /// Before the first refinement, on every receiver that reflects, for each polygon it exchanges
  /// with whose transfer the disk-disk estimate says is visible (emitters, and surfaces the coarse
  /// lighting lit: the maxima of indirect light too), the maximum of that source's unoccluded
  /// radiosity over the receiver, by gradient ascent in the receiver's plane; inserted where its
  /// contribution is visible, strictly inside the receiver and away from its vertices, rounded to
  /// the double it was found at (an exact dyadic point), with provenance `maximum` naming the
  /// source. The new vertices gather with the rest in the next gather.
  void insert_maxima() {
    m_tone = oracle_tone_map();
    bool any = false;
    for (PolygonMesh& r : m_meshes) {
      if (mean(r.rho) <= 0) continue;
      std::vector<int> sources;
      for (NodeId n : r.h.nodes_at_level(0))
        if (n < r.links_at.size()) // a polygon nothing faces has no link, nor room for one
          for (int l : r.links_at[n]) sources.push_back(m_links[static_cast<std::size_t>(l)].source);
      std::sort(sources.begin(), sources.end());
      sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
      bool inserted = false;
      for (int si : sources) {
        std::optional<Point_2> at = maximum_of(r, m_meshes[static_cast<std::size_t>(si)]);
        if (!at) continue;
        r.h.insert_point(*at, Provenance{ProvenanceKind::maximum,
                                         {static_cast<std::uint32_t>(m_scene.polygons[static_cast<std::size_t>(si)].number)}});
        ++m_stats.maxima;
        inserted = true;
      }
      if (inserted) {
        add_new_vertices(r);
        any = true;
      }
    }
    if (!any) return;
    rehome_dead_links();
    pull_all();
  }

  /// The point of receiver r where source s's unoccluded transfer peaks, if that is visible and
  /// lies strictly inside r, away from r's vertices (1% of r's size); in r's 2D frame.
  std::optional<Point_2> maximum_of(const PolygonMesh& r, const PolygonMesh& s) const {
    const Rgb bs = s.b_of(s.h.root());
    const Polygon& rp = m_scene.polygons[static_cast<std::size_t>(r.index)];
    const Polygon& sp = m_scene.polygons[static_cast<std::size_t>(s.index)];
    std::vector<Vec3> source = real_points(s, s.h.root());
    std::vector<Point_3> outline3 = m_scene.points_of(rp);
    Vec3 centroid{0, 0, 0};
    for (const Point_3& q : outline3)
      for (std::size_t i = 0; i < 3; ++i) centroid[i] += to_real(i == 0 ? q.x : i == 1 ? q.y : q.z) / static_cast<double>(outline3.size());
    double r2 = 0;
    if (visible(r.rho, bs, disk_estimate(centroid, r.unit_normal, source, s.unit_normal, sp.area, r2)) < m_o.eps) return std::nullopt;
    // The receiver in its 2D frame; a step is taken only to a point it holds (exact test of the
    // step's dyadic point), and the search lifts 2D points in double
    std::vector<Point_2> exact_outline;
    std::vector<std::array<double, 2>> outline;
    for (const Point_3& q : outline3) {
      exact_outline.push_back(project(q, r.axis, r.flip));
      outline.push_back({to_real(exact_outline.back().x), to_real(exact_outline.back().y)});
    }
    auto inside = [&](const std::array<double, 2>& q) {
      return bounded_side(exact_outline, Point_2{Rational(q[0]), Rational(q[1])}) == BoundedSide::inside;
    };
    auto f = [&](const std::array<double, 2>& q) { return unoccluded(r, r.lift(q), s, source); };
    // Start below the source's centroid if that lies in r, else at r's centroid
    const double size = std::sqrt(rp.area);
    std::array<double, 2> x{0, 0};
    for (const auto& q : outline) x = {x[0] + q[0] / static_cast<double>(outline.size()), x[1] + q[1] / static_cast<double>(outline.size())};
    Vec3 sc{0, 0, 0};
    for (const Vec3& q : source)
      for (std::size_t i = 0; i < 3; ++i) sc[i] += q[i] / static_cast<double>(source.size());
    Point_2 below = project(Point_3{Rational(sc[0]), Rational(sc[1]), Rational(sc[2])}, r.axis, r.flip);
    if (std::array<double, 2> b{to_real(below.x), to_real(below.y)}; inside(b)) x = b;
    double fx = f(x), step = 0.1 * size;
    const double h = 1e-5 * size;
    for (int k = 0; k < 500 && step > 1e-7 * size; ++k) {
      std::array<double, 2> g{(f({x[0] + h, x[1]}) - f({x[0] - h, x[1]})) / (2 * h), (f({x[0], x[1] + h}) - f({x[0], x[1] - h})) / (2 * h)};
      double len = std::hypot(g[0], g[1]);
      if (!(len > 0)) break;
      std::array<double, 2> y{x[0] + step * g[0] / len, x[1] + step * g[1] / len};
      double fy = inside(y) ? f(y) : -1;
      if (fy > fx) {
        x = y;
        fx = fy;
        step *= 1.5;
      } else {
        step *= 0.5;
      }
    }
    if (visible(r.rho, bs, fx) < m_o.eps) return std::nullopt;
    // Strictly inside, and not at a place the mesh already samples
    for (std::size_t k = 0; k < outline.size(); ++k)
      if (segment_distance(x, outline[k], outline[(k + 1) % outline.size()]) < 0.01 * size) return std::nullopt;
    for (VertexId v = 0; v < r.h.vertex_count(); ++v) {
      const Point_2& q = r.h.vertex(v).position;
      if (std::hypot(to_real(q.x) - x[0], to_real(q.y) - x[1]) < 0.01 * size) return std::nullopt;
    }
    return Point_2{Rational(x[0]), Rational(x[1])};
  }

  static double segment_distance(const std::array<double, 2>& q, const std::array<double, 2>& a, const std::array<double, 2>& b) {
    double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? std::clamp(((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(q[0] - a[0] - t * dx, q[1] - a[1] - t * dy);
  }

  void kill(int l) {
    Link& link = m_links[static_cast<std::size_t>(l)];
    link.alive = false;
    auto& at = m_meshes[static_cast<std::size_t>(link.receiver)].links_at[link.r];
    at.erase(std::remove(at.begin(), at.end(), l), at.end());
  }

  /// The live children of a dead node's parent that share interior with it: what now covers it.
  static std::vector<NodeId> replacements(const PolygonMesh& m, NodeId dead) {
    std::vector<NodeId> out;
    std::optional<NodeId> parent = m.h.parent(dead);
    if (!parent) return out;
    std::array<Point_2, 3> d = m.corners_2d(dead);
    for (NodeId c : m.h.children(*parent))
      if (interiors_meet(d, m.corners_2d(c))) out.push_back(c);
    return out;
  }

  /// Anchoring retriangulates a node whose children are all leaves, replacing some of them: a
  /// link at a replaced node goes to the new nodes covering it (receiver or source side).
  void rehome_dead_links() {
    for (std::size_t l = 0; l < m_links.size(); ++l) {
      Link link = m_links[l];
      if (!link.alive) continue;
      const PolygonMesh& rm = m_meshes[static_cast<std::size_t>(link.receiver)];
      const PolygonMesh& sm = m_meshes[static_cast<std::size_t>(link.source)];
      bool r_dead = !rm.h.is_alive(link.r), s_dead = !sm.h.is_alive(link.s);
      if (!r_dead && !s_dead) continue;
      kill(static_cast<int>(l));
      std::vector<NodeId> rs = r_dead ? replacements(rm, link.r) : std::vector<NodeId>{link.r};
      std::vector<NodeId> ss = s_dead ? replacements(sm, link.s) : std::vector<NodeId>{link.s};
      for (NodeId r : rs)
        for (NodeId s : ss) add_link(link.receiver, r, link.source, s, nullptr); // the new nodes may reach past the old
    }
  }

  /// Ward's operator at the current solution's adaptation (paper sec. 6.1: the log-average
  /// without the primary sources); a scene where every polygon emits (a white furnace) has no such
  /// surface, and adapts to all of them instead.
  ToneMap oracle_tone_map() const {
    SolutionMesh mesh = solution_mesh();
    bool any_dark = std::find(mesh.triangle_emitter.begin(), mesh.triangle_emitter.end(), false) != mesh.triangle_emitter.end();
    if (!any_dark) std::fill(mesh.triangle_emitter.begin(), mesh.triangle_emitter.end(), false);
    return ToneMap::for_solution(mesh, m_o.tone);
  }

  // --- Outputs ------------------------------------------------------------------------------

  SolutionMesh solution_mesh() const {
    SolutionMesh out;
    for (const PolygonMesh& m : m_meshes) {
      std::vector<int> index(m.h.vertex_count(), -1);
      bool emitter = mean(m.emission) > 0;
      for (NodeId leaf : m.h.leaves()) {
        std::array<int, 3> tri;
        const auto& c = m.h.corners(leaf);
        for (std::size_t k = 0; k < 3; ++k) {
          if (index[c[k]] < 0) {
            index[c[k]] = static_cast<int>(out.positions.size());
            const Vertex& v = m_vertices[static_cast<std::size_t>(m.vertex[c[k]])];
            Vec3 p = to_vec(v.p);
            out.positions.push_back({p[0], p[1], p[2]});
            out.radiance.push_back({v.b[0] / std::numbers::pi, v.b[1] / std::numbers::pi, v.b[2] / std::numbers::pi});
          }
          tri[k] = index[c[k]];
        }
        out.triangles.push_back(tri);
        out.triangle_polygon.push_back(m_scene.polygons[static_cast<std::size_t>(m.index)].number);
        out.triangle_level.push_back(m.h.level(leaf));
        out.triangle_emitter.push_back(emitter);
      }
    }
    return out;
  }

  /// Which leaf edges lie on a mesh constraint, in solution_mesh's triangle order: a
  /// discontinuity (a visual event's piece) or a contact; exact, after a bounding-box prefilter.
  std::vector<std::array<SolutionMesh::EdgeKind, 3>> constraint_edges() const {
    using Kind = SolutionMesh::EdgeKind;
    struct Segment {
      Point_2 a, b;
      std::array<double, 4> box; ///< x and y ranges, widened by a relative 1e-9 (a prefilter only)
      Kind kind;
    };
    auto widened = [](double lo, double hi) {
      const double margin = 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)});
      return std::pair{lo - margin, hi + margin};
    };
    auto on_segment = [](const Segment& c, const Point_2& p) {
      if (orientation(c.a, c.b, p) != Sign::zero) return false;
      return sgn((p.x - c.a.x) * (p.x - c.b.x) + (p.y - c.a.y) * (p.y - c.b.y)) <= 0;
    };
    std::vector<std::array<Kind, 3>> out;
    for (const PolygonMesh& m : m_meshes) {
      std::vector<Segment> segments;
      for (const MeshConstraint& k : m.h.constraints()) {
        const bool contact = k.provenance.generators.size() == 1 &&
                             internal::generator_kind(k.provenance.generators[0]) == internal::GeneratorCode::polygon;
        const auto [x0, x1] = widened(std::min(to_real(k.a.x), to_real(k.b.x)), std::max(to_real(k.a.x), to_real(k.b.x)));
        const auto [y0, y1] = widened(std::min(to_real(k.a.y), to_real(k.b.y)), std::max(to_real(k.a.y), to_real(k.b.y)));
        segments.push_back({k.a, k.b, {x0, x1, y0, y1}, contact ? Kind::contact : Kind::discontinuity});
      }
      for (NodeId leaf : m.h.leaves()) {
        std::array<Kind, 3> kinds{Kind::free, Kind::free, Kind::free};
        const auto& c = m.h.corners(leaf);
        for (std::size_t e = 0; e < 3; ++e) {
          const Point_2 &a = m.h.vertex(c[e]).position, &b = m.h.vertex(c[(e + 1) % 3]).position;
          const double ax = to_real(a.x), ay = to_real(a.y), bx = to_real(b.x), by = to_real(b.y);
          for (const Segment& k : segments) {
            const bool in_box = std::min(ax, bx) >= k.box[0] && std::max(ax, bx) <= k.box[1] && std::min(ay, by) >= k.box[2] &&
                                std::max(ay, by) <= k.box[3];
            if (!in_box || kinds[e] == Kind::discontinuity || k.kind <= kinds[e]) continue;
            if (on_segment(k, a) && on_segment(k, b)) kinds[e] = k.kind;
          }
        }
        out.push_back(kinds);
      }
    }
    return out;
  }

  void energy(VdhrResult& out) const;
  void effects(VdhrResult& out) const;
  void count(VdhrResult& out) const;

  const Scene& m_scene;
  VdhrOptions m_o;
  VdhrProgress m_progress;
  ExactViewer m_viewer;
  ShaftCuller m_shafts;
  std::vector<Contact> m_contacts;
  std::unique_ptr<Skeleton> m_skeleton;
  std::unique_ptr<internal::EventOracle> m_events; ///< built on the oracle's first look at an occluded link
  VisiblePairs m_pairs;
  std::unique_ptr<RayCaster> m_rays;       ///< --ff rays:N only
  std::unique_ptr<DoubleViewer> m_double; ///< --predicates inexact only
  std::vector<PolygonMesh> m_meshes;
  std::vector<Vertex> m_vertices;
  std::vector<Link> m_links;
  std::optional<ToneMap> m_tone;
  double m_total_area = 0, m_min_area = 0;
  double m_seconds_lists = 0, m_seconds_views = 0, m_seconds_events = 0; ///< inside the phases
  std::set<std::pair<int, int>> m_event_failures; ///< (source, receiver) pairs the event finder failed on
  bool m_reflects = false;
  VdhrStats m_stats;
};

void Solver::energy(VdhrResult& out) const {
  // Over every leaf, B and H linear between the corners: emitted E·A, absorbed (1-ρ)·H̄·A; the
  // power arriving anywhere is Σ H̄·A, so what left the surfaces and arrived nowhere escaped.
  double arrived[3] = {0, 0, 0}, left[3] = {0, 0, 0};
  for (const PolygonMesh& m : m_meshes)
    for (NodeId leaf : m.h.leaves()) {
      double a = m.area(leaf);
      const auto& c = m.h.corners(leaf);
      for (std::size_t k = 0; k < 3; ++k) {
        double h = 0, b = 0;
        for (VertexId v : c) {
          h += m_vertices[static_cast<std::size_t>(m.vertex[v])].h[k] / 3;
          b += m_vertices[static_cast<std::size_t>(m.vertex[v])].b_previous[k] / 3;
        }
        out.emitted_rgb[k] += m.emission[k] * a;
        out.absorbed_rgb[k] += (1 - m.rho[k]) * h * a;
        arrived[k] += h * a;
        left[k] += b * a;
      }
      // A_r F_rs from the corners' point form factors, per source polygon
      std::map<int, double> f;
      for (VertexId v : c) {
        const Vertex& x = m_vertices[static_cast<std::size_t>(m.vertex[v])];
        for (const PointLink& pl : x.gathered) f[pl.source] += pl.ff / 3;
      }
      for (const auto& [s, value] : f) out.area_form_factors[{m.index, s}] += a * value;
    }
  // Receivers that reflect nothing do not gather (nothing they receive can be seen), so what
  // they absorb counts as escaped here
  for (std::size_t k = 0; k < 3; ++k) out.escaped_rgb[k] = std::max(0.0, left[k] - arrived[k]);
  out.energy.emitted_w = mean(out.emitted_rgb);
  out.energy.absorbed_w = mean(out.absorbed_rgb);
  out.energy.escaped_w = mean(out.escaped_rgb);
}

void Solver::effects(VdhrResult& out) const {
  const VdhrStats& s = m_stats;
  out.effects.push_back({"transfers between polygons facing each other", true, s.pairs_facing, "both fronts see each other"});
  out.effects.push_back({"transfers between polygons no line joins", false, s.pairs_hidden,
                         "facing, but no node of the Visibility Skeleton reaches both"});
  out.effects.push_back({"transfers between polygons facing away", false, s.pairs_facing_away,
                         "exact plane test: no point of one is in front of the other"});
  out.effects.push_back({"transfers to polygons that reflect nothing", false, s.pairs_black_receiver,
                         "Kd = 0: the receiver's radiosity is its emission whatever arrives"});
  out.effects.push_back({"radiosity jumps where polygons touch", s.contact_segments > 0, s.contact_segments,
                         s.contact_segments > 0 ? "contact segments and flush outlines are constraints of the level-0 meshes"
                                                : "no polygons touch along a segment or overlap"});
  if (s.contact_segments_skipped > 0)
    out.effects.push_back({"radiosity jumps where polygons touch", false, s.contact_segments_skipped,
                           "the contact's witness segment does not lie inside the polygon (a non-convex one): no constraint"});
  if (m_o.mpfr_bits > 0) {
    std::ostringstream why;
    why << "the contour formula at " << m_o.mpfr_bits << " bits on each exact view, rounded once to double; largest "
        << "difference from the double evaluation " << s.mpfr_max_difference;
    out.effects.push_back({"form factors in MPFR", true, s.views_mpfr, why.str()});
    out.effects.push_back({"form factors in MPFR", false, s.views_double_only,
                           "one-sided limits at vertices in the source's plane: their limit directions are summed in double"});
  }
  if (m_o.ff_rays > 0)
    out.effects.push_back({"visibility by shadow rays", true, s.views_by_rays,
                           std::to_string(m_o.ff_rays) + " rays per (vertex, source element) with a non-empty blocker list (--ff rays), " +
                               std::to_string(s.rays) + " rays in all: inexact, for comparison"});
  out.effects.push_back({"light maxima", m_o.maxima, s.maxima,
                         m_o.maxima ? "the peaks of each visible source's unoccluded radiosity on its receivers, made vertices before "
                                      "the first refinement (paper sec. 6.2.1)"
                                    : "--no-maxima"});
  if (m_o.inexact) {
    out.effects.push_back({"views in floating point", true, s.views_inexact - s.views_inexact_failed,
                           "--predicates inexact: views with blockers clipped, projected and subtracted in double (convex pieces), "
                           "the skeleton's nodes traced in double: inexact, for comparison"});
    if (s.views_inexact_failed > 0)
      out.effects.push_back({"views in floating point", false, s.views_inexact_failed,
                             "rounding left a clipped blocker point in the viewpoint's plane: the exact view stood in"});
  }
  out.effects.push_back({"occlusion in views at vertices", true, s.views - s.views_unoccluded - s.views_by_rays,
                         "a polygon of the link's complete blocker list hides part of the source element"});
  out.effects.push_back({"occlusion in views at vertices", false, s.views_unoccluded,
                         "nothing hides the source element (empty blocker list, or no listed polygon cuts the view): unoccluded form factor"});
  out.effects.push_back({"interreflection", m_reflects, static_cast<std::uint64_t>(s.iterations),
                         m_reflects ? "surfaces reflect light (Kd > 0): gathered to convergence"
                                    : "no surface reflects light (every Kd is 0): emission only"});
}

void Solver::count(VdhrResult& out) const {
  VdhrStats& s = out.stats;
  for (const Link& l : m_links) s.polygon_polygon_links += l.alive;
  for (const Vertex& v : m_vertices) s.point_polygon_links += v.gathered.size();
  s.vertices = m_vertices.size();
  for (const PolygonMesh& m : m_meshes) s.leaves += m.h.leaves().size();
  for (const Vertex& v : m_vertices) {
    const PolygonMesh& m = m_meshes[static_cast<std::size_t>(v.mesh)];
    VdhrVertex r;
    r.polygon = v.mesh;
    r.id = v.id;
    r.position = v.p;
    r.provenance = m.h.vertex(v.id).provenance;
    r.radiosity = v.b;
    r.irradiance = v.h;
    r.form_factor_sum = v.ff_sum;
    r.sources = v.gathered.size();
    out.vertices.push_back(std::move(r));
  }
  for (const PolygonMesh& m : m_meshes) {
    for (NodeId leaf : m.h.leaves()) {
      const auto& c = m.h.corners(leaf);
      out.leaves.push_back({m.index, {static_cast<std::size_t>(m.vertex[c[0]]), static_cast<std::size_t>(m.vertex[c[1]]),
                                      static_cast<std::size_t>(m.vertex[c[2]])}});
    }
    for (const MeshConstraint& k : m.h.constraints()) out.constraints.push_back({m.index, m.lift(k.a), m.lift(k.b), k.provenance});
  }
}

VdhrResult Solver::run() {
  VdhrResult out;
  auto t0 = Clock::now();
  auto lap = [&](const std::string& phase) {
    auto now = Clock::now();
    m_stats.timings.emplace_back(phase, std::chrono::duration<double>(now - t0).count());
    t0 = now;
  };
  auto say = [&](const std::string& line) {
    if (m_progress) m_progress(line);
  };
  build_meshes();
  m_min_area = m_o.min_area * m_total_area;
  for (const PolygonMesh& m : m_meshes) m_reflects = m_reflects || mean(m.rho) > 0;
  pull_all();
  lap("meshes");
  find_visible_pairs();
  lap("skeleton");
  initial_links();
  lap("initial_links");

  // Coarse lighting (paper sec. 4.1): gathers at the original vertices
  int passes = m_reflects ? m_o.coarse_passes : 1;
  double change = 0;
  for (int k = 0; k < passes; ++k) change = gather();
  lap("coarse_lighting");
  say("vdhr coarse lighting: " + std::to_string(m_vertices.size()) + " vertices, " + std::to_string(m_stats.views) + " views");
  if (m_reflects && m_o.maxima && m_o.max_iterations > 0) {
    insert_maxima();
    lap("maxima");
  }

  m_stats.stop_reason = m_reflects ? "the iteration limit was reached" : "no surface reflects light: nothing to refine";
  for (int it = 1; m_reflects && it <= m_o.max_iterations; ++it) {
    m_tone = oracle_tone_map();
    std::uint64_t refined = refine(it);
    change = gather();
    m_stats.iterations = it;
    m_stats.last_change = change;
    lap("iteration_" + std::to_string(it));
    std::ostringstream os;
    os << "vdhr iteration " << it << ": " << m_vertices.size() << " vertices, " << refined << " links refined, "
       << m_stats.views << " views, change " << change;
    say(os.str());
    if (refined == 0 && change < m_o.tolerance) {
      m_stats.converged = true;
      std::ostringstream why;
      why << "converged: no link refined and the largest vertex change " << change << " is below the tolerance " << m_o.tolerance;
      m_stats.stop_reason = why.str();
      break;
    }
  }
  m_stats.last_change = change;
  m_stats.timings.emplace_back("of_which.blocker_lists", m_seconds_lists);
  m_stats.timings.emplace_back("of_which.views", m_seconds_views);
  m_stats.timings.emplace_back("of_which.events", m_seconds_events);
  m_stats.event_pairs = m_events ? m_events->pairs() : 0;
  out.mesh = solution_mesh();
  out.mesh.triangle_edges = constraint_edges();
  energy(out);
  effects(out);
  out.stats = m_stats;
  count(out);
  lap("output_mesh");
  out.stats.timings = m_stats.timings;
  return out;
}

} // namespace

VdhrResult solve_vdhr(const Scene& scene, const VdhrOptions& o, const VdhrProgress& progress) {
  if (!(o.eps > 0) || !std::isfinite(o.eps)) throw std::invalid_argument("--eps must be a positive number");
  if (!(o.min_area > 0 && o.min_area < 1)) throw std::invalid_argument("--min-area must lie in (0, 1)");
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance)) throw std::invalid_argument("--tolerance must be positive");
  if (o.max_iterations < 0) throw std::invalid_argument("--max-iterations must not be negative");
  if (o.coarse_passes < 1) throw std::invalid_argument("coarse passes must be at least 1");
  if (o.threads < 1) throw std::invalid_argument("--threads must be at least 1");
  Solver solver(scene, o, progress);
  return solver.run();
}

} // namespace penumbra
