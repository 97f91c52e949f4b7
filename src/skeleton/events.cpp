// Visibility events on a receiver from the skeleton's arcs (paper sec. 6.2-6.3). docs/design.md,
// "Events on a receiver".
#include "penumbra/skeleton/events.hpp"

#include "penumbra/exact/bounded.hpp"
#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/point_location.hpp"
#include "penumbra/skeleton/internal/skeleton_scene.hpp"
#include "penumbra/view/element.hpp"
#include "penumbra/view/visible_region.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace penumbra {

std::string_view to_string(EventKind k) {
  switch (k) {
  case EventKind::umbra_boundary:
    return "umbra_boundary";
  case EventKind::light_boundary:
    return "light_boundary";
  case EventKind::penumbra_interior:
    return "penumbra_interior";
  }
  return "?";
}

std::string_view to_string(EventShape s) {
  switch (s) {
  case EventShape::segment:
    return "segment";
  case EventShape::conic:
    return "conic";
  }
  return "?";
}

std::string_view to_string(GeneratorRole r) {
  switch (r) {
  case GeneratorRole::source:
    return "source";
  case GeneratorRole::blocker:
    return "blocker";
  }
  return "?";
}

Point_2 ReceiverFrame::coordinates(const Point_3& x) const {
  Vector_3 w = x - origin;
  Rational a = dot(w, u) / dot(u, u), b = dot(w, v) / dot(v, v);
  return {a, b};
}

double polygon_diameter(const Scene& scene, int polygon) {
  const Polygon& p = scene.polygons[static_cast<std::size_t>(polygon)];
  double best = 0;
  for (int a : p.vertices)
    for (int b : p.vertices) {
      Vector_3 d = scene.vertices[static_cast<std::size_t>(a)] - scene.vertices[static_cast<std::size_t>(b)];
      best = std::max(best, std::sqrt(to_real(dot(d, d))));
    }
  return best;
}

namespace {

struct Plane {
  Vector_3 n;
  Point_3 o;
};

Plane plane_of(const Scene& scene, int f) {
  const Polygon& p = scene.polygons[static_cast<std::size_t>(f)];
  return {p.normal, scene.vertices[static_cast<std::size_t>(p.vertices.front())]};
}

std::optional<Point_3> hit(const Point_3& p, const Vector_3& d, const Plane& pl) {
  Rational nd = dot(pl.n, d);
  if (sgn(nd) == 0) return std::nullopt;
  Rational t = dot(pl.n, pl.o - p) / nd;
  return p + t * d;
}

std::optional<Rational> hit_parameter(const Point_3& p, const Vector_3& d, const Plane& pl) {
  Rational nd = dot(pl.n, d);
  if (sgn(nd) == 0) return std::nullopt;
  return dot(pl.n, pl.o - p) / nd;
}

std::optional<QuadraticPoint_3> hit(const QuadraticPoint_3& p, const QuadraticVector_3& d, const Plane& pl) {
  QuadraticVector_3 n = lift(pl.n);
  QuadraticNumber nd = dot(n, d);
  if (sign_of(nd) == Sign::zero) return std::nullopt;
  QuadraticNumber t = dot(n, lift(pl.o) - p) / nd;
  return p + t * d;
}

Real distance(const std::array<Real, 3>& a, const std::array<Real, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}
std::array<Real, 3> to_real3(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
std::array<Real, 3> to_real3(const QuadraticPoint_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

/// Distance from m to the segment [a, b], in double.
Real chord_distance(const Point_3& a, const Point_3& b, const Point_3& m) {
  auto A = to_real3(a), B = to_real3(b), M = to_real3(m);
  std::array<Real, 3> ab{B[0] - A[0], B[1] - A[1], B[2] - A[2]}, am{M[0] - A[0], M[1] - A[1], M[2] - A[2]};
  Real len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
  Real s = len2 > 0 ? std::clamp((ab[0] * am[0] + ab[1] * am[1] + ab[2] * am[2]) / len2, 0.0, 1.0) : 0.0;
  return distance({A[0] + s * ab[0], A[1] + s * ab[1], A[2] + s * ab[2]}, M);
}

/// The null vector of a 9 x 10 rational matrix of rank 9 (exact Gaussian elimination).
std::array<Rational, 10> null_vector(std::vector<std::array<Rational, 10>> rows) {
  std::vector<int> pivot_col;
  std::size_t r = 0;
  for (int c = 0; c < 10 && r < rows.size(); ++c) {
    std::size_t piv = r;
    while (piv < rows.size() && sgn(rows[piv][static_cast<std::size_t>(c)]) == 0) ++piv;
    if (piv == rows.size()) continue;
    std::swap(rows[r], rows[piv]);
    Rational inv = 1 / rows[r][static_cast<std::size_t>(c)];
    for (Rational& x : rows[r]) x *= inv;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (i == r || sgn(rows[i][static_cast<std::size_t>(c)]) == 0) continue;
      Rational f = rows[i][static_cast<std::size_t>(c)];
      for (std::size_t k = 0; k < 10; ++k) rows[i][k] -= f * rows[r][k];
    }
    pivot_col.push_back(c);
    ++r;
  }
  int free = -1;
  for (int c = 0; c < 10 && free < 0; ++c)
    if (std::find(pivot_col.begin(), pivot_col.end(), c) == pivot_col.end()) free = c;
  if (r != 9 || free < 0) throw std::logic_error("events: three skew lines lie on more than one quadric");
  std::array<Rational, 10> x{};
  x[static_cast<std::size_t>(free)] = 1;
  for (std::size_t i = 0; i < r; ++i)
    x[static_cast<std::size_t>(pivot_col[i])] = -rows[i][static_cast<std::size_t>(free)];
  return x;
}

/// Integer coefficients with no common factor, the first non-zero one positive.
std::vector<Rational> primitive(std::vector<Rational> c) {
  mpz_class l = 1, g = 0;
  for (const Rational& x : c) l = lcm(l, x.get_den());
  for (Rational& x : c) {
    x *= l;
    x.canonicalize();
    g = gcd(g, x.get_num());
  }
  int first_sign = 0;
  for (const Rational& x : c)
    if (sgn(x) != 0) {
      first_sign = sgn(x);
      break;
    }
  if (g == 0) return c;
  for (Rational& x : c) {
    x /= g;
    if (first_sign < 0) x = -x;
    x.canonicalize();
  }
  return c;
}

/// The regulus of lines meeting three pairwise skew lines, as the quadric through them, and its
/// trace on the receiver's plane.
struct Regulus {
  std::array<Point_3, 3> p;
  std::array<Vector_3, 3> u;

  /// Coefficients of x^2, y^2, z^2, xy, xz, yz, x, y, z, 1 of the unique quadric holding the three
  /// lines: it vanishes at three points of each (a quadratic along a line with three roots).
  std::array<Rational, 10> quadric() const {
    std::vector<std::array<Rational, 10>> rows;
    for (std::size_t k = 0; k < 3; ++k)
      for (int s = 0; s < 3; ++s) {
        Point_3 x = p[k] + Rational(s) * u[k];
        rows.push_back({x.x * x.x, x.y * x.y, x.z * x.z, x.x * x.y, x.x * x.z, x.y * x.z, x.x, x.y, x.z, Rational(1)});
      }
    return null_vector(std::move(rows));
  }

  /// The quadric on o + a U + b V: the six coefficients of a^2, ab, b^2, a, b, 1.
  std::vector<Rational> conic(const ReceiverFrame& f) const {
    std::array<Rational, 10> q = quadric();
    auto quad = [&](const Vector_3& a, const Vector_3& b) -> Rational { // the symmetric bilinear form
      return q[0] * a.x * b.x + q[1] * a.y * b.y + q[2] * a.z * b.z + q[3] * (a.x * b.y + a.y * b.x) / 2 +
             q[4] * (a.x * b.z + a.z * b.x) / 2 + q[5] * (a.y * b.z + a.z * b.y) / 2;
    };
    auto lin = [&](const Vector_3& a) -> Rational { return q[6] * a.x + q[7] * a.y + q[8] * a.z; };
    Vector_3 o = f.origin - Point_3{0, 0, 0};
    return primitive({quad(f.u, f.u), 2 * quad(f.u, f.v), quad(f.v, f.v), 2 * quad(o, f.u) + lin(f.u),
                      2 * quad(o, f.v) + lin(f.v), quad(o, o) + lin(o) + q[9]});
  }

  /// The transversal through the point of the first line at parameter t, on the receiver's plane.
  std::optional<Point_3> on_plane(const Rational& t, const Plane& pl) const {
    Point_3 x = p[0] + t * u[0];
    Vector_3 d = cross(cross(p[1] - x, u[1]), cross(p[2] - x, u[2]));
    if (d.is_zero()) return std::nullopt;
    return hit(x, d, pl);
  }

  /// Parameter on the first line where a node's line meets it.
  QuadraticNumber parameter(const Node& n) const {
    QuadraticPoint_3 p0 = lift(p[0]);
    QuadraticVector_3 u0 = lift(u[0]);
    QuadraticVector_3 du = cross(u0, n.direction);
    return dot(cross(n.point - p0, n.direction), du) / dot(du, du);
  }
};

Rational evaluate_conic(const std::vector<Rational>& c, const Point_2& x) {
  return c[0] * x.x * x.x + c[1] * x.x * x.y + c[2] * x.y * x.y + c[3] * x.x + c[4] * x.y + c[5];
}

/// The dyadic rational k/2^bits nearest x on the side `up` (ceiling) or not (floor); x irrational.
Rational dyadic(const QuadraticNumber& x, int bits, bool up) {
  mpz_class scale = 1;
  scale <<= bits;
  Rational guess(std::floor(to_real(x) * std::ldexp(1.0, bits)));
  mpz_class k = guess.get_num() / guess.get_den();
  auto at = [&](const mpz_class& j) {
    Rational r(j, scale);
    r.canonicalize();
    return r;
  };
  while (compare(QuadraticNumber(at(k), 0, 0), x) > 0) --k;
  while (compare(QuadraticNumber(at(k + 1), 0, 0), x) <= 0) ++k;
  return up ? at(k + 1) : at(k);
}

void add_tag(std::vector<Degeneracy>& tags, Degeneracy d) {
  if (std::find(tags.begin(), tags.end(), d) == tags.end()) tags.push_back(d);
  std::sort(tags.begin(), tags.end());
}

/// A chord's box in double, widened so that boxes of chords that meet exactly always overlap.
struct Box2 {
  std::array<double, 3> lo{}, hi{};
  bool meets(const Box2& o) const {
    for (std::size_t k = 0; k < 3; ++k)
      if (hi[k] < o.lo[k] || o.hi[k] < lo[k]) return false;
    return true;
  }
};

std::vector<Box2> chord_boxes(const std::vector<Point_3>& polyline) {
  std::vector<Box2> out;
  for (std::size_t k = 0; k + 1 < polyline.size(); ++k) {
    auto a = to_real3(polyline[k]), b = to_real3(polyline[k + 1]);
    Box2 box;
    for (std::size_t c = 0; c < 3; ++c) {
      double pad = 1e-9 * (std::abs(a[c]) + std::abs(b[c]) + 1);
      box.lo[c] = std::min(a[c], b[c]) - pad;
      box.hi[c] = std::max(a[c], b[c]) + pad;
    }
    out.push_back(box);
  }
  return out;
}

/// A rational node's line (Node::is_rational): its point and direction.
std::pair<Point_3, Vector_3> rational_line(const Node& n) {
  return {{n.point.x.rational_part(), n.point.y.rational_part(), n.point.z.rational_part()},
          {n.direction.x.rational_part(), n.direction.y.rational_part(), n.direction.z.rational_part()}};
}

/// Whether chords [a, b] and [c, d] of a plane with normal n certainly do not meet: one lies
/// strictly on one side of the other's line (doubles within one unit in the last place of the
/// exact points; a running error bound, exact/bounded.hpp). False says nothing.
bool certainly_apart(const Double_3& a, const Double_3& b, const Double_3& c, const Double_3& d, const Double_3& n) {
  const BoundedVector_3 nb = bounded(n);
  auto one_side = [&](const Double_3& p, const Double_3& q, const Double_3& x, const Double_3& y) {
    const BoundedVector_3 pb = bounded(p), u = bounded(q) - pb;
    int sx = certain_sign(dot(cross(u, bounded(x) - pb), nb)), sy = certain_sign(dot(cross(u, bounded(y) - pb), nb));
    return sx != uncertain && sx == sy;
  };
  return one_side(a, b, c, d) || one_side(c, d, a, b);
}

/// Where chord [c, d] meets chord [a, b] (coplanar, in the plane with normal n): the parameters
/// s in [0, 1] along a -> b, exactly; for collinear chords, where c and d fall strictly inside.
std::vector<Rational> chord_crossings(const Point_3& a, const Point_3& b, const Point_3& c, const Point_3& d,
                                      const Vector_3& n) {
  Vector_3 u = b - a, w = d - c;
  Rational den = dot(cross(u, w), n);
  if (sgn(den) == 0) {
    if (sgn(dot(cross(c - a, u), n)) != 0) return {}; // parallel lines
    Rational l2 = dot(u, u);
    std::vector<Rational> out;
    for (const Point_3& x : {c, d}) {
      Rational s = dot(x - a, u) / l2;
      if (s > 0 && s < 1) out.push_back(s);
    }
    return out;
  }
  Rational s = dot(cross(c - a, w), n) / den, t = dot(cross(c - a, u), n) / den;
  if (s < 0 || s > 1 || t < 0 || t > 1) return {};
  return {s};
}

} // namespace

struct EventFinder::State {
  State(const SkeletonScene& s, const SkeletonNodes& n, const ExactViewer& v, const std::vector<Contact>& contacts,
        std::shared_ptr<LazyArcs> arcs)
      : sk(s), nodes(n), viewer(v), lazy(std::move(arcs)), plane_index(SkeletonArcs::face_planes(s)), partners(s.faces().size()) {
    const Scene& scene = s.scene();
    for (std::size_t f = 0; f < scene.polygons.size(); ++f) {
      std::set<int> around{static_cast<int>(f)};
      for (int v2 : scene.polygons[f].vertices)
        for (int g : s.vertices()[static_cast<std::size_t>(v2)].faces) around.insert(g);
      partners[f] = around;
    }
    crossing.resize(s.faces().size());
    for (const Contact& c : contacts) {
      if (c.kind == ContactKind::crossing) {
        crossing[static_cast<std::size_t>(c.a)].push_back(c.b);
        crossing[static_cast<std::size_t>(c.b)].push_back(c.a);
        continue;
      }
      partners[static_cast<std::size_t>(c.a)].insert(c.b);
      partners[static_cast<std::size_t>(c.b)].insert(c.a);
    }
  }

  const Scene& scene() const { return sk.scene(); }

  /// Whether the line p + t d lands on polygon x where it is filed under polygon q: it meets both
  /// planes at one point, in both closed polygons.
  bool lands_on(const Point_3& p, const Vector_3& d, int x, int q) const {
    std::optional<Point_3> on_x = hit(p, d, plane_of(scene(), x));
    if (!on_x || !polygon_contains(scene(), x, *on_x)) return false;
    if (q == x) return true;
    std::optional<Point_3> on_q = hit(p, d, plane_of(scene(), q));
    return on_q && *on_q == *on_x && polygon_contains(scene(), q, *on_q);
  }

  /// Whether the arc, filed under polygon qr, joins the source and the receiver: its lines land on
  /// the receiver's closed region at qr's end (lands_on_receiver), and at the other end land on
  /// the source's, or meet a vertex or an edge of the source as a generator (a thin source, whose
  /// boundary a line grazes without ending there) (reaches_source).
  bool lands_on_receiver(const Arc& a, int receiver, int qr) const {
    if (a.extremities[0] != qr && a.extremities[1] != qr) return false;
    return lands_on(a.point, a.direction, receiver, qr);
  }
  bool reaches_source(const Arc& a, int source, int receiver, int qr) const {
    int other = a.extremities[0] == qr ? a.extremities[1] : a.extremities[0];
    if (other >= 0 && partners[static_cast<std::size_t>(source)].count(other) &&
        lands_on(a.point, a.direction, source, other))
      return true;
    if (!grazes_boundary(a, source)) return false;
    std::vector<EventGenerator> g = generators_of(a, source);
    bool grazes_source = std::any_of(g.begin(), g.end(), [](const EventGenerator& x) {
      return x.role == GeneratorRole::source && x.kind != EventGenerator::Kind::plane;
    });
    return grazes_source && generators_between(a, g, receiver);
  }

  /// Whether every generator of the arc's line lies between the receiver and the source along it:
  /// a generator beyond a thin source it grazes changes what is seen past the source, not the view
  /// of the source.
  bool generators_between(const Arc& a, const std::vector<EventGenerator>& g, int receiver) const {
    std::optional<Rational> tr = hit_parameter(a.point, a.direction, plane_of(scene(), receiver));
    if (!tr) return false;
    const Vector_3& d = a.direction;
    auto parameter = [&](const EventGenerator& x) -> std::optional<Rational> {
      if (x.kind == EventGenerator::Kind::vertex) return dot(sk.point(x.index) - a.point, d) / dot(d, d);
      if (x.kind == EventGenerator::Kind::plane) return std::nullopt;
      const SkeletonEdge& e = sk.edges()[static_cast<std::size_t>(x.index)];
      Vector_3 u = sk.point(e.v1) - sk.point(e.v0), du = cross(d, u);
      if (du.is_zero()) return std::nullopt; // the line holds the edge (tagged degenerate)
      return dot(cross(sk.point(e.v0) - a.point, u), du) / dot(du, du);
    };
    // The source's contact nearest the receiver
    std::optional<Rational> ts;
    for (const EventGenerator& x : g)
      if (x.role == GeneratorRole::source)
        if (std::optional<Rational> t = parameter(x); t && (!ts || abs(*t - *tr) < abs(*ts - *tr))) ts = t;
    if (!ts) return false;
    Rational lo = std::min(*ts, *tr), hi = std::max(*ts, *tr);
    for (const EventGenerator& x : g)
      if (std::optional<Rational> t = parameter(x); t && x.role == GeneratorRole::blocker && (*t < lo || *t > hi))
        return false;
    return true;
  }

  /// Whether a vertex or an edge of the source is among the arc's generators (generators_of would
  /// give it the source's role), without building them.
  bool grazes_boundary(const Arc& a, int source) const {
    const Polygon& s = scene().polygons[static_cast<std::size_t>(source)];
    auto vertex_on = [&](int v) { return v >= 0 && std::find(s.vertices.begin(), s.vertices.end(), v) != s.vertices.end(); };
    auto edge_on = [&](int e) {
      if (e < 0) return false;
      const std::vector<int>& f = sk.edges()[static_cast<std::size_t>(e)].faces;
      return std::binary_search(f.begin(), f.end(), source);
    };
    return vertex_on(a.support.vertex) || std::any_of(a.extra_vertices.begin(), a.extra_vertices.end(), vertex_on) ||
           std::any_of(a.support.edges.begin(), a.support.edges.end(), edge_on) ||
           std::any_of(a.extra_edges.begin(), a.extra_edges.end(), edge_on);
  }

  std::vector<EventGenerator> generators_of(const Arc& a, int source) const {
    std::vector<int> vertices = a.extra_vertices, edges = a.extra_edges, planes = a.extra_planes;
    if (a.support.vertex >= 0) vertices.push_back(a.support.vertex);
    for (int e : a.support.edges)
      if (e >= 0) edges.push_back(e);
    if (a.support.plane >= 0) planes.push_back(a.support.plane);
    return generators_of(vertices, edges, planes, source);
  }

  /// Scene vertices, skeleton edges and planes (smallest-index faces) as generators, by role.
  std::vector<EventGenerator> generators_of(const std::vector<int>& vertices, const std::vector<int>& edges,
                                            const std::vector<int>& planes, int source) const {
    const Polygon& s = scene().polygons[static_cast<std::size_t>(source)];
    std::set<EventGenerator> out;
    for (int v : vertices) {
      bool on = std::find(s.vertices.begin(), s.vertices.end(), v) != s.vertices.end();
      out.insert({EventGenerator::Kind::vertex, v, on ? GeneratorRole::source : GeneratorRole::blocker});
    }
    for (int e : edges) {
      const std::vector<int>& f = sk.edges()[static_cast<std::size_t>(e)].faces;
      bool on = std::binary_search(f.begin(), f.end(), source);
      out.insert({EventGenerator::Kind::edge, e, on ? GeneratorRole::source : GeneratorRole::blocker});
    }
    for (int f : planes) {
      bool on = plane_index[static_cast<std::size_t>(source)] == f;
      out.insert({EventGenerator::Kind::plane, f, on ? GeneratorRole::source : GeneratorRole::blocker});
    }
    return {out.begin(), out.end()};
  }

  /// The rational nodes whose line lies in the receiver's plane, for the last receiver asked: each
  /// node decided in double with a running error bound (exact/bounded.hpp), exactly where it
  /// cannot tell.
  const std::vector<std::size_t>& nodes_in_plane(int receiver) {
    if (plane_nodes.receiver == receiver) return plane_nodes.nodes;
    if (node_lines.empty()) // the filter's doubles of every rational node's line, once
      for (std::size_t i = 0; i < nodes.nodes().size(); ++i) {
        const Node& n = nodes.nodes()[i];
        if (!n.is_rational()) continue;
        NodeLine l;
        l.node = i;
        const auto [p, d] = rational_line(n);
        l.p = filter_input(p, l.in_range);
        l.d = filter_input(d, l.in_range);
        node_lines.push_back(l);
      }
    const Polygon& r = scene().polygons[static_cast<std::size_t>(receiver)];
    const Point_3& o = scene().vertices[static_cast<std::size_t>(r.vertices[0])];
    bool in_range = true;
    const BoundedVector_3 nr = bounded(filter_input(r.normal, in_range)), ob = bounded(filter_input(o, in_range));
    plane_nodes = {receiver, {}};
    for (const NodeLine& l : node_lines) {
      if (in_range && l.in_range &&
          (certain_sign(dot(nr, bounded(l.d))) != uncertain || certain_sign(dot(nr, bounded(l.p) - ob)) != uncertain))
        continue;
      const auto [p, d] = rational_line(nodes.nodes()[l.node]);
      if (sgn(dot(r.normal, d)) != 0 || sgn(dot(r.normal, p - o)) != 0) continue;
      plane_nodes.nodes.push_back(l.node);
    }
    return plane_nodes.nodes;
  }

  /// Events of lines lying in the receiver's plane (paper sec. 2.2's face-plane nodes): such a
  /// node's line, through the source's boundary or landing on the source, changes the view of every
  /// receiver point of its free segment beyond its other generators (seen from the source). The
  /// receiver's points on it form a segment: the line clipped to the (convex) receiver.
  void plane_node_events(int source, int receiver, ReceiverEvents& out) {
    for (std::size_t i : nodes_in_plane(receiver)) {
      const Node& n = nodes.nodes()[i];
      const auto [p, d] = rational_line(n);
      std::optional<std::pair<Rational, Rational>> span = plane_node_span(n, p, d, source, receiver);
      if (!span) continue;
      ReceiverEvent ev;
      ev.node = static_cast<int>(i);
      ev.shape = EventShape::segment;
      std::vector<int> planes;
      for (int f : n.faces) planes.push_back(plane_index[static_cast<std::size_t>(f)]);
      ev.generators = generators_of(n.vertices, n.edges, planes, source);
      ev.tags = n.tags;
      add_tag(ev.tags, Degeneracy::coplanar_generators);
      Point_3 a = p + span->first * d, b = p + span->second * d;
      ev.ends[0] = EventEnd{lift(a), a, false, static_cast<int>(i), false};
      ev.ends[1] = EventEnd{lift(b), b, false, static_cast<int>(i), false};
      ev.polyline = {a, b};
      ev.sample = p + ((span->first + span->second) / 2) * d;
      out.events.push_back(std::move(ev));
      ++out.plane_nodes;
    }
  }

  /// Clip the line p + t d, lying in convex polygon f's plane, to f's closed region: narrows
  /// [lo, hi] (nullopt: unbounded). False if the line misses the interior (or runs along an edge).
  bool clip(int f, const Point_3& p, const Vector_3& d, std::optional<Rational>& lo,
            std::optional<Rational>& hi) const {
    const Polygon& r = scene().polygons[static_cast<std::size_t>(f)];
    std::vector<Point_3> v = scene().points_of(r);
    for (std::size_t k = 0; k < v.size(); ++k) {
      Vector_3 e = v[(k + 1) % v.size()] - v[k];
      Rational a = dot(cross(e, p - v[k]), r.normal), b = dot(cross(e, d), r.normal); // inside: a + t b >= 0
      if (sgn(b) == 0) {
        if (sgn(a) <= 0) return false; // outside, or along the boundary
        continue;
      }
      Rational t = -a / b;
      if (sgn(b) > 0) {
        if (!lo || t > *lo) lo = t;
      } else if (!hi || t < *hi) {
        hi = t;
      }
    }
    return lo && hi && *lo < *hi;
  }

  /// Events where a blocker passes through the receiver (interpenetrating polygons, the contacts
  /// of kind crossing): the segment they share bounds the part of the receiver behind the blocker.
  void crossing_events(int source, int receiver, ReceiverEvents& out) const {
    const Polygon& r = scene().polygons[static_cast<std::size_t>(receiver)];
    for (int b : crossing[static_cast<std::size_t>(receiver)]) {
      if (b == source || !convex(b)) continue;
      const Polygon& bp = scene().polygons[static_cast<std::size_t>(b)];
      Vector_3 d = cross(bp.normal, r.normal);
      if (d.is_zero()) continue;
      Rational h1 = dot(bp.normal, scene().vertices[static_cast<std::size_t>(bp.vertices[0])] - Point_3{}),
               h2 = dot(r.normal, scene().vertices[static_cast<std::size_t>(r.vertices[0])] - Point_3{});
      Point_3 p = Point_3{} + (1 / dot(d, d)) * (h1 * cross(r.normal, d) + h2 * cross(d, bp.normal));
      std::optional<Rational> lo, hi;
      if (!clip(receiver, p, d, lo, hi) || !clip(b, p, d, lo, hi)) continue;
      ReceiverEvent ev;
      ev.shape = EventShape::segment;
      ev.generators = generators_of({}, {}, {plane_index[static_cast<std::size_t>(b)]}, source);
      ev.tags = {Degeneracy::touching};
      Point_3 x = p + *lo * d, y = p + *hi * d;
      ev.ends[0] = EventEnd{lift(x), x, false, -1, false};
      ev.ends[1] = EventEnd{lift(y), y, false, -1, false};
      ev.polyline = {x, y};
      ev.sample = p + ((*lo + *hi) / 2) * d;
      ev.crossing_polygon = b;
      out.events.push_back(std::move(ev));
    }
  }

  /// The parameters on a node's line (in the receiver's plane) of the receiver points whose view
  /// of the source it changes, if they span a segment that is not on the receiver's boundary.
  std::optional<std::pair<Rational, Rational>> plane_node_span(const Node& n, const Point_3& p, const Vector_3& d,
                                                               int source, int receiver) const {
    const Polygon& s = scene().polygons[static_cast<std::size_t>(source)];
    std::vector<Rational> at_source, blockers;
    for (std::size_t k = 0; k < n.vertices.size(); ++k) {
      bool on_s = std::find(s.vertices.begin(), s.vertices.end(), n.vertices[k]) != s.vertices.end();
      (on_s ? at_source : blockers).push_back(n.vertex_t[k].rational_part());
    }
    for (std::size_t k = 0; k < n.edges.size(); ++k) {
      const std::vector<int>& f = sk.edges()[static_cast<std::size_t>(n.edges[k])].faces;
      (std::binary_search(f.begin(), f.end(), source) ? at_source : blockers).push_back(n.edge_t[k].rational_part());
    }
    bool in_source_plane = std::any_of(n.faces.begin(), n.faces.end(), [&](int f) {
      return plane_index[static_cast<std::size_t>(f)] == plane_index[static_cast<std::size_t>(source)];
    });
    for (const NodeExtremity* x : {&n.lo, &n.hi})
      if (x->t && x->polygon >= 0 && partners[static_cast<std::size_t>(source)].count(x->polygon) &&
          polygon_contains(scene(), source, p + x->t->rational_part() * d))
        at_source.push_back(x->t->rational_part());
    if (at_source.empty() && !in_source_plane) return std::nullopt;
    // The free segment, then the side of the blockers away from the source
    std::optional<Rational> lo = n.lo.t ? std::optional<Rational>(n.lo.t->rational_part()) : std::nullopt,
                            hi = n.hi.t ? std::optional<Rational>(n.hi.t->rational_part()) : std::nullopt;
    if (!blockers.empty() && !at_source.empty()) {
      Rational ts = at_source.front(), bmin = *std::min_element(blockers.begin(), blockers.end()),
               bmax = *std::max_element(blockers.begin(), blockers.end());
      if (ts >= bmax)
        hi = bmin;
      else if (ts <= bmin)
        lo = bmax;
      else
        return std::nullopt; // blockers on both sides of the source: no point sees past all
    }
    // Clipped to the receiver
    if (!clip(receiver, p, d, lo, hi)) return std::nullopt;
    if (!lo || !hi || *lo >= *hi) return std::nullopt;
    return std::make_pair(*lo, *hi);
  }

  /// Whether the arc's generators put its curve on the receiver's boundary or make it a point: a
  /// vertex of the receiver, one of its edges, or its plane.
  bool on_receiver(const Arc& a, int receiver) const {
    const Polygon& r = scene().polygons[static_cast<std::size_t>(receiver)];
    auto vertex = [&](int v) { return std::find(r.vertices.begin(), r.vertices.end(), v) != r.vertices.end(); };
    auto edge = [&](int e) {
      const std::vector<int>& f = sk.edges()[static_cast<std::size_t>(e)].faces;
      return std::binary_search(f.begin(), f.end(), receiver);
    };
    if (a.support.vertex >= 0 && vertex(a.support.vertex)) return true;
    for (int e : a.support.edges)
      if (e >= 0 && edge(e)) return true;
    return a.support.plane >= 0 && a.support.plane == plane_index[static_cast<std::size_t>(receiver)];
  }

  /// Whether a generator of the arc lies in the receiver's plane with all its polygons there: the
  /// exact viewer's rule (a polygon whose plane holds the point does not block) makes such a
  /// curve no change of the receiver's view.
  bool hidden_by_coplanar(const Arc& a, int receiver) const {
    int rp = plane_index[static_cast<std::size_t>(receiver)];
    auto coplanar = [&](const std::vector<int>& faces) {
      return std::all_of(faces.begin(), faces.end(),
                         [&](int f) { return plane_index[static_cast<std::size_t>(f)] == rp; });
    };
    std::vector<int> vertices = a.extra_vertices, edges = a.extra_edges;
    if (a.support.vertex >= 0) vertices.push_back(a.support.vertex);
    for (int e : a.support.edges)
      if (e >= 0) edges.push_back(e);
    for (int v : vertices)
      if (coplanar(sk.vertices()[static_cast<std::size_t>(v)].faces)) return true;
    for (int e : edges)
      if (coplanar(sk.edges()[static_cast<std::size_t>(e)].faces)) return true;
    return false;
  }

  /// The kind of an event piece from the one-sided limits of the source's view at a point x of
  /// it, on the two sides w and -w of its curve (ExactViewer::limit_region: exact, no offset). The
  /// visible area is continuous except across a blocker the receiver point touches (a box on the
  /// floor, a polygon passing through the receiver), which the limits take into account.
  EventKind kind_at(int source, int receiver, const Point_3& x, const Vector_3& w) const {
    Element src = Element::whole(scene(), source);
    const Vector_3& full = scene().polygons[static_cast<std::size_t>(source)].normal;
    std::vector<int> on = polygons_containing(scene(), x);
    bool touching = std::any_of(on.begin(), on.end(), [&](int f) { return f != receiver && f != source; });
    std::array<Vector_3, 2> seen;
    if (touching) { // the two limits differ: the blockers holding x hide one side only
      seen = {viewer.limit_region(src, x, w).region.vector_area_2x(),
              viewer.limit_region(src, x, -w).region.vector_area_2x()};
    } else { // the view is continuous at x: both limits are the view from x
      seen[0] = seen[1] = viewer.visible_region(src, x).vector_area_2x();
    }
    if (seen[0].is_zero() || seen[1].is_zero()) return EventKind::umbra_boundary;
    if (seen[0] == full || seen[1] == full) return EventKind::light_boundary;
    return EventKind::penumbra_interior;
  }

  /// The normal of e's curve at its sample, in the receiver's plane (exact, not unit).
  static Vector_3 curve_normal(const ReceiverFrame& f, const Vector_3& n, const ReceiverEvent& e) {
    if (e.shape == EventShape::segment) return cross(n, e.ends[1].rational - e.ends[0].rational);
    Point_2 s = f.coordinates(e.sample);
    const std::vector<Rational>& c = e.conic;
    Rational ga = 2 * c[0] * s.x + c[1] * s.y + c[3], gb = c[1] * s.x + 2 * c[2] * s.y + c[4];
    return (ga / dot(f.u, f.u)) * f.u + (gb / dot(f.v, f.v)) * f.v;
  }

  /// The event of a pencil arc: the segment between its end nodes' points on the receiver.
  /// An arc's lines all land on the receiver, so the segment is inside it; where an end node's
  /// point falls outside (the node finder missed the line crossing the receiver's edge) the
  /// segment is clipped to the receiver and the clip counted.
  bool pencil_curve(const Arc& a, const Plane& pl, int receiver, ReceiverEvent& ev, std::size_t& clipped) const {
    for (std::size_t k = 0; k < 2; ++k) {
      const Node& n = nodes.nodes()[static_cast<std::size_t>(a.nodes[k])];
      std::optional<QuadraticPoint_3> x = hit(n.point, n.direction, pl);
      if (!x || !x->x.is_rational() || !x->y.is_rational() || !x->z.is_rational()) return false;
      ev.ends[k] = EventEnd{*x, {x->x.rational_part(), x->y.rational_part(), x->z.rational_part()}, false, a.nodes[k]};
    }
    if (ev.ends[0].rational == ev.ends[1].rational) return false;
    if (convex(receiver)) {
      const Point_3 p = ev.ends[0].rational;
      const Vector_3 d = ev.ends[1].rational - p;
      std::optional<Rational> lo = Rational(0), hi = Rational(1);
      if (!clip(receiver, p, d, lo, hi)) return false;
      for (std::size_t k = 0; k < 2; ++k) {
        const Rational& t = k == 0 ? *lo : *hi;
        if (t == k) continue;
        Point_3 x = p + t * d;
        ev.ends[k] = EventEnd{lift(x), x, false, -1, false};
        ++clipped;
      }
    }
    ev.shape = EventShape::segment;
    ev.polyline = {ev.ends[0].rational, ev.ends[1].rational};
    return true;
  }

  /// The event of a regulus arc: a conic arc, its implicit equation, its polyline.
  bool regulus_curve(const Arc& a, const Plane& pl, const ReceiverFrame& frame, double tolerance,
                     ReceiverEvent& ev) const {
    Regulus g = regulus_of(a.support);
    std::array<QuadraticNumber, 2> tau;
    std::array<Rational, 2> t;
    for (std::size_t k = 0; k < 2; ++k) {
      const Node& n = nodes.nodes()[static_cast<std::size_t>(a.nodes[k])];
      std::optional<QuadraticPoint_3> x = hit(n.point, n.direction, pl);
      if (!x) return false;
      ev.ends[k].exact = *x;
      ev.ends[k].node = a.nodes[k];
      tau[k] = g.parameter(n);
    }
    bool increasing = compare(tau[0], tau[1]) < 0;
    for (std::size_t k = 0; k < 2; ++k) {
      EventEnd& end = ev.ends[k];
      if (tau[k].is_rational()) {
        t[k] = tau[k].rational_part();
        std::optional<Point_3> x = g.on_plane(t[k], pl);
        if (!x || lift(*x) != end.exact) throw std::logic_error("events: a regulus end off its node's line");
        end.rational = *x;
        continue;
      }
      // Towards the interior: up from the lower parameter, down from the upper one.
      bool up = (k == 0) == increasing;
      for (int bits = 8;; ++bits) {
        t[k] = dyadic(tau[k], bits, up);
        std::optional<Point_3> x = g.on_plane(t[k], pl);
        std::strong_ordering c = compare(QuadraticNumber(t[k], 0, 0), tau[1 - k]);
        bool inside = up ? c < 0 : c > 0;
        if (x && inside && (distance(to_real3(*x), to_real3(end.exact)) <= tolerance || bits >= 96)) {
          end.rational = *x;
          end.rounded = true;
          break;
        }
      }
    }
    if (ev.ends[0].rational == ev.ends[1].rational) return false;
    ev.shape = EventShape::conic;
    ev.conic = g.conic(frame);
    ev.polyline = {ev.ends[0].rational};
    ev.polyline_parameters = {t[0]};
    subdivide(g, pl, t[0], t[1], ev.ends[0].rational, ev.ends[1].rational, tolerance, 0, ev);
    for (const Point_3& x : ev.polyline)
      if (sgn(evaluate_conic(ev.conic, frame.coordinates(x))) != 0)
        throw std::logic_error("events: a polyline vertex off its conic");
    return true;
  }

  /// Append the curve's vertices after `a` up to `b` (parameters ta, tb on the first line).
  void subdivide(const Regulus& g, const Plane& pl, const Rational& ta, const Rational& tb, const Point_3& a,
                 const Point_3& b, double tolerance, int depth, ReceiverEvent& ev) const {
    Rational tm = (ta + tb) / 2;
    std::optional<Point_3> m = g.on_plane(tm, pl);
    if (!m) throw std::logic_error("events: a transversal inside a regulus arc misses the receiver's plane");
    double dev = chord_distance(a, b, *m);
    if ((dev > tolerance || depth < 2) && depth < 40) {
      subdivide(g, pl, ta, tm, a, *m, tolerance, depth + 1, ev);
      subdivide(g, pl, tm, tb, *m, b, tolerance, depth + 1, ev);
      return;
    }
    ev.polyline_bound = std::max(ev.polyline_bound, dev);
    ev.polyline.push_back(b);
    ev.polyline_parameters.push_back(tb);
  }

  /// Each curve cut where another event's polyline crosses or touches it; each piece's kind from
  /// the exact view at a point of its interior on the curve (if `kinds`).
  std::vector<ReceiverEvent> cut_at_crossings(const std::vector<ReceiverEvent>& events, const Plane& pl,
                                              const ReceiverFrame& frame, int source, int receiver, bool kinds) const {
    std::vector<std::vector<Box2>> boxes;
    for (const ReceiverEvent& e : events) boxes.push_back(chord_boxes(e.polyline));
    // The filter's doubles of every polyline vertex
    bool in_range = true;
    const Double_3 n = filter_input(pl.n, in_range);
    std::vector<std::vector<Double_3>> approx(events.size());
    for (std::size_t i = 0; i < events.size(); ++i)
      for (const Point_3& x : events[i].polyline) approx[i].push_back(filter_input(x, in_range));
    std::vector<std::vector<ReceiverEvent>> parts(events.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < events.size(); ++i) {
      const ReceiverEvent& e = events[i];
      std::set<std::pair<Rational, std::size_t>> cuts; // (parameter in [0, 1] on chord k, k)
      for (std::size_t j = 0; j < events.size(); ++j) {
        if (j == i) continue;
        for (std::size_t k = 0; k + 1 < e.polyline.size(); ++k)
          for (std::size_t l = 0; l + 1 < events[j].polyline.size(); ++l) {
            if (!boxes[i][k].meets(boxes[j][l])) continue;
            if (in_range && certainly_apart(approx[i][k], approx[i][k + 1], approx[j][l], approx[j][l + 1], n)) continue;
            for (const Rational& c : chord_crossings(e.polyline[k], e.polyline[k + 1], events[j].polyline[l],
                                                     events[j].polyline[l + 1], pl.n))
              cuts.insert({c, k});
          }
      }
      parts[i] = pieces_of(e, cuts, pl);
      total += parts[i].size();
      if (!kinds) continue;
      for (ReceiverEvent& piece : parts[i]) {
        Vector_3 w = curve_normal(frame, pl.n, piece);
        if (w.is_zero()) throw std::logic_error("events: a curve with no normal at its sample");
        piece.kind = kind_at(source, receiver, piece.sample, w);
      }
    }
    // Moved into one vector of the right size: a growing vector would copy them (GMP's moves may throw)
    std::vector<ReceiverEvent> out;
    out.reserve(total);
    for (std::vector<ReceiverEvent>& p : parts)
      for (ReceiverEvent& piece : p) out.push_back(std::move(piece));
    return out;
  }

  /// The pieces of e between its cuts: a segment at the exact points, a conic at the nearest
  /// interior polyline vertices.
  std::vector<ReceiverEvent> pieces_of(const ReceiverEvent& e, const std::set<std::pair<Rational, std::size_t>>& cuts,
                                       const Plane& pl) const {
    std::vector<ReceiverEvent> out;
    auto cut_end = [](const Point_3& x) { return EventEnd{lift(x), x, false, -1, true}; };
    if (e.shape == EventShape::segment) {
      std::vector<Rational> at{0};
      for (const auto& [s, k] : cuts)
        if (s > at.back() && s < 1) at.push_back(s);
      at.push_back(1);
      const Point_3 &a = e.ends[0].rational, &b = e.ends[1].rational;
      out.reserve(at.size() - 1); // ReceiverEvent copies where a vector grows: GMP's moves may throw
      for (std::size_t k = 0; k + 1 < at.size(); ++k) {
        ReceiverEvent p = e;
        p.ends[0] = k == 0 ? e.ends[0] : cut_end(a + at[k] * (b - a));
        p.ends[1] = k + 2 == at.size() ? e.ends[1] : cut_end(a + at[k + 1] * (b - a));
        p.polyline = {p.ends[0].rational, p.ends[1].rational};
        // A short rational strictly inside the piece: cheaper views than the midpoint's
        p.sample = a + rational_between(QuadraticNumber(at[k], 0, 0), QuadraticNumber(at[k + 1], 0, 0)) * (b - a);
        out.push_back(std::move(p));
      }
      return out;
    }
    std::vector<std::size_t> at{0};
    for (const auto& [s, k] : cuts) {
      std::size_t v = s * 2 < 1 ? k : k + 1;
      if (v > at.back() && v + 1 < e.polyline.size()) at.push_back(v);
    }
    at.push_back(e.polyline.size() - 1);
    out.reserve(at.size() - 1);
    Regulus g = regulus_of(e.support);
    for (std::size_t k = 0; k + 1 < at.size(); ++k) {
      ReceiverEvent p = e;
      std::size_t from = at[k], to = at[k + 1];
      p.ends[0] = k == 0 ? e.ends[0] : cut_end(e.polyline[from]);
      p.ends[1] = k + 2 == at.size() ? e.ends[1] : cut_end(e.polyline[to]);
      p.polyline.assign(e.polyline.begin() + static_cast<std::ptrdiff_t>(from),
                        e.polyline.begin() + static_cast<std::ptrdiff_t>(to) + 1);
      p.polyline_parameters.assign(e.polyline_parameters.begin() + static_cast<std::ptrdiff_t>(from),
                                   e.polyline_parameters.begin() + static_cast<std::ptrdiff_t>(to) + 1);
      if (to - from >= 2) {
        p.sample = e.polyline[(from + to) / 2];
      } else {
        std::optional<Point_3> x = g.on_plane((e.polyline_parameters[from] + e.polyline_parameters[to]) / 2, pl);
        if (!x) throw std::logic_error("events: a transversal inside a regulus arc misses the receiver's plane");
        p.sample = *x;
      }
      out.push_back(std::move(p));
    }
    return out;
  }

  bool convex(int f) const {
    std::vector<Point_3> v = scene().points_of(scene().polygons[static_cast<std::size_t>(f)]);
    const Vector_3& n = scene().polygons[static_cast<std::size_t>(f)].normal;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (sgn(dot(cross(v[(k + 1) % v.size()] - v[k], v[(k + 2) % v.size()] - v[(k + 1) % v.size()]), n)) < 0)
        return false;
    return true;
  }

  Regulus regulus_of(const ArcSupport& s) const {
    Regulus g;
    for (std::size_t k = 0; k < 3; ++k) {
      const SkeletonEdge& e = sk.edges()[static_cast<std::size_t>(s.edges[k])];
      g.p[k] = sk.point(e.v0);
      g.u[k] = sk.point(e.v1) - g.p[k];
    }
    return g;
  }

  /// The arcs, filed under a polygon in contact with the receiver (its partners), whose lines
  /// land on the receiver: what every source's events on it are read from. Kept for the last
  /// receiver asked, since callers ask of one receiver with many sources in a row (the set is
  /// complete once a polygon is named, so it does not depend on what was asked before).
  struct Landing {
    int receiver = -1;
    std::vector<std::vector<Arc>> filed;                   ///< per partner, its arcs
    std::vector<int> partner;                              ///< each filed vector's partner
    std::vector<std::pair<std::size_t, std::size_t>> arcs; ///< (filed vector, arc) landing on the receiver
  };
  const Landing& landing_on(int receiver) {
    if (landing.receiver == receiver) return landing;
    landing = Landing{};
    for (int qr : partners[static_cast<std::size_t>(receiver)]) {
      landing.filed.push_back(lazy->ending_on(qr));
      landing.partner.push_back(qr);
      const std::vector<Arc>& arcs = landing.filed.back();
      for (std::size_t k = 0; k < arcs.size(); ++k)
        if (lands_on_receiver(arcs[k], receiver, qr)) landing.arcs.emplace_back(landing.filed.size() - 1, k);
    }
    landing.receiver = receiver;
    return landing;
  }

  const SkeletonScene& sk;
  const SkeletonNodes& nodes;
  const ExactViewer& viewer;
  std::shared_ptr<LazyArcs> lazy;
  Landing landing;
  struct NodeLine {
    std::size_t node = 0;
    Double_3 p{}, d{};
    bool in_range = true;
  };
  std::vector<NodeLine> node_lines; ///< every rational node's line in doubles
  struct {
    int receiver = -1;
    std::vector<std::size_t> nodes;
  } plane_nodes; ///< nodes_in_plane's answer for the last receiver
  std::vector<int> plane_index;
  std::vector<std::set<int>> partners;
  std::vector<std::vector<int>> crossing; ///< per polygon, the polygons whose interior crosses its own
};

EventFinder::EventFinder(const SkeletonScene& scene, const SkeletonNodes& nodes, const ExactViewer& viewer,
                         const std::vector<Contact>& contacts)
    : m(std::make_unique<State>(scene, nodes, viewer, contacts, std::make_shared<LazyArcs>(scene, nodes))) {}
EventFinder::EventFinder(const SkeletonScene& scene, const SkeletonNodes& nodes, const ExactViewer& viewer,
                         const std::vector<Contact>& contacts, std::shared_ptr<LazyArcs> arcs)
    : m(std::make_unique<State>(scene, nodes, viewer, contacts, std::move(arcs))) {}

std::vector<int> EventFinder::polygons_read(int receiver) const {
  const std::set<int>& p = m->partners.at(static_cast<std::size_t>(receiver));
  return {p.begin(), p.end()};
}
EventFinder::~EventFinder() = default;
EventFinder::EventFinder(EventFinder&&) noexcept = default;
EventFinder& EventFinder::operator=(EventFinder&&) noexcept = default;

namespace {

ReceiverFrame frame_of(const Scene& scene, int receiver) {
  const Polygon& r = scene.polygons[static_cast<std::size_t>(receiver)];
  ReceiverFrame f;
  f.origin = scene.vertices[static_cast<std::size_t>(r.vertices[0])];
  f.u = scene.vertices[static_cast<std::size_t>(r.vertices[1])] - f.origin;
  f.v = cross(r.normal, f.u);
  return f;
}

bool facing(const Scene& scene, int a, int b) {
  Plane pa = plane_of(scene, a);
  for (int v : scene.polygons[static_cast<std::size_t>(b)].vertices)
    if (sgn(dot(pa.n, scene.vertices[static_cast<std::size_t>(v)] - pa.o)) > 0) return true;
  return false;
}

/// A curve's identity: its shape, conic and exact end points in either order.
std::string curve_key(const ReceiverEvent& e) {
  std::ostringstream a, b;
  a << e.ends[0].exact;
  b << e.ends[1].exact;
  std::string x = a.str(), y = b.str();
  if (y < x) std::swap(x, y);
  std::string key = std::string(to_string(e.shape)) + " " + x + " " + y;
  for (const Rational& c : e.conic) key += " " + to_string(c);
  return key;
}

/// Two segments on one line sharing more than a point.
bool overlapping_segments(const ReceiverEvent& x, const ReceiverEvent& y) {
  if (x.shape != EventShape::segment || y.shape != EventShape::segment) return false;
  const Point_3 &a = x.ends[0].rational, &b = x.ends[1].rational, &c = y.ends[0].rational, &d = y.ends[1].rational;
  if (!collinear(a, b, c) || !collinear(a, b, d)) return false;
  Vector_3 u = b - a;
  Rational s0 = 0, s1 = dot(u, u), t0 = dot(c - a, u), t1 = dot(d - a, u);
  if (t0 > t1) std::swap(t0, t1);
  return std::min(s1, t1) > std::max(s0, t0);
}

} // namespace

ReceiverEvents EventFinder::between(int source, int receiver, double tolerance, bool kinds) {
  const Scene& scene = m->scene();
  ReceiverEvents out;
  out.source = source;
  out.receiver = receiver;
  out.frame = frame_of(scene, receiver);
  out.facing = facing(scene, source, receiver) && facing(scene, receiver, source);
  Plane pl = plane_of(scene, receiver);
  std::set<std::pair<ArcSupport, std::array<int, 2>>> seen;
  const State::Landing& landing = m->landing_on(receiver);
  out.events.reserve(landing.arcs.size()); // a growing vector would copy the events
  {
    for (const auto& [f, k] : landing.arcs) {
      const Arc& a = landing.filed[f][k];
      const int qr = landing.partner[f];
      if (!m->reaches_source(a, source, receiver, qr) || !seen.insert({a.support, a.nodes}).second) continue;
      ++out.arcs;
      if (m->on_receiver(a, receiver)) {
        ++out.on_boundary;
        continue;
      }
      if (m->hidden_by_coplanar(a, receiver)) {
        ++out.in_receiver_plane;
        continue;
      }
      ReceiverEvent ev;
      ev.support = a.support;
      ev.nodes = a.nodes;
      ev.generators = m->generators_of(a, source);
      ev.tags = a.tags;
      std::optional<Point_3> sample = hit(a.point, a.direction, pl);
      bool ok = sample && (a.support.type == ArcType::EEE ? m->regulus_curve(a, pl, out.frame, tolerance, ev)
                                                          : m->pencil_curve(a, pl, receiver, ev, out.clipped));
      if (!ok || a.nodes[0] == a.nodes[1]) {
        ++out.on_boundary;
        continue;
      }
      ev.sample = *sample;
      out.events.push_back(std::move(ev));
    }
  }
  if (m->convex(receiver)) {
    m->plane_node_events(source, receiver, out);
    m->crossing_events(source, receiver, out);
  }
  std::vector<ReceiverEvent> pieces = m->cut_at_crossings(out.events, pl, out.frame, source, receiver, kinds);
  out.kinds = kinds;
  out.pieces = pieces.size();
  // Coincident curves: reported once, with every generator set (keyed by their exact text)
  std::vector<ReceiverEvent> merged;
  merged.reserve(pieces.size());
  std::map<std::string, std::size_t> by_curve;
  for (ReceiverEvent& ev : pieces) {
    auto [it, fresh] = by_curve.try_emplace(curve_key(ev), merged.size());
    if (fresh) {
      merged.push_back(std::move(ev));
      continue;
    }
    ReceiverEvent& same = merged[it->second];
    ++out.coincident;
    same.coincident.emplace_back(ev.support, ev.nodes);
    std::set<EventGenerator> g(same.generators.begin(), same.generators.end());
    g.insert(ev.generators.begin(), ev.generators.end());
    same.generators.assign(g.begin(), g.end());
    add_tag(same.tags, Degeneracy::coincident_discontinuities);
  }
  std::vector<std::vector<Box2>> boxes;
  for (const ReceiverEvent& e : merged) boxes.push_back(chord_boxes(e.polyline));
  for (std::size_t i = 0; i < merged.size(); ++i)
    for (std::size_t j = i + 1; j < merged.size(); ++j)
      if (boxes[i].size() == 1 && boxes[j].size() == 1 && boxes[i][0].meets(boxes[j][0]) &&
          overlapping_segments(merged[i], merged[j])) {
        add_tag(merged[i].tags, Degeneracy::coincident_discontinuities);
        add_tag(merged[j].tags, Degeneracy::coincident_discontinuities);
      }
  out.events = std::move(merged);
  return out;
}

std::optional<StabbingLine> stabbing_line(const SkeletonScene& scene, const SkeletonNodes& nodes,
                                          const ReceiverEvent& e, const Point_3& x) {
  auto through = [&](const Point_3& c) -> std::optional<StabbingLine> {
    if (c == x) return std::nullopt;
    return StabbingLine{x, c - x};
  };
  if (e.crossing_polygon >= 0) return std::nullopt;
  if (e.node >= 0) {
    const Node& n = nodes.nodes()[static_cast<std::size_t>(e.node)];
    if (!n.is_rational()) return std::nullopt;
    auto [p, d] = rational_line(n);
    return StabbingLine{std::move(p), std::move(d)};
  }
  auto edge_line = [&](int k) {
    const SkeletonEdge& g = scene.edges()[static_cast<std::size_t>(k)];
    return std::make_pair(scene.point(g.v0), scene.point(g.v1) - scene.point(g.v0));
  };
  switch (e.support.type) {
  case ArcType::EV:
  case ArcType::Fv:
    return through(scene.point(e.support.vertex));
  case ArcType::FE: {
    const SkeletonFace& f = scene.faces()[static_cast<std::size_t>(e.support.plane)];
    auto [a, u] = edge_line(e.support.edges[0]);
    std::optional<Point_3> c = hit(a, u, Plane{f.normal, f.origin});
    if (!c) return std::nullopt;
    return through(*c);
  }
  case ArcType::EEE: { // x on one edge's line: the planes through x and the other two
    for (auto [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
      auto [a0, u0] = edge_line(e.support.edges[static_cast<std::size_t>(i)]);
      auto [a1, u1] = edge_line(e.support.edges[static_cast<std::size_t>(j)]);
      Vector_3 d = cross(cross(a0 - x, u0), cross(a1 - x, u1));
      if (!d.is_zero()) return StabbingLine{x, d};
    }
    return std::nullopt;
  }
  }
  return std::nullopt;
}

} // namespace penumbra
