#include "penumbra/skeleton/node_finder.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"

#include "penumbra/exact/lines_through_four.hpp"
#include "penumbra/exact/plucker.hpp"
#include "penumbra/skeleton/internal/trace_refs.hpp"
#include "penumbra/skeleton/internal/line_trace.hpp"
#include "penumbra/skeleton/internal/tangency.hpp"

#include <algorithm>
#include <chrono>
#include <bit>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

namespace penumbra {

namespace {

using internal::sign_int;

std::array<double, 3> to_d(const QuadraticPoint_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

QuadraticNumber to_q(const Rational& x) { return QuadraticNumber(x); }
const QuadraticNumber& to_q(const QuadraticNumber& x) { return x; }
QuadraticPoint_3 to_q(const Point_3& p) { return lift(p); }
const QuadraticPoint_3& to_q(const QuadraticPoint_3& p) { return p; }
QuadraticVector_3 to_q(const Vector_3& v) { return lift(v); }
const QuadraticVector_3& to_q(const QuadraticVector_3& v) { return v; }
QuadraticNumber to_q(double x) { return QuadraticNumber(Rational(x)); } // exact: the double found (inexact mode)

bool same_plane(const SkeletonFace& a, const SkeletonFace& b) {
  return cross(a.normal, b.normal).is_zero() && sgn(dot(a.normal, b.origin - a.origin)) == 0;
}

/// Edges required by each node type beyond its vertices and face planes.
std::size_t required_edges(NodeType t) {
  switch (t) {
  case NodeType::VV:
    return 0;
  case NodeType::VEE:
    return 2;
  case NodeType::E4:
    return 4;
  case NodeType::FvE:
    return 1;
  case NodeType::FEE:
    return 2;
  case NodeType::FF:
    return 0;
  }
  return 0;
}

bool same_line(const Node& a, const Node& b) {
  try {
    return cross(a.direction, b.direction).is_zero() && cross(b.point - a.point, a.direction).is_zero();
  } catch (const std::logic_error&) {
    return false; // different radicands: different quadratic fields, so different lines
  }
}

class E4Search;

/// What one step of a loop (one value of its outer index) finds: candidate nodes in the order the
/// loop meets them, before deduplication, and the work counters.
struct Found {
  std::vector<Node> nodes;
  std::uint64_t infinite_families = 0, inexact_failures = 0, lines_traced = 0, filter_faces = 0, filter_exact = 0;
};

class Finder {
public:
  Finder(const SkeletonScene& s, const NodeFinderOptions& o) : m_s(s), m_opt(o) {
    find_enclosures();
    m_threads = resolve_threads(o.threads);
  }

  void vv();
  void vee();
  void e4();
  void face_nodes();

  /// Nodes deduplicated in the order a single thread would find them, and the summed counters.
  Found found;

private:
  /// Runs step(i, out, worker) for every i in [0, n) on the finder's threads (each i once, taken
  /// in turn), then merges the steps' findings in the order of i: the result is that of one
  /// thread whatever the thread count. `worker` (below the thread count) names per-thread state.
  /// Progress lines name the loop (`phase`) and what i counts (`what`); their estimate takes step
  /// i's cost as proportional to (n - i)^cost_power (the loops over j > i, k > j ...).
  template <class Step>
  void run_loop(std::size_t n, Step&& step, const char* phase, const char* what, int cost_power = 0);
  /// Appends one step's findings, dropping a node whose line and generators an earlier node has.
  void merge(Found&& f);

  void consider_rational(Found& out, const Point_3& p, const Vector_3& d, std::vector<Rational> ts) const {
    if (d.is_zero()) return; // coincident construction points (a vertex on the piercing edge): no line
    auto [lo, hi] = std::minmax_element(ts.begin(), ts.end());
    auto [r0, r1] = internal::trace_refs(m_s, p, d);
    consider(out, TraceLine<Rational>{p, d}, *lo, *hi, r0, r1);
  }

  template <class N>
  void consider(Found& out, const TraceLine<N>& line, const N& lo, const N& hi, const std::array<double, 3>& r0,
                const std::array<double, 3>& r1, bool refs_accurate = true) const;
  /// The node of a traced line (exact line, trace in M: exact or double), if it is one.
  template <class N, class M>
  void make_node(Found& out, const TraceLine<N>& line, const TraceResult<M>& r) const;

  /// E4: the pair table's silhouette and enclosure pruning; one quadruple's transversals; a
  /// quadruple holding a coplanar pair, whose transversal is rational.
  void e4_pruning(E4Search& search);
  void e4_triple(Found& out, E4Search& search, std::size_t i, std::size_t j, std::size_t k) const;
  void e4_quadruple(Found& out, E4Search& search, const std::array<std::size_t, 4>& q) const;
  void coplanar_quadruple(Found& out, E4Search& search, const std::array<std::size_t, 4>& q, std::size_t x,
                          std::size_t y) const;

  // Enclosures (closed convex objects facing inward: rooms). One is left only through its faces:
  // a segment from a point strictly inside it to a point strictly outside (strictly behind one of
  // its face planes) crosses its boundary strictly between, so it is blocked. The loops drop such
  // candidates before tracing them: the contents of a row of rooms do not see the other rooms.
  void find_enclosures();
  /// Per enclosure: +1 if p is strictly inside, -1 if strictly behind one of its planes, else 0.
  std::vector<signed char> sides_of(const Point_3& p) const;
  /// Per enclosure: +1 if the edge's interior is strictly inside, -1 if the whole edge is strictly
  /// behind one of its planes, else 0.
  std::vector<signed char> sides_of_edge(const Point_3& p, const Point_3& q) const;
  static bool separated(const std::vector<signed char>& a, const std::vector<signed char>& b) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] * b[k] < 0) return true;
    return false;
  }
  std::vector<int> m_enclosure_of;                 ///< per face: its enclosure's index, or -1
  std::vector<std::vector<int>> m_enclosure_faces; ///< per enclosure: its faces
  std::vector<std::vector<signed char>> m_vertex_sides, m_edge_sides;

  const SkeletonScene& m_s;
  NodeFinderOptions m_opt;
  unsigned m_threads = 1;
  std::map<std::tuple<std::vector<int>, std::vector<int>, std::vector<int>>, std::vector<std::size_t>> m_buckets;
};

template <class Step>
void Finder::run_loop(std::size_t n, Step&& step, const char* phase, const char* what, int cost_power) {
  std::vector<Found> steps(n);
  auto cost = [&](std::size_t i) { return std::pow(static_cast<double>(n - i), cost_power); };
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) total += cost(i);
  PhaseProgress progress(&m_opt.progress, phase, n, what, total);
  parallel_for(n, m_threads, [&](std::size_t i, unsigned worker) {
    step(i, steps[i], worker);
    progress.advance(1, cost(i));
  });
  for (Found& f : steps) merge(std::move(f));
}

void Finder::merge(Found&& f) {
  found.infinite_families += f.infinite_families;
  found.inexact_failures += f.inexact_failures;
  found.lines_traced += f.lines_traced;
  found.filter_faces += f.filter_faces;
  found.filter_exact += f.filter_exact;
  for (Node& n : f.nodes) {
    // One node per line and generators
    std::vector<std::size_t>& bucket = m_buckets[std::make_tuple(n.vertices, n.edges, n.faces)];
    bool known = false;
    for (std::size_t i : bucket) known = known || same_line(found.nodes[i], n);
    if (known) continue;
    bucket.push_back(found.nodes.size());
    found.nodes.push_back(std::move(n));
  }
}

template <class N>
void Finder::consider(Found& out, const TraceLine<N>& line, const N& lo, const N& hi, const std::array<double, 3>& r0,
                      const std::array<double, 3>& r1, bool refs_accurate) const {
  bool bvh = m_opt.use_bvh && refs_accurate;
  ++out.lines_traced;
  if (m_opt.predicates == Predicates::inexact) {
    TraceLine<double> dl{internal::to_double3(line.p), internal::to_double3(line.d)};
    try {
      TraceResult<double> r = trace_line(m_s, dl, to_real(lo), to_real(hi), r0, r1, bvh);
      if (!r.blocked) make_node(out, line, r);
    } catch (const std::logic_error&) {
      ++out.inexact_failures; // signs in double contradicted each other (a line parallel to the edge it meets)
    }
    return;
  }
  TraceResult<N> r = trace_line(m_s, line, lo, hi, r0, r1, bvh);
  out.filter_faces += r.filtered_faces;
  out.filter_exact += r.exact_faces;
  if (!r.blocked) make_node(out, line, r);
}

template <class N, class M>
void Finder::make_node(Found& out, const TraceLine<N>& line, const TraceResult<M>& r) const {

  // Classify by the contacts on the free segment (fewest visual events: vertices first, then face planes)
  std::vector<int> planes;
  for (int f : r.plane_faces) {
    bool known = false;
    for (int g : planes)
      known = known || same_plane(m_s.faces()[static_cast<std::size_t>(f)], m_s.faces()[static_cast<std::size_t>(g)]);
    if (!known) planes.push_back(f);
  }
  std::size_t nv = r.vertices.size(), ne = r.edges.size(), np = planes.size();
  std::optional<NodeType> type;
  if (nv >= 2)
    type = NodeType::VV;
  else if (nv == 1) {
    if (np >= 1) {
      if (ne >= 1)
        type = NodeType::FvE;
      else if (np >= 2)
        type = NodeType::FF;
    } else if (ne >= 2) {
      type = NodeType::VEE;
    }
  } else if (np >= 2) {
    type = NodeType::FF;
  } else if (np == 1) {
    if (ne >= 2) type = NodeType::FEE;
  } else if (ne >= 4) {
    type = NodeType::E4;
  }
  if (!type) return; // not an isolated line: fewer than four constraints on the free segment

  Node n;
  n.type = *type;
  n.point = to_q(line.p);
  n.direction = to_q(line.d);
  n.vertices = r.vertices;
  n.edges = r.edges;
  n.faces = r.plane_faces;
  for (const M& t : r.vertex_t) n.vertex_t.push_back(to_q(t));
  for (const M& t : r.edge_t) n.edge_t.push_back(to_q(t));
  n.lo.polygon = r.extremity_lo;
  n.hi.polygon = r.extremity_hi;
  if (r.lo) n.lo.t = to_q(*r.lo);
  if (r.hi) n.hi.t = to_q(*r.hi);
  n.lo.at_generator = r.lo_at_generator;
  n.hi.at_generator = r.hi_at_generator;

  // Degeneracy tags
  std::set<Degeneracy> tags;
  if (nv >= 3) tags.insert(Degeneracy::aligned_vertices);
  if (ne > required_edges(*type)) tags.insert(Degeneracy::many_edges);
  bool face_type = *type == NodeType::FvE || *type == NodeType::FEE || *type == NodeType::FF;
  if ((!face_type && np >= 1) || r.plane_faces.size() > np || (*type == NodeType::FF && np >= 3))
    tags.insert(Degeneracy::coplanar_generators);
  for (std::size_t i = 0; i < ne; ++i)
    for (std::size_t j = i + 1; j < ne; ++j) {
      const SkeletonEdge &a = m_s.edges()[static_cast<std::size_t>(r.edges[i])],
                         &b = m_s.edges()[static_cast<std::size_t>(r.edges[j])];
      PluckerLine la = PluckerLine::through(m_s.point(a.v0), m_s.point(a.v1));
      PluckerLine lb = PluckerLine::through(m_s.point(b.v0), m_s.point(b.v1));
      if (side(la, lb) == Sign::zero) tags.insert(Degeneracy::coplanar_generators);
      if (cross(la.d, lb.d).is_zero()) tags.insert(Degeneracy::parallel_edges);
    }
  if (r.grazing_vertex) tags.insert(Degeneracy::grazing);
  for (int v : n.vertices)
    if (m_s.vertices()[static_cast<std::size_t>(v)].touching) tags.insert(Degeneracy::touching);
  for (int e : n.edges)
    if (m_s.edges()[static_cast<std::size_t>(e)].touching) tags.insert(Degeneracy::touching);
  n.tags.assign(tags.begin(), tags.end());

  out.nodes.push_back(std::move(n));
}

void Finder::vv() {
  // Lines through two vertices
  std::size_t nv = m_s.vertices().size();
  run_loop(nv, [&](std::size_t i, Found& out, unsigned) {
    if (m_s.vertices()[i].faces.empty()) return;
    for (std::size_t j = i + 1; j < nv; ++j) {
      if (m_s.vertices()[j].faces.empty()) continue;
      if (separated(m_vertex_sides[i], m_vertex_sides[j])) continue; // in an enclosure and behind it
      const Point_3 &a = m_s.point(static_cast<int>(i)), &b = m_s.point(static_cast<int>(j));
      consider_rational(out, a, b - a, {Rational(0), Rational(1)});
    }
  }, "nodes vv", "vertices", 1);
}

void Finder::vee() {
  // Lines through a vertex meeting two edges at interior points, both seen as silhouettes from it
  const auto& edges = m_s.edges();
  std::size_t nv = m_s.vertices().size(), ne = edges.size();
  run_loop(nv, [&](std::size_t v, Found& out, unsigned) {
    if (m_s.vertices()[v].faces.empty()) return;
    const Point_3& p = m_s.point(static_cast<int>(v));
    // Edges off v's line. A silhouette edge (its plane with v does not separate its faces) can be
    // met anywhere on the free segment; an edge seen crossing only at an end of it, where the line
    // lands from the span's side, so from v's (lands_from: in front of the object there)
    std::vector<int> seen;
    std::vector<Vector_3> normal(ne);
    std::vector<IntervalVector_3> normal_iv(ne);
    const IntervalVector_3& p_iv = m_s.point_iv(static_cast<int>(v));
    for (std::size_t e = 0; e < ne; ++e) {
      const Point_3 &a = m_s.point(edges[e].v0), &b = m_s.point(edges[e].v1);
      normal[e] = cross(a - p, b - p);
      normal_iv[e] = cross(m_s.point_iv(edges[e].v0) - p_iv, m_s.point_iv(edges[e].v1) - p_iv);
      if (normal[e].is_zero() || separated(m_vertex_sides[v], m_edge_sides[e])) continue;
      if (edge_tangency(m_s, static_cast<int>(e), a - p) == Tangency::crossing &&
          !lands_from(m_s, static_cast<int>(e), false, p - a))
        continue;
      seen.push_back(static_cast<int>(e));
    }
    // Side of scene vertex x of the plane through v and edge e: the filter, then the exact sign
    auto side_of = [&](int e, int x) {
      int s = certain_sign(dot(normal_iv[static_cast<std::size_t>(e)], m_s.point_iv(x) - p_iv));
      return s != uncertain ? s : sgn(dot(normal[static_cast<std::size_t>(e)], m_s.point(x) - p));
    };
    for (std::size_t i = 0; i < seen.size(); ++i) {
      int e1 = seen[i];
      const Point_3 &a1 = m_s.point(edges[static_cast<std::size_t>(e1)].v0),
                    &b1 = m_s.point(edges[static_cast<std::size_t>(e1)].v1);
      for (std::size_t j = i + 1; j < seen.size(); ++j) {
        int e2 = seen[j];
        if (separated(m_edge_sides[static_cast<std::size_t>(e1)], m_edge_sides[static_cast<std::size_t>(e2)])) continue;
        const Point_3 &a2 = m_s.point(edges[static_cast<std::size_t>(e2)].v0),
                      &b2 = m_s.point(edges[static_cast<std::size_t>(e2)].v1);
        // The plane (v, e1) must cut e2 strictly inside, and (v, e2) cut e1
        const SkeletonEdge &g1 = edges[static_cast<std::size_t>(e1)], &g2 = edges[static_cast<std::size_t>(e2)];
        if (side_of(e1, g2.v0) * side_of(e1, g2.v1) >= 0) continue;
        if (side_of(e2, g1.v0) * side_of(e2, g1.v1) >= 0) continue;
        PointLinesResult r =
            line_through_point_and_two_lines(p, PluckerLine::through(a1, b1), PluckerLine::through(a2, b2));
        if (r.kind != PointLinesResult::Kind::one) continue;
        const Vector_3& d = r.line->d;
        Rational dd = dot(d, d);
        consider_rational(
            out, p, d, {Rational(0), Rational(dot(*r.on_first - p, d) / dd), Rational(dot(*r.on_second - p, d) / dd)});
      }
    }
  }, "nodes vee", "vertices");
}

void Finder::find_enclosures() {
  // A face's object is an enclosure if it is closed (each of its edges has two of its faces), convex
  // and facing inward (every vertex of the object on or in front of every face plane)
  const Scene& scene = m_s.scene();
  std::size_t nf = m_s.faces().size();
  std::map<int, std::vector<int>> faces_of;
  for (std::size_t f = 0; f < nf; ++f) faces_of[scene.polygons[f].object].push_back(static_cast<int>(f));
  m_enclosure_of.assign(nf, -1);
  for (const auto& [object, fs] : faces_of) {
    if (!m_opt.enclosures) break;
    bool ok = fs.size() >= 4;
    std::set<int> vertices;
    for (int f : fs)
      for (int v : m_s.faces()[static_cast<std::size_t>(f)].vertices) vertices.insert(v);
    for (std::size_t k = 0; k < fs.size() && ok; ++k) {
      const SkeletonFace& face = m_s.faces()[static_cast<std::size_t>(fs[k])];
      for (int e : face.edges) {
        int mine = 0;
        for (int g : m_s.edges()[static_cast<std::size_t>(e)].faces)
          mine += scene.polygons[static_cast<std::size_t>(g)].object == object;
        ok = ok && mine == 2;
      }
      for (int v : vertices) ok = ok && sgn(dot(face.normal, m_s.point(v) - face.origin)) >= 0;
    }
    if (!ok) continue;
    for (int f : fs) m_enclosure_of[static_cast<std::size_t>(f)] = static_cast<int>(m_enclosure_faces.size());
    m_enclosure_faces.push_back(fs);
  }
  for (std::size_t v = 0; v < m_s.vertices().size(); ++v)
    m_vertex_sides.push_back(sides_of(m_s.point(static_cast<int>(v))));
  for (const SkeletonEdge& e : m_s.edges()) m_edge_sides.push_back(sides_of_edge(m_s.point(e.v0), m_s.point(e.v1)));
}

std::vector<signed char> Finder::sides_of(const Point_3& p) const {
  std::vector<signed char> out;
  for (const std::vector<int>& fs : m_enclosure_faces) {
    bool in = true, behind = false;
    for (int f : fs) {
      const SkeletonFace& face = m_s.faces()[static_cast<std::size_t>(f)];
      int sp = sgn(dot(face.normal, p - face.origin));
      in = in && sp > 0;
      behind = behind || sp < 0;
    }
    out.push_back(static_cast<signed char>(in ? 1 : behind ? -1 : 0));
  }
  return out;
}

std::vector<signed char> Finder::sides_of_edge(const Point_3& p, const Point_3& q) const {
  std::vector<signed char> out;
  for (const std::vector<int>& fs : m_enclosure_faces) {
    bool in = true, behind = false;
    for (int f : fs) {
      const SkeletonFace& face = m_s.faces()[static_cast<std::size_t>(f)];
      int sp = sgn(dot(face.normal, p - face.origin)), sq = sgn(dot(face.normal, q - face.origin));
      in = in && sp >= 0 && sq >= 0 && (sp > 0 || sq > 0);
      behind = behind || (sp < 0 && sq < 0);
    }
    out.push_back(static_cast<signed char>(in ? 1 : behind ? -1 : 0));
  }
  return out;
}

// The E4 loop's table of edge pairs: bits of rel[i * ne + j].
enum PairRelation : std::uint8_t {
  /// The edges share an end point and lie in the plane of one of their faces: a quadruple holding
  /// both passes through it (a VEE node) or lies in that plane (a face-plane node), found by the
  /// other loops. Edges sharing an end point in no common face plane (objects touching at a
  /// vertex, opposite edges at a pyramid's apex) are marked coplanar_lines instead: a line
  /// meeting both at interior points lies in their plane, which no face-plane loop visits.
  shares_vertex = 1,
  /// The edge lines are coplanar (meeting off the segments, or parallel): a transversal meeting both
  /// at interior points lies in their plane, and is rational.
  coplanar_lines = 2,
  /// No E4 node meets both edges at interior points (silhouette or enclosure pruning), both ways.
  no_common_node = 4,
  /// On rel[i][j] only: a line meeting edge i and a point of segment j crosses the sheet at i.
  crossed_at_first = 8,
};

/// What the E4 loop knows of edge i's two faces: the wedge W they span (a line through an interior
/// point of i and a point strictly inside W or -W crosses the sheet at i). For a flat edge W is a
/// half-space.
struct Wedge {
  bool usable = false, flat = false;
  Point_3 a;
  Vector_3 m1, m2;
  std::array<Vector_3, 2> normal;
};

/// Sets of edges as bits (bit c of word c / 64): the E4 loop narrows its candidates word by word.
using EdgeBits = std::vector<std::uint64_t>;

bool has_bit(const EdgeBits& b, std::size_t c) { return (b[c / 64] >> (c % 64)) & 1; }
void set_bit(EdgeBits& b, std::size_t c) { b[c / 64] |= std::uint64_t(1) << (c % 64); }

/// Calls f(c) for every bit c > after of the AND of the sets, in increasing order.
template <class F>
void for_each_common(std::initializer_list<const EdgeBits*> sets, std::size_t after, F&& f) {
  const std::size_t words = (*sets.begin())->size();
  for (std::size_t w = (after + 1) / 64; w < words; ++w) {
    std::uint64_t word = ~std::uint64_t(0);
    for (const EdgeBits* b : sets) word &= (*b)[w];
    if (w == (after + 1) / 64) word &= ~std::uint64_t(0) << ((after + 1) % 64);
    for (; word; word &= word - 1) f(w * 64 + static_cast<std::size_t>(std::countr_zero(word)));
  }
}

/// The plane of a coplanar edge pair and the edges that cross it strictly inside (end points
/// strictly on both sides), with the piercing points computed once when first asked for.
struct CoplanarPlane {
  bool valid = false; ///< false: the two edges lie on one line (no plane)
  Vector_3 normal;
  Point_3 origin;
  IntervalVector_3 normal_iv, origin_iv;
  EdgeBits crossing;
  std::map<std::size_t, Point_3> pierce;
  bool crosses(std::size_t c) const { return has_bit(crossing, c); }
};

class E4Search {
public:
  explicit E4Search(const SkeletonScene& s)
      : m_s(s), m_ne(s.edges().size()), m_rel(m_ne * m_ne, 0), m_plane_index(m_ne * m_ne, -1) {
    for (const SkeletonEdge& e : s.edges()) lines.push_back(PluckerLine::through(s.point(e.v0), s.point(e.v1)));
  }

  std::vector<PluckerLine> lines;

  std::uint8_t rel(std::size_t i, std::size_t j) const { return m_rel[i * m_ne + j]; }
  void mark(std::size_t i, std::size_t j, std::uint8_t bits) { m_rel[i * m_ne + j] |= bits; }
  void mark_both(std::size_t i, std::size_t j, std::uint8_t bits) {
    mark(i, j, bits);
    mark(j, i, bits);
  }

  /// Shared vertices and coplanar lines of every pair.
  void pair_relations() {
    const auto& edges = m_s.edges();
    for (std::size_t i = 0; i < m_ne; ++i)
      for (std::size_t j = i + 1; j < m_ne; ++j) {
        const SkeletonEdge &a = edges[i], &b = edges[j];
        if (a.v0 == b.v0 || a.v0 == b.v1 || a.v1 == b.v0 || a.v1 == b.v1)
          mark_both(i, j, in_a_face_plane(a, b) ? shares_vertex : coplanar_lines);
        else if (side(lines[i], lines[j]) == Sign::zero)
          mark_both(i, j, coplanar_lines);
      }
  }

  /// Whether some face of edge a or b has a plane holding both.
  bool in_a_face_plane(const SkeletonEdge& a, const SkeletonEdge& b) const {
    for (const SkeletonEdge* e : {&a, &b})
      for (int f : e->faces) {
        const SkeletonFace& face = m_s.faces()[static_cast<std::size_t>(f)];
        bool all = true;
        for (int v : {a.v0, a.v1, b.v0, b.v1}) all = all && sgn(dot(face.normal, m_s.point(v) - face.origin)) == 0;
        if (all) return true;
      }
    return false;
  }

  /// The wedge of every edge with two faces.
  void wedges() {
    const auto& edges = m_s.edges();
    m_wedge.assign(m_ne, Wedge{});
    for (std::size_t i = 0; i < m_ne; ++i) {
      const SkeletonEdge& e = edges[i];
      if (e.faces.size() != 2) continue;
      std::array<Vector_3, 2> inward, normal;
      for (std::size_t k = 0; k < 2; ++k) {
        const SkeletonFace& face = m_s.faces()[static_cast<std::size_t>(e.faces[k])];
        std::size_t n = face.vertices.size(), at = 0;
        while (face.edges[at] != static_cast<int>(i)) ++at;
        inward[k] = cross(face.normal, m_s.point(face.vertices[(at + 1) % n]) - m_s.point(face.vertices[at]));
        normal[k] = face.normal;
      }
      Wedge& w = m_wedge[i];
      w.usable = true;
      w.a = m_s.point(e.v0);
      w.normal = normal;
      int s1 = sgn(dot(normal[0], inward[1])), s2 = sgn(dot(normal[1], inward[0]));
      if (s1 == 0 || s2 == 0) {
        w.flat = true;
        w.m1 = normal[0];
        continue;
      }
      w.m1 = Rational(s1) * normal[0];
      w.m2 = Rational(s2) * normal[1];
    }
  }

  /// Whether all of segment j lies strictly inside edge i's wedge W or -W.
  bool segment_in_wedge(std::size_t i, std::size_t j) const {
    const Wedge& w = m_wedge[i];
    if (!w.usable) return false;
    const Point_3 &p = m_s.point(m_s.edges()[j].v0), &q = m_s.point(m_s.edges()[j].v1);
    if (w.flat) {
      int sp = sgn(dot(w.m1, p - w.a)), sq = sgn(dot(w.m1, q - w.a));
      return sp * sq > 0;
    }
    int p1 = sgn(dot(w.m1, p - w.a)), p2 = sgn(dot(w.m2, p - w.a));
    int q1 = sgn(dot(w.m1, q - w.a)), q2 = sgn(dot(w.m2, q - w.a));
    return (p1 > 0 && p2 > 0 && q1 > 0 && q2 > 0) || (p1 < 0 && p2 < 0 && q1 < 0 && q2 < 0);
  }

  /// Whether all of segment j lies strictly in front of both of edge i's faces (a line from it can
  /// land on i).
  bool segment_in_front(std::size_t i, std::size_t j) const {
    const Wedge& w = m_wedge[i];
    for (const Point_3* x : {&m_s.point(m_s.edges()[j].v0), &m_s.point(m_s.edges()[j].v1)})
      for (const Vector_3& n : w.normal)
        if (sgn(dot(n, *x - w.a)) <= 0) return false;
    return true;
  }

  /// Per edge: the edges it may share an E4 node with (neither a shared vertex nor pruned), and
  /// the edges whose lines are coplanar with its own. Built once the pair table is complete.
  void candidate_sets() {
    std::size_t words = (m_ne + 63) / 64;
    m_free.assign(m_ne, EdgeBits(words, 0));
    m_coplanar.assign(m_ne, EdgeBits(words, 0));
    for (std::size_t i = 0; i < m_ne; ++i)
      for (std::size_t j = 0; j < m_ne; ++j) {
        if (i == j) continue;
        if (!(rel(i, j) & (shares_vertex | no_common_node))) set_bit(m_free[i], j);
        if (rel(i, j) & coplanar_lines) set_bit(m_coplanar[i], j);
      }
  }
  const EdgeBits& free_with(std::size_t i) const { return m_free[i]; }
  const EdgeBits& coplanar_with(std::size_t i) const { return m_coplanar[i]; }

  /// The plane of the coplanar pair (a, b), a < b, built on first use.
  const CoplanarPlane& plane(std::size_t a, std::size_t b) { return plane_mut(a, b); }
  CoplanarPlane& plane_mut(std::size_t a, std::size_t b) {
    int& at = m_plane_index[a * m_ne + b];
    if (at >= 0) return m_planes[static_cast<std::size_t>(at)];
    at = static_cast<int>(m_planes.size());
    CoplanarPlane& c = m_planes.emplace_back();
    c.crossing.assign((m_ne + 63) / 64, 0);
    const auto& edges = m_s.edges();
    c.origin = m_s.point(edges[a].v0);
    c.normal = cross(lines[a].d, lines[b].d);
    if (c.normal.is_zero()) c.normal = cross(lines[a].d, m_s.point(edges[b].v0) - c.origin);
    if (c.normal.is_zero()) return c; // the same line
    c.valid = true;
    c.normal_iv = to_interval(c.normal);
    c.origin_iv = to_interval(c.origin);
    // Each vertex's side, filtered (the exact sign only where the interval cannot decide)
    const std::size_t nv = m_s.vertices().size();
    m_side.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      int sv = certain_sign(dot(c.normal_iv, m_s.point_iv(static_cast<int>(v)) - c.origin_iv));
      m_side[v] = static_cast<signed char>(
          sv != uncertain ? sv : sgn(dot(c.normal, m_s.point(static_cast<int>(v)) - c.origin)));
    }
    for (std::size_t e = 0; e < m_ne; ++e)
      if (m_side[static_cast<std::size_t>(edges[e].v0)] * m_side[static_cast<std::size_t>(edges[e].v1)] < 0)
        set_bit(c.crossing, e);
    return c;
  }

  /// Where edge e (crossing it) pierces the plane of the coplanar pair (a, b).
  const Point_3& pierce(CoplanarPlane& c, std::size_t e) {
    auto it = c.pierce.find(e);
    if (it != c.pierce.end()) return it->second;
    const Point_3 &c0 = m_s.point(m_s.edges()[e].v0), &c1 = m_s.point(m_s.edges()[e].v1);
    Rational s0 = dot(c.normal, c0 - c.origin), s1 = dot(c.normal, c1 - c.origin);
    return c.pierce.emplace(e, c0 + Rational(s0 / (s0 - s1)) * (c1 - c0)).first->second;
  }
  /// An enclosure of that piercing point, from the vertices' enclosures (no exact arithmetic).
  IntervalVector_3 pierce_iv(const CoplanarPlane& c, std::size_t e) const {
    const IntervalVector_3 &c0 = m_s.point_iv(m_s.edges()[e].v0), &c1 = m_s.point_iv(m_s.edges()[e].v1);
    Interval s0 = dot(c.normal_iv, c0 - c.origin_iv), s1 = dot(c.normal_iv, c1 - c.origin_iv);
    return c0 + (s0 / (s0 - s1)) * (c1 - c0);
  }

private:
  const SkeletonScene& m_s;
  std::size_t m_ne;
  std::vector<std::uint8_t> m_rel;
  std::vector<Wedge> m_wedge;
  std::vector<EdgeBits> m_free, m_coplanar;
  std::vector<int> m_plane_index; ///< per pair (a, b): its plane in m_planes, or -1
  std::deque<CoplanarPlane> m_planes;
  std::vector<signed char> m_side; ///< scratch: each vertex's side of the plane being built
};

void Finder::e4() {
  std::size_t ne = m_s.edges().size();
  E4Search shared(m_s);
  shared.pair_relations();
  e4_pruning(shared);
  shared.candidate_sets();
  std::vector<E4Search> per_thread(m_threads, shared); // each with its own cache of coplanar planes
  run_loop(ne, [&](std::size_t i, Found& out, unsigned worker) {
    E4Search& search = per_thread[worker];
    for_each_common({&search.free_with(i)}, i, [&](std::size_t j) {
      // A coplanar first pair is the quadruple's plane: both other edges must cross it strictly
      const CoplanarPlane* first = search.rel(i, j) & coplanar_lines ? &search.plane(i, j) : nullptr;
      if (first && !first->valid) return;
      const EdgeBits* k_set = first ? &first->crossing : &search.free_with(i);
      for_each_common({&search.free_with(i), &search.free_with(j), k_set}, j, [&](std::size_t k) {
        if (first) {
          for_each_common({&search.free_with(i), &search.free_with(j), &search.free_with(k), &first->crossing}, k,
                          [&](std::size_t l) { e4_quadruple(out, search, {i, j, k, l}); });
          return;
        }
        e4_triple(out, search, i, j, k);
      });
    });
  }, "nodes e4", "edges", 3);
}

void Finder::e4_triple(Found& out, E4Search& search, std::size_t i, std::size_t j, std::size_t k) const {
  // The quadruple's plane is the first coplanar pair in the order e4_quadruple takes them ((i, j)
  // is not one): (i, k) holds for every l; else (i, l) where it holds, and (j, k) for the rest
  const EdgeBits &fi = search.free_with(i), &fj = search.free_with(j), &fk = search.free_with(k);
  auto each_l = [&](const EdgeBits& also) {
    for_each_common({&fi, &fj, &fk, &also}, k, [&](std::size_t l) { e4_quadruple(out, search, {i, j, k, l}); });
  };
  if (search.rel(i, k) & coplanar_lines) {
    const CoplanarPlane& p = search.plane(i, k);
    if (p.valid && p.crosses(j)) each_l(p.crossing);
    return;
  }
  if (search.rel(j, k) & coplanar_lines) {
    const CoplanarPlane& p = search.plane(j, k);
    if (!p.valid || !p.crosses(i)) {
      each_l(search.coplanar_with(i));
      return;
    }
    EdgeBits also = search.coplanar_with(i);
    for (std::size_t w = 0; w < also.size(); ++w) also[w] |= p.crossing[w];
    each_l(also);
    return;
  }
  each_l(fk);
}

void Finder::e4_pruning(E4Search& search) {
  // Silhouette pruning: a line meeting edge i at an interior point and another point p is crossing
  // at i when p lies strictly inside the wedge W spanned by i's two faces (or its opposite -W): the
  // plane through i and p separates them. Such a line can still be a node if it lands on i, which
  // needs i at an end of the span and p on the free side, strictly in front of both of i's faces
  // (lands_from). A pair (i, j) with all of segment j strictly in W or -W crosses at i; unless all
  // of j is also in front of both faces it has no node. A quadruple with more than two edges
  // crossed has none either: a free segment has two ends.
  const auto& edges = m_s.edges();
  std::size_t ne = edges.size();
  search.wedges();
  // Enclosures: an edge strictly inside one and an edge strictly behind one of its planes have no
  // common free line; a line landing on an edge of the enclosure itself runs inside it near that
  // edge, so it cannot reach an edge behind
  for (std::size_t i = 0; i < ne; ++i)
    for (std::size_t j = i + 1; j < ne; ++j)
      if (separated(m_edge_sides[i], m_edge_sides[j])) search.mark_both(i, j, no_common_node);
  auto lands = [&](std::size_t i, std::size_t j) {
    if (!search.segment_in_front(i, j)) return false;
    int o = m_enclosure_of[static_cast<std::size_t>(edges[i].faces[0])];
    return o < 0 || o != m_enclosure_of[static_cast<std::size_t>(edges[i].faces[1])] ||
           m_edge_sides[j][static_cast<std::size_t>(o)] >= 0;
  };
  for (std::size_t i = 0; i < ne; ++i)
    for (std::size_t j = 0; j < ne; ++j) {
      if (i == j || !search.segment_in_wedge(i, j)) continue;
      search.mark(i, j, crossed_at_first);
      if (!lands(i, j)) search.mark_both(i, j, no_common_node);
    }
}

void Finder::e4_quadruple(Found& out, E4Search& search, const std::array<std::size_t, 4>& q) const {
  int crossed = 0;
  for (std::size_t x = 0; x < 4; ++x) {
    bool c = false;
    for (std::size_t y = 0; y < 4; ++y) c = c || (search.rel(q[x], q[y]) & crossed_at_first);
    crossed += c;
  }
  if (crossed > 2) return;
  // A coplanar pair: the transversal is the line through the other two's piercing points
  for (std::size_t x = 0; x < 4; ++x)
    for (std::size_t y = x + 1; y < 4; ++y)
      if (search.rel(q[x], q[y]) & coplanar_lines) {
        coplanar_quadruple(out, search, q, x, y);
        return;
      }
  const auto& edges = m_s.edges();
  std::array<IntervalVector_3, 4> p_iv, q_iv;
  for (std::size_t x = 0; x < 4; ++x) {
    p_iv[x] = m_s.point_iv(edges[q[x]].v0);
    q_iv[x] = m_s.point_iv(edges[q[x]].v1);
  }
  if (certainly_none_inside(p_iv, q_iv)) return; // the filter: no transversal meets all four edges inside
  std::array<E4Generator, 4> g;
  for (std::size_t x = 0; x < 4; ++x) g[x] = {m_s.point(edges[q[x]].v0), m_s.point(edges[q[x]].v1)};
  E4Result res = lines_through_four(g);
  if (res.kind == E4Result::Kind::infinitely_many) {
    ++out.infinite_families;
    return;
  }
  for (const E4Line& t : res.lines) {
    bool inside = true;
    for (std::size_t x = 0; x < 4 && inside; ++x)
      inside = t.t[x] && compare(*t.t[x], QuadraticNumber(0)) > 0 && compare(*t.t[x], QuadraticNumber(1)) < 0;
    if (!inside) continue;
    QuadraticNumber dd = dot(t.direction, t.direction);
    std::vector<QuadraticNumber> ts;
    for (std::size_t x = 0; x < 4; ++x) ts.push_back(dot(*t.meets[x] - t.point, t.direction) / dd);
    std::size_t lo = 0, hi = 0;
    for (std::size_t x = 1; x < 4; ++x) {
      if (compare(ts[x], ts[lo]) < 0) lo = x;
      if (compare(ts[x], ts[hi]) > 0) hi = x;
    }
    // The rounded meeting points must be far more accurate than the BVH's margin: bound the
    // rounding of each a + b√r by the size of its parts, else test every face
    double worst = 0;
    for (const QuadraticPoint_3* m : {&*t.meets[lo], &*t.meets[hi]})
      for (const QuadraticNumber* c : {&m->x, &m->y, &m->z})
        worst = std::max(worst, std::abs(to_real(c->rational_part())) +
                                    std::abs(to_real(c->root_coefficient())) * std::sqrt(to_real(c->radicand())));
    bool accurate = 16 * 0x1p-52 * worst < 0.25 * m_s.line_margin();
    consider(out, TraceLine<QuadraticNumber>{t.point, t.direction}, ts[lo], ts[hi], to_d(*t.meets[lo]),
             to_d(*t.meets[hi]), accurate);
  }
}

void Finder::coplanar_quadruple(Found& out, E4Search& search, const std::array<std::size_t, 4>& q, std::size_t x,
                                std::size_t y) const {
  // Edges a, b coplanar (parallel, or their lines meet off the segments): a line meeting both at
  // interior points lies in their plane, so it is the line through the points where c and d pierce it
  const auto& edges = m_s.edges();
  std::size_t a = q[x], b = q[y];
  std::array<std::size_t, 2> others{};
  std::size_t o = 0;
  for (std::size_t k = 0; k < 4; ++k)
    if (k != x && k != y) others[o++] = q[k];
  CoplanarPlane& plane = search.plane_mut(a, b);
  if (!plane.valid) return; // the same line
  for (std::size_t k = 0; k < 2; ++k)
    if (!plane.crosses(others[k])) return; // in the plane, or not crossing it strictly inside
  // The filter: the line through the piercing points, in intervals, certainly misses the inside
  // of a or b (both ends certainly on one side of it in the plane)
  IntervalVector_3 q0 = search.pierce_iv(plane, others[0]), q1 = search.pierce_iv(plane, others[1]);
  IntervalVector_3 dq = q1 - q0;
  for (std::size_t e : {a, b}) {
    int s0 = certain_sign(dot(plane.normal_iv, cross(dq, m_s.point_iv(edges[e].v0) - q0))),
        s1 = certain_sign(dot(plane.normal_iv, cross(dq, m_s.point_iv(edges[e].v1) - q0)));
    if (s0 != uncertain && s1 != uncertain && s0 * s1 >= 0) return;
  }
  std::array<Point_3, 2> pierce;
  for (std::size_t k = 0; k < 2; ++k) pierce[k] = search.pierce(plane, others[k]);
  if (pierce[0] == pierce[1]) return;
  PluckerLine l = PluckerLine::through(pierce[0], pierce[1]);
  std::vector<Rational> ts{Rational(0), Rational(1)};
  Vector_3 d = pierce[1] - pierce[0];
  Rational dd = dot(d, d);
  for (std::size_t e : {a, b}) {
    if (classify_segment(l, m_s.point(edges[e].v0), m_s.point(edges[e].v1)) != SegmentStab::interior) return;
    std::optional<Point_3> m = meeting_point(l, search.lines[e]);
    if (!m) return;
    ts.push_back(dot(*m - pierce[0], d) / dd);
  }
  consider_rational(out, pierce[0], d, ts);
}

void Finder::face_nodes() {
  const auto& faces = m_s.faces();
  const auto& edges = m_s.edges();
  // FvE and FEE: lines in a face's plane through the points where edges pierce it
  run_loop(faces.size(), [&](std::size_t f, Found& out, unsigned) {
    const SkeletonFace& face = faces[f];
    std::vector<Point_3> pierce;
    for (const SkeletonEdge& e : edges) {
      // The filter first: both ends certainly on one side (or on the plane) cannot pierce it
      int ca = certain_sign(
              dot(m_s.normal_iv(static_cast<int>(f)), m_s.point_iv(e.v0) - m_s.origin_iv(static_cast<int>(f)))),
          cb = certain_sign(
              dot(m_s.normal_iv(static_cast<int>(f)), m_s.point_iv(e.v1) - m_s.origin_iv(static_cast<int>(f))));
      if (ca != uncertain && cb != uncertain && ca * cb >= 0) continue;
      const Point_3 &a = m_s.point(e.v0), &b = m_s.point(e.v1);
      Rational sa = dot(face.normal, a - face.origin), sb = dot(face.normal, b - face.origin);
      if (sgn(sa) * sgn(sb) >= 0) continue;
      pierce.push_back(a + Rational(sa / (sa - sb)) * (b - a));
    }
    std::vector<std::vector<signed char>> sides;
    for (const Point_3& x : pierce) sides.push_back(sides_of(x));
    for (int w : m_s.vertices_in_plane(static_cast<int>(f))) {
      const Point_3& p = m_s.point(w);
      for (std::size_t i = 0; i < pierce.size(); ++i)
        if (!separated(m_vertex_sides[static_cast<std::size_t>(w)], sides[i]))
          consider_rational(out, p, pierce[i] - p, {Rational(0), Rational(1)});
    }
    for (std::size_t i = 0; i < pierce.size(); ++i)
      for (std::size_t j = i + 1; j < pierce.size(); ++j)
        if (!(pierce[i] == pierce[j]) && !separated(sides[i], sides[j]))
          consider_rational(out, pierce[i], pierce[j] - pierce[i], {Rational(0), Rational(1)});
  }, "nodes fve, fee", "faces");
  // FF: the line common to two face planes, where it meets both faces
  run_loop(faces.size(), [&](std::size_t f, Found& out, unsigned) {
    for (std::size_t g = f + 1; g < faces.size(); ++g) {
      const SkeletonFace &a = faces[f], &b = faces[g];
      Vector_3 d = cross(a.normal, b.normal);
      if (d.is_zero()) continue;
      Rational ha = dot(a.normal, a.origin - Point_3{0, 0, 0}), hb = dot(b.normal, b.origin - Point_3{0, 0, 0});
      Vector_3 c = Rational(1 / dot(d, d)) * (ha * cross(b.normal, d) + hb * cross(d, a.normal));
      TraceLine<Rational> line{Point_3{c.x, c.y, c.z}, d};
      auto ea = in_plane_extent(m_s, static_cast<int>(f), line), eb = in_plane_extent(m_s, static_cast<int>(g), line);
      if (!ea || !eb) continue;
      // A span joining the two faces' extents: the middle of their overlap, or the gap between them
      Rational lo = std::max(ea->first, eb->first), hi = std::min(ea->second, eb->second);
      std::vector<Rational> ts =
          lo <= hi ? std::vector<Rational>{Rational((lo + hi) / 2)} : std::vector<Rational>{hi, lo};
      consider_rational(out, line.p, d, ts);
    }
  }, "nodes ff", "faces", 1);
}

} // namespace

SkeletonNodes SkeletonNodes::find(const SkeletonScene& scene, const NodeFinderOptions& options) {
  Finder finder(scene, options);
  SkeletonNodes out;
  auto timed = [&](std::size_t phase, auto&& loop) {
    auto t0 = std::chrono::steady_clock::now();
    loop();
    out.m_seconds[phase] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  timed(0, [&] { finder.vv(); });
  timed(1, [&] { finder.face_nodes(); });
  timed(2, [&] { finder.vee(); });
  if (options.e4) timed(3, [&] { finder.e4(); });
  out.m_nodes = std::move(finder.found.nodes);
  // Deterministic order: by type, then generators (loops run in index order, so ties keep it)
  std::stable_sort(out.m_nodes.begin(), out.m_nodes.end(), [](const Node& a, const Node& b) {
    return std::tie(a.type, a.vertices, a.edges, a.faces) < std::tie(b.type, b.vertices, b.edges, b.faces);
  });
  for (const Node& n : out.m_nodes) {
    ++out.m_counts.by_type[static_cast<std::size_t>(n.type)];
    if (n.lo.at_generator || n.hi.at_generator) ++out.m_counts.at_generator;
    for (Degeneracy d : n.tags) out.m_counts.by_tag.add(d);
  }
  out.m_counts.e4_infinite_families = finder.found.infinite_families;
  out.m_counts.inexact_failures = finder.found.inexact_failures;
  out.m_counts.lines_traced = finder.found.lines_traced;
  out.m_counts.filter_faces = finder.found.filter_faces;
  out.m_counts.filter_exact = finder.found.filter_exact;
  return out;
}

namespace {

std::size_t limb_bytes(const Rational& q) {
  return (static_cast<std::size_t>(q.get_num_mpz_t()->_mp_alloc) +
          static_cast<std::size_t>(q.get_den_mpz_t()->_mp_alloc)) *
         sizeof(mp_limb_t);
}
std::size_t limb_bytes(const QuadraticNumber& x) {
  return limb_bytes(x.rational_part()) + limb_bytes(x.root_coefficient()) + limb_bytes(x.radicand());
}

} // namespace

std::size_t SkeletonNodes::bytes() const {
  std::size_t b = sizeof(*this) + m_nodes.capacity() * sizeof(Node);
  for (const Node& n : m_nodes) {
    b += (n.vertices.capacity() + n.edges.capacity() + n.faces.capacity()) * sizeof(int);
    b += (n.vertex_t.capacity() + n.edge_t.capacity()) * sizeof(QuadraticNumber) + n.tags.capacity();
    for (const QuadraticNumber* c :
         {&n.point.x, &n.point.y, &n.point.z, &n.direction.x, &n.direction.y, &n.direction.z})
      b += limb_bytes(*c);
    for (const auto* ts : {&n.vertex_t, &n.edge_t})
      for (const QuadraticNumber& t : *ts) b += limb_bytes(t);
    for (const NodeExtremity* e : {&n.lo, &n.hi})
      if (e->t) b += limb_bytes(*e->t);
  }
  return b;
}

bool SkeletonNodes::is_valid(std::ostream* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why << "SkeletonNodes: " << m << '\n';
    return false;
  };
  NodeCounts c;
  for (std::size_t i = 0; i < m_nodes.size(); ++i) {
    const Node& n = m_nodes[i];
    for (const auto* v : {&n.vertices, &n.edges, &n.faces})
      if (!std::is_sorted(v->begin(), v->end()) || std::adjacent_find(v->begin(), v->end()) != v->end())
        return fail("node " + std::to_string(i) + ": generators not sorted and unique");
    if (!std::is_sorted(n.tags.begin(), n.tags.end()) ||
        std::adjacent_find(n.tags.begin(), n.tags.end()) != n.tags.end())
      return fail("node " + std::to_string(i) + ": tags not sorted and unique");
    if (n.direction.is_zero()) return fail("node " + std::to_string(i) + ": zero direction");
    for (const auto* ts : {&n.vertex_t, &n.edge_t})
      for (const QuadraticNumber& t : *ts) {
        auto sign3 = [](std::strong_ordering c) { return c < 0 ? -1 : c > 0 ? 1 : 0; };
        int lo = n.lo.t ? sign3(compare(t, *n.lo.t)) : 1;
        int hi = n.hi.t ? sign3(compare(t, *n.hi.t)) : -1;
        if (lo < 0 || hi > 0 || (lo == 0 && !n.lo.at_generator) || (hi == 0 && !n.hi.at_generator))
          return fail("node " + std::to_string(i) + ": a generator outside its free segment");
      }
    if (i > 0) {
      const Node& p = m_nodes[i - 1];
      if (std::tie(p.type, p.vertices, p.edges, p.faces) == std::tie(n.type, n.vertices, n.edges, n.faces) &&
          same_line(p, n))
        return fail("nodes " + std::to_string(i - 1) + " and " + std::to_string(i) +
                    " are the same line with the same generators");
    }
    ++c.by_type[static_cast<std::size_t>(n.type)];
  }
  if (c.by_type != m_counts.by_type) return fail("counts by type disagree with the nodes");
  return true;
}

} // namespace penumbra
