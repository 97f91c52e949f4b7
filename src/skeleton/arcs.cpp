#include "penumbra/skeleton/arcs.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"

#include "penumbra/exact/plucker.hpp"
#include "penumbra/skeleton/internal/trace_refs.hpp"
#include "penumbra/skeleton/internal/line_trace.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace penumbra {

std::string_view to_string(ArcType t) {
  switch (t) {
  case ArcType::EV: return "EV";
  case ArcType::EEE: return "EEE";
  case ArcType::Fv: return "Fv";
  case ArcType::FE: return "FE";
  }
  return "?";
}

std::string to_string(const ArcSupport& s) {
  std::ostringstream os;
  os << to_string(s.type) << '(';
  switch (s.type) {
  case ArcType::EV: os << "vertex " << s.vertex << ", edge " << s.edges[0]; break;
  case ArcType::EEE: os << "edges " << s.edges[0] << ", " << s.edges[1] << ", " << s.edges[2]; break;
  case ArcType::Fv: os << "plane of face " << s.plane << ", vertex " << s.vertex; break;
  case ArcType::FE: os << "plane of face " << s.plane << ", edge " << s.edges[0]; break;
  }
  os << ')';
  return os.str();
}

std::uint64_t ArcCounts::total() const {
  std::uint64_t t = 0;
  for (std::uint64_t c : by_type) t += c;
  return t;
}

void ArcCounts::add(const ArcCounts& o) {
  for (std::size_t t = 0; t < arc_type_count; ++t) {
    by_type[t] += o.by_type[t];
    supports[t] += o.supports[t];
  }
  by_tag.add(o.by_tag);
  degenerate_supports += o.degenerate_supports;
  lines_traced += o.lines_traced;
  filter_faces += o.filter_faces;
  filter_exact += o.filter_exact;
  coincident_nodes += o.coincident_nodes;
  inexact_failures += o.inexact_failures;
}

namespace {

Vector_3 rational_vector(const QuadraticVector_3& v) {
  if (!v.x.is_rational() || !v.y.is_rational() || !v.z.is_rational())
    throw std::logic_error("SkeletonArcs: an irrational line on a pencil");
  return {v.x.rational_part(), v.y.rational_part(), v.z.rational_part()};
}
Point_3 rational_point(const QuadraticPoint_3& p) {
  if (!p.x.is_rational() || !p.y.is_rational() || !p.z.is_rational())
    throw std::logic_error("SkeletonArcs: an irrational line on a pencil");
  return {p.x.rational_part(), p.y.rational_part(), p.z.rational_part()};
}

bool contains(const std::vector<int>& v, int x) { return std::binary_search(v.begin(), v.end(), x); }

/// Parameter t of the point where the line p + t·d meets the line a + s·u (they meet; d, u not
/// parallel): (a - p) x u = t (d x u).
template <class N, class P, class V>
N meet_parameter(const P& p, const V& d, const P& a, const V& u) {
  V du = cross(d, u);
  return N(dot(cross(a - p, u), du) / dot(du, du));
}

/// What a node's line meets, as constraints: its vertices, the edges it meets (generators, edges at
/// its vertices, and edges lying in its planes that it meets), the planes holding it.
struct NodeContacts {
  std::vector<int> vertices, edges, planes;
};

NodeContacts contacts_of(const SkeletonScene& s, const std::vector<int>& plane_of, const Node& n) {
  NodeContacts c;
  c.vertices = n.vertices;
  std::set<int> edges(n.edges.begin(), n.edges.end()), planes;
  for (int v : n.vertices)
    for (int e : s.vertices()[static_cast<std::size_t>(v)].edges) edges.insert(e);
  if (!n.faces.empty()) {
    Point_3 p = rational_point(n.point);
    Vector_3 d = rational_vector(n.direction);
    for (int f : n.faces) {
      if (!planes.insert(plane_of[static_cast<std::size_t>(f)]).second) continue;
      // Edges lying in the plane (the faces' own and others'), met by the line at a closed point
      const std::vector<int>& in_plane = s.vertices_in_plane(f);
      for (int w : in_plane)
        for (int e : s.vertices()[static_cast<std::size_t>(w)].edges) {
          const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
          if (edge.v0 != w || !std::binary_search(in_plane.begin(), in_plane.end(), edge.v1)) continue;
          const Point_3& a = s.point(edge.v0);
          Vector_3 u = s.point(edge.v1) - a;
          if (cross(d, u).is_zero()) continue; // along the line: lies in it, not a crossing
          Rational t = meet_parameter<Rational>(a, u, p, d); // parameter along the edge (coplanar lines)
          if (sgn(t) >= 0 && t <= 1) edges.insert(e);
        }
    }
  }
  c.edges.assign(edges.begin(), edges.end());
  c.planes.assign(planes.begin(), planes.end());
  return c;
}

bool satisfies(const NodeContacts& c, const ArcSupport& s) {
  switch (s.type) {
  case ArcType::EV: return contains(c.vertices, s.vertex) && contains(c.edges, s.edges[0]);
  case ArcType::EEE:
    return contains(c.edges, s.edges[0]) && contains(c.edges, s.edges[1]) &&
           contains(c.edges, s.edges[2]);
  case ArcType::Fv: return contains(c.vertices, s.vertex) && contains(c.planes, s.plane);
  case ArcType::FE: return contains(c.edges, s.edges[0]) && contains(c.planes, s.plane);
  }
  return false;
}

/// Supports the builder can parameterise: EV with the vertex off the edge's line and the fan off
/// the planes of the edge's faces (those lines are Fv lines); EEE pairwise skew; FE with the edge
/// piercing the plane strictly inside; Fv with the vertex in the plane.
bool parameterisable(const SkeletonScene& s, const ArcSupport& a) {
  auto edge = [&](int e) -> const SkeletonEdge& { return s.edges()[static_cast<std::size_t>(e)]; };
  switch (a.type) {
  case ArcType::EV: {
    const SkeletonEdge& e = edge(a.edges[0]);
    if (e.v0 == a.vertex || e.v1 == a.vertex) return false;
    const Point_3& v = s.point(a.vertex);
    Vector_3 n = cross(s.point(e.v0) - v, s.point(e.v1) - v);
    if (n.is_zero()) return false;
    for (int f : e.faces)
      if (cross(n, s.faces()[static_cast<std::size_t>(f)].normal).is_zero()) return false;
    return true;
  }
  case ArcType::EEE: {
    std::array<PluckerLine, 3> l;
    for (std::size_t k = 0; k < 3; ++k)
      l[k] = PluckerLine::through(s.point(edge(a.edges[k]).v0), s.point(edge(a.edges[k]).v1));
    return side(l[0], l[1]) != Sign::zero && side(l[0], l[2]) != Sign::zero && side(l[1], l[2]) != Sign::zero;
  }
  case ArcType::Fv: return true;
  case ArcType::FE: {
    const SkeletonFace& f = s.faces()[static_cast<std::size_t>(a.plane)];
    const SkeletonEdge& e = edge(a.edges[0]);
    return sgn(dot(f.normal, s.point(e.v0) - f.origin)) * sgn(dot(f.normal, s.point(e.v1) - f.origin)) < 0;
  }
  }
  return false;
}

ArcSupport ev(int v, int e) { return ArcSupport{ArcType::EV, v, {e, -1, -1}, -1}; }
ArcSupport eee(int a, int b, int c) {
  std::array<int, 3> e{a, b, c};
  std::sort(e.begin(), e.end());
  return ArcSupport{ArcType::EEE, -1, e, -1};
}

/// One candidate interval of a support: the line traced, and the span of the support's generators.
struct MidLine {
  Point_3 p;
  Vector_3 d;
  Rational lo, hi;
};

class Builder {
public:
  Builder(const SkeletonScene& s, const SkeletonNodes& nodes, std::vector<int> plane_of,
          Predicates predicates = Predicates::exact)
      : m_s(s), m_nodes(nodes.nodes()), m_plane_of(std::move(plane_of)), m_predicates(predicates) {
    for (const Node& n : m_nodes) m_contacts.push_back(contacts_of(m_s, m_plane_of, n));
    m_by_vertex.resize(m_s.vertices().size());
    m_by_edge.resize(m_s.edges().size());
    for (std::size_t i = 0; i < m_nodes.size(); ++i) {
      for (int v : m_contacts[i].vertices) m_by_vertex[static_cast<std::size_t>(v)].push_back(static_cast<int>(i));
      for (int e : m_contacts[i].edges) m_by_edge[static_cast<std::size_t>(e)].push_back(static_cast<int>(i));
    }
  }

  /// The arcs of the catalogues of the nodes `from` names (all if empty), in the order of their
  /// supports; the supports traced on `threads` threads, each into its own list, then joined.
  void run(std::vector<Arc>& arcs, ArcCounts& counts, const std::vector<int>& from = {}, unsigned threads = 1,
           const ProgressSink* progress = nullptr) {
    std::set<ArcSupport> supports;
    if (from.empty())
      for (const Node& n : m_nodes)
        for (const ArcSupport& a : SkeletonArcs::catalogue(m_s, m_plane_of, n)) supports.insert(a);
    for (int i : from)
      for (const ArcSupport& a : SkeletonArcs::catalogue(m_s, m_plane_of, m_nodes[static_cast<std::size_t>(i)]))
        supports.insert(a);
    PhaseProgress meter(progress, "arcs", supports.size(), "supports");
    if (threads <= 1) {
      for (const ArcSupport& a : supports) {
        support_arcs(a, arcs, counts);
        meter.advance();
      }
      return;
    }
    const std::vector<ArcSupport> list(supports.begin(), supports.end());
    std::vector<std::pair<std::vector<Arc>, ArcCounts>> found(list.size());
    parallel_for(list.size(), threads, [&](std::size_t i, unsigned) {
      support_arcs(list[i], found[i].first, found[i].second);
      meter.advance();
    });
    for (auto& [a, c] : found) {
      std::move(a.begin(), a.end(), std::back_inserter(arcs));
      counts.add(c);
    }
  }

  /// The arcs of one support, appended to `arcs`.
  void support_arcs(const ArcSupport& a, std::vector<Arc>& arcs, ArcCounts& counts) {
    ++counts.supports[static_cast<std::size_t>(a.type)];
    if (!parameterisable(m_s, a)) {
      ++counts.degenerate_supports;
      return;
    }
    std::vector<int> on;
    const std::vector<int>& pool = a.type == ArcType::EV || a.type == ArcType::Fv
                                       ? m_by_vertex[static_cast<std::size_t>(a.vertex)]
                                       : m_by_edge[static_cast<std::size_t>(a.edges[0])];
    for (int i : pool)
      if (satisfies(m_contacts[static_cast<std::size_t>(i)], a)) on.push_back(i);
    if (a.type == ArcType::EEE)
      regulus(a, on, arcs, counts);
    else
      pencil(a, on, arcs, counts);
  }

  const std::vector<int>& plane_of() const { return m_plane_of; }
  const SkeletonScene& skeleton_scene() const { return m_s; }
  const Node& node(int i) const { return m_nodes[static_cast<std::size_t>(i)]; }

private:
  const SkeletonEdge& edge(int e) const { return m_s.edges()[static_cast<std::size_t>(e)]; }

  /// EV, Fv, FE: lines through a centre c in a plane with normal nrm. EV's lines meet the edge
  /// (directions in the wedge from c towards it, less than a half turn); Fv and FE take every
  /// direction, unoriented (a half turn from a reference direction in the plane).
  void pencil(const ArcSupport& a, const std::vector<int>& on, std::vector<Arc>& arcs, ArcCounts& counts) {
    Point_3 c;
    Vector_3 nrm, wa, wb, ref;
    bool wedge = a.type == ArcType::EV;
    if (wedge) {
      c = m_s.point(a.vertex);
      wa = m_s.point(edge(a.edges[0]).v0) - c;
      wb = m_s.point(edge(a.edges[0]).v1) - c;
      nrm = cross(wa, wb);
    } else {
      const SkeletonFace& f = m_s.faces()[static_cast<std::size_t>(a.plane)];
      nrm = f.normal;
      if (a.type == ArcType::Fv) {
        c = m_s.point(a.vertex);
      } else {
        const Point_3 &p0 = m_s.point(edge(a.edges[0]).v0), &p1 = m_s.point(edge(a.edges[0]).v1);
        Rational s0 = dot(nrm, p0 - f.origin), s1 = dot(nrm, p1 - f.origin);
        c = p0 + Rational(s0 / (s0 - s1)) * (p1 - p0);
      }
      ref = cross(nrm, Vector_3{1, 0, 0});
      if (ref.is_zero()) ref = cross(nrm, Vector_3{0, 1, 0});
    }
    auto turn = [&](const Vector_3& x, const Vector_3& y) { return sgn(dot(nrm, cross(x, y))); };
    std::vector<std::pair<Vector_3, int>> dirs;
    for (int i : on) {
      Vector_3 d = rational_vector(m_nodes[static_cast<std::size_t>(i)].direction);
      if (wedge) {
        if (turn(wa, d) < 0 || turn(d, wb) < 0) d = Rational(-1) * d;
        if (turn(wa, d) < 0 || turn(d, wb) < 0) continue; // not towards the edge: not on the fan
      } else {
        int t = turn(ref, d);
        if (t < 0 || (t == 0 && sgn(dot(ref, d)) < 0)) d = Rational(-1) * d;
      }
      dirs.emplace_back(d, i);
    }
    auto before = [&](const Vector_3& x, const Vector_3& y) {
      if (!wedge) {
        bool xr = turn(ref, x) == 0, yr = turn(ref, y) == 0;
        if (xr || yr) return xr && !yr;
      }
      return turn(x, y) > 0;
    };
    std::sort(dirs.begin(), dirs.end(), [&](const auto& x, const auto& y) { return before(x.first, y.first); });
    // Nodes on one line of the pencil (distinct free segments of it): the first stands for them
    std::size_t kept = 0;
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      if (kept > 0 && turn(dirs[kept - 1].first, dirs[k].first) == 0 && sgn(dot(dirs[kept - 1].first, dirs[k].first)) > 0) {
        ++counts.coincident_nodes;
        continue;
      }
      dirs[kept++] = dirs[k];
    }
    dirs.resize(kept);
    // Each direction scaled to a largest coordinate of 1, so that the lines traced between them
    // depend on the nodes' lines only, not on how each node's direction was built (which faces or
    // edges came first): the sampled line of an interval is the same whatever the scene's labels
    for (auto& [d, node] : dirs) {
      Rational m = abs(d.x);
      if (abs(d.y) > m) m = abs(d.y);
      if (abs(d.z) > m) m = abs(d.z);
      d = Rational(1 / m) * d;
    }
    std::size_t n = dirs.size();
    std::size_t intervals = wedge ? (n >= 1 ? n - 1 : 0) : n;
    for (std::size_t k = 0; k < intervals; ++k) {
      const auto &x = dirs[k], &y = dirs[(k + 1) % n];
      Vector_3 mid;
      if (n == 1)
        mid = cross(nrm, x.first);
      else if (k + 1 == n)
        mid = x.first - y.first; // from the last direction half way round to the first
      else
        mid = x.first + y.first;
      if (mid.is_zero()) continue;
      MidLine line{c, mid, Rational(0), Rational(0)};
      if (wedge) {
        const Point_3& e0 = m_s.point(edge(a.edges[0]).v0);
        line.hi = meet_parameter<Rational>(c, mid, e0, m_s.point(edge(a.edges[0]).v1) - e0);
      }
      trace(a, line, {x.second, y.second}, arcs, counts);
    }
  }

  /// EEE: lines meeting three pairwise skew edges, parameterised by where they meet the first.
  void regulus(const ArcSupport& a, const std::vector<int>& on, std::vector<Arc>& arcs, ArcCounts& counts) {
    std::array<Point_3, 3> p;
    std::array<Vector_3, 3> u;
    for (std::size_t k = 0; k < 3; ++k) {
      p[k] = m_s.point(edge(a.edges[k]).v0);
      u[k] = m_s.point(edge(a.edges[k]).v1) - p[k];
    }
    QuadraticPoint_3 p0 = lift(p[0]);
    QuadraticVector_3 u0 = lift(u[0]);
    std::vector<std::pair<QuadraticNumber, int>> at;
    for (int i : on) {
      const Node& node = m_nodes[static_cast<std::size_t>(i)];
      if (cross(node.direction, u0).is_zero()) continue;
      at.emplace_back(meet_parameter<QuadraticNumber>(p0, u0, node.point, node.direction), i);
    }
    std::sort(at.begin(), at.end(), [](const auto& x, const auto& y) { return compare(x.first, y.first) < 0; });
    for (std::size_t k = 0; k + 1 < at.size(); ++k) {
      if (compare(at[k].first, at[k + 1].first) == 0) {
        ++counts.coincident_nodes;
        continue;
      }
      Point_3 x = p[0] + rational_between(at[k].first, at[k + 1].first) * u[0];
      Vector_3 d = cross(cross(p[1] - x, u[1]), cross(p[2] - x, u[2]));
      if (d.is_zero() || cross(d, u[1]).is_zero() || cross(d, u[2]).is_zero()) continue;
      Rational t1 = meet_parameter<Rational>(x, d, p[1], u[1]), t2 = meet_parameter<Rational>(x, d, p[2], u[2]);
      MidLine line{x, d, std::min({Rational(0), t1, t2}), std::max({Rational(0), t1, t2})};
      trace(a, line, {at[k].second, at[k + 1].second}, arcs, counts);
    }
  }

  void trace(const ArcSupport& a, const MidLine& line, std::array<int, 2> ends, std::vector<Arc>& arcs,
             ArcCounts& counts) {
    ++counts.lines_traced;
    auto [r0, r1] = internal::trace_refs(m_s, line.p, line.d);
    if (m_predicates == Predicates::inexact) {
      TraceLine<double> dl{internal::to_double3(line.p), internal::to_double3(line.d)};
      try {
        TraceResult<double> r = trace_line(m_s, dl, to_real(line.lo), to_real(line.hi), r0, r1, true);
        if (!r.blocked) make_arc(a, line, ends, r, arcs, counts);
      } catch (const std::logic_error&) {
        ++counts.inexact_failures; // signs in double contradicted each other
      }
      return;
    }
    TraceResult<Rational> r = trace_line(m_s, TraceLine<Rational>{line.p, line.d}, line.lo, line.hi, r0, r1, true);
    counts.filter_faces += r.filtered_faces;
    counts.filter_exact += r.exact_faces;
    if (!r.blocked) make_arc(a, line, ends, r, arcs, counts);
  }

  /// The arc of a traced line (exact line, trace in M: exact or double), if the support's
  /// generators are contacts on its free segment.
  template <class M>
  void make_arc(const ArcSupport& a, const MidLine& line, std::array<int, 2> ends, const TraceResult<M>& r,
                std::vector<Arc>& arcs, ArcCounts& counts) {
    std::set<int> planes;
    for (int f : r.plane_faces) planes.insert(m_plane_of[static_cast<std::size_t>(f)]);
    std::vector<int> vertices = r.vertices, edges = r.edges;
    // The support's generators must all be tangent contacts on the free segment
    auto take = [](std::vector<int>& from, int x) {
      auto it = std::lower_bound(from.begin(), from.end(), x);
      if (it == from.end() || *it != x) return false;
      from.erase(it);
      return true;
    };
    bool ok = true;
    switch (a.type) {
    case ArcType::EV: ok = take(vertices, a.vertex) && take(edges, a.edges[0]); break;
    case ArcType::EEE: ok = take(edges, a.edges[0]) && take(edges, a.edges[1]) && take(edges, a.edges[2]); break;
    case ArcType::Fv: ok = take(vertices, a.vertex) && planes.erase(a.plane) == 1; break;
    case ArcType::FE: ok = take(edges, a.edges[0]) && planes.erase(a.plane) == 1; break;
    }
    if (!ok) return;
    Arc arc;
    arc.support = a;
    arc.nodes = ends;
    arc.point = line.p;
    arc.direction = line.d;
    arc.extremities = {std::min(r.extremity_lo, r.extremity_hi), std::max(r.extremity_lo, r.extremity_hi)};
    arc.extra_vertices = vertices;
    arc.extra_edges = edges;
    arc.extra_planes.assign(planes.begin(), planes.end());
    std::set<Degeneracy> tags;
    if (!vertices.empty()) tags.insert(Degeneracy::aligned_vertices);
    if (!edges.empty()) tags.insert(Degeneracy::many_edges);
    if (!planes.empty()) tags.insert(Degeneracy::coplanar_generators);
    if (r.grazing_vertex) tags.insert(Degeneracy::grazing);
    for (int v : r.vertices)
      if (m_s.vertices()[static_cast<std::size_t>(v)].touching) tags.insert(Degeneracy::touching);
    for (int e : r.edges)
      if (edge(e).touching) tags.insert(Degeneracy::touching);
    arc.tags.assign(tags.begin(), tags.end());
    ++counts.by_type[static_cast<std::size_t>(a.type)];
    for (Degeneracy d : arc.tags) counts.by_tag.add(d);
    arcs.push_back(std::move(arc));
  }

  const SkeletonScene& m_s;
  const std::vector<Node>& m_nodes;
  std::vector<int> m_plane_of;
  std::vector<NodeContacts> m_contacts;
  std::vector<std::vector<int>> m_by_vertex, m_by_edge;
  Predicates m_predicates;
};

} // namespace

std::vector<int> SkeletonArcs::face_planes(const SkeletonScene& s) {
  const auto& faces = s.faces();
  std::vector<int> rep(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    rep[f] = static_cast<int>(f);
    for (std::size_t g = 0; g < f; ++g)
      if (rep[g] == static_cast<int>(g) && cross(faces[f].normal, faces[g].normal).is_zero() &&
          sgn(dot(faces[f].normal, faces[g].origin - faces[f].origin)) == 0) {
        rep[f] = static_cast<int>(g);
        break;
      }
  }
  return rep;
}

std::vector<ArcSupport> SkeletonArcs::catalogue(const SkeletonScene& s, const std::vector<int>& plane_of,
                                                const Node& n) {
  std::set<ArcSupport> out;
  auto edges_at = [&](int v) -> const std::vector<int>& { return s.vertices()[static_cast<std::size_t>(v)].edges; };
  auto has_end = [&](int e, int v) {
    const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
    return edge.v0 == v || edge.v1 == v;
  };
  {
    // Drop an edge, or let a vertex slide along one of its edges
    for (int v : n.vertices) {
      for (int e : n.edges) out.insert(ev(v, e));
      for (int w : n.vertices)
        if (w != v)
          for (int e : edges_at(w))
            if (!has_end(e, v)) out.insert(ev(v, e));
    }
    std::size_t m = n.edges.size();
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = i + 1; j < m; ++j) {
        for (std::size_t k = j + 1; k < m; ++k) out.insert(eee(n.edges[i], n.edges[j], n.edges[k]));
        for (int v : n.vertices)
          for (int e : edges_at(v)) out.insert(eee(e, n.edges[i], n.edges[j]));
      }
  }
  if (!n.faces.empty()) {
    // In a plane: drop the point a vertex or an edge gives (a pencil about the other), or leave the
    // plane keeping the vertex and edges (EV), or the edges and a face edge the line crosses (EEE)
    NodeContacts c = contacts_of(s, plane_of, n);
    for (int p : c.planes) {
      for (int v : n.vertices) out.insert(ArcSupport{ArcType::Fv, v, {-1, -1, -1}, p});
      const SkeletonFace& f = s.faces()[static_cast<std::size_t>(p)];
      for (int e : c.edges) {
        const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
        if (sgn(dot(f.normal, s.point(edge.v0) - f.origin)) * sgn(dot(f.normal, s.point(edge.v1) - f.origin)) < 0)
          out.insert(ArcSupport{ArcType::FE, -1, {e, -1, -1}, p});
      }
    }
    if (c.planes.size() == 1) {
      for (int v : n.vertices)
        for (int e : n.edges) out.insert(ev(v, e));
      std::vector<int> in_plane;
      for (int e : c.edges)
        if (!contains(n.edges, e)) in_plane.push_back(e);
      for (std::size_t i = 0; i < n.edges.size(); ++i)
        for (std::size_t j = i + 1; j < n.edges.size(); ++j)
          for (int e : in_plane) out.insert(eee(e, n.edges[i], n.edges[j]));
    }
  }
  return {out.begin(), out.end()};
}

bool SkeletonArcs::incident(const SkeletonScene& s, const std::vector<int>& plane_of, const Node& node,
                            const ArcSupport& a) {
  return parameterisable(s, a) && satisfies(contacts_of(s, plane_of, node), a);
}

SkeletonArcs::ReachedPolygons SkeletonArcs::reached_by_end(const SkeletonScene& s, const std::vector<int>& plane_of,
                                                          const Node& node) {
  ReachedPolygons out;
  auto around = [&](int y, std::vector<int>& into) {
    if (y < 0) return;
    into.push_back(y);
    for (int v : s.faces()[static_cast<std::size_t>(y)].vertices)
      for (int f : s.vertices()[static_cast<std::size_t>(v)].faces) into.push_back(f);
  };
  around(node.lo.polygon, out.lo);
  around(node.hi.polygon, out.hi);
  for (int v : node.vertices)
    for (int f : s.vertices()[static_cast<std::size_t>(v)].faces) out.along.push_back(f);
  out.along.insert(out.along.end(), node.faces.begin(), node.faces.end());
  for (int e : contacts_of(s, plane_of, node).edges)
    for (int f : s.edges()[static_cast<std::size_t>(e)].faces) out.along.push_back(f);
  for (std::vector<int>* list : {&out.lo, &out.hi, &out.along}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  return out;
}

std::vector<int> SkeletonArcs::reached_polygons(const SkeletonScene& s, const std::vector<int>& plane_of,
                                                const Node& node) {
  ReachedPolygons r = reached_by_end(s, plane_of, node);
  std::vector<int> near = r.lo;
  near.insert(near.end(), r.hi.begin(), r.hi.end());
  near.insert(near.end(), r.along.begin(), r.along.end());
  std::sort(near.begin(), near.end());
  near.erase(std::unique(near.begin(), near.end()), near.end());
  return near;
}

struct LazyArcs::State {
  State(const SkeletonScene& scene, const SkeletonNodes& nodes, Predicates predicates)
      : builder(scene, nodes, SkeletonArcs::face_planes(scene), predicates), reaching(scene.faces().size() + 1),
        ready(scene.faces().size() + 1, false) {
    for (std::size_t i = 0; i < nodes.nodes().size(); ++i) {
      const Node& n = nodes.nodes()[i];
      for (int f : SkeletonArcs::reached_polygons(scene, builder.plane_of(), n))
        reaching[static_cast<std::size_t>(f) + 1].push_back(static_cast<int>(i));
      if (n.lo.polygon < 0 || n.hi.polygon < 0) reaching[0].push_back(static_cast<int>(i));
    }
  }

  /// Trace every support of the catalogues of the nodes reaching polygon x (-1: null) not traced
  /// yet, and file its arcs by pair. Afterwards every arc with x as an extremity is filed: an arc's
  /// extremity is reached by one of its end nodes, whose catalogue holds the arc's support.
  void make_ready(int x) {
    std::size_t k = static_cast<std::size_t>(x + 1);
    if (ready[k]) return;
    for (int i : reaching[k])
      for (const ArcSupport& a : SkeletonArcs::catalogue(builder.skeleton_scene(), builder.plane_of(), builder.node(i))) {
        if (!traced.insert(a).second) continue;
        std::size_t first = arcs.size();
        builder.support_arcs(a, arcs, counts);
        for (std::size_t id = first; id < arcs.size(); ++id) by_pair[arcs[id].extremities].push_back(static_cast<int>(id));
      }
    ready[k] = true;
  }

  Builder builder;
  std::mutex mutex; ///< held by every public call
  std::vector<std::vector<int>> reaching; ///< per polygon x at x + 1 (null at 0): the nodes reaching it
  std::vector<bool> ready;                ///< per polygon x at x + 1: every arc ending on it is filed
  std::set<ArcSupport> traced;
  std::vector<Arc> arcs;
  std::map<std::array<int, 2>, std::vector<int>> by_pair; ///< sorted extremities -> arcs
  ArcCounts counts;
};

LazyArcs::LazyArcs(const SkeletonScene& scene, const SkeletonNodes& nodes, Predicates predicates)
    : m(std::make_unique<State>(scene, nodes, predicates)) {}
LazyArcs::~LazyArcs() = default;
LazyArcs::LazyArcs(LazyArcs&&) noexcept = default;
LazyArcs& LazyArcs::operator=(LazyArcs&&) noexcept = default;

std::vector<Arc> LazyArcs::between(int p, int q) {
  std::lock_guard<std::mutex> lock(m->mutex);
  std::array<int, 2> want{std::min(p, q), std::max(p, q)};
  m->make_ready(want[0]);
  m->make_ready(want[1]);
  std::vector<Arc> out;
  auto it = m->by_pair.find(want);
  if (it != m->by_pair.end())
    for (int id : it->second) out.push_back(m->arcs[static_cast<std::size_t>(id)]);
  return out;
}

std::vector<Arc> LazyArcs::ending_on(int p) {
  std::lock_guard<std::mutex> lock(m->mutex);
  m->make_ready(p);
  std::vector<Arc> out;
  for (const auto& [pair, ids] : m->by_pair)
    if (pair[0] == p || pair[1] == p)
      for (int id : ids) out.push_back(m->arcs[static_cast<std::size_t>(id)]);
  return out;
}

void LazyArcs::prepare(const std::vector<int>& polygons, unsigned threads, const ProgressSink* progress) {
  std::lock_guard<std::mutex> lock(m->mutex);
  // What make_ready would trace for each polygon not ready, each support once
  std::set<ArcSupport> todo;
  std::vector<std::size_t> readied;
  for (int x : polygons) {
    std::size_t k = static_cast<std::size_t>(x + 1);
    if (k >= m->ready.size() || m->ready[k]) continue;
    readied.push_back(k);
    for (int i : m->reaching[k])
      for (const ArcSupport& a : SkeletonArcs::catalogue(m->builder.skeleton_scene(), m->builder.plane_of(), m->builder.node(i)))
        if (!m->traced.count(a)) todo.insert(a);
  }
  const std::vector<ArcSupport> list(todo.begin(), todo.end());
  std::vector<std::pair<std::vector<Arc>, ArcCounts>> found(list.size());
  PhaseProgress meter(progress, "arcs", list.size(), "supports");
  parallel_for(list.size(), std::max(1u, threads), [&](std::size_t i, unsigned) {
    m->builder.support_arcs(list[i], found[i].first, found[i].second);
    meter.advance();
  });
  std::size_t total = m->arcs.size();
  for (const auto& f : found) total += f.first.size();
  m->arcs.reserve(total); // a growing vector would copy the arcs (GMP's moves may throw)
  for (std::size_t i = 0; i < list.size(); ++i) {
    m->traced.insert(list[i]);
    m->counts.add(found[i].second);
    for (Arc& a : found[i].first) {
      m->by_pair[a.extremities].push_back(static_cast<int>(m->arcs.size()));
      m->arcs.push_back(std::move(a));
    }
  }
  for (std::size_t k : readied) m->ready[k] = true;
}

std::size_t LazyArcs::supports_traced() const { return m->traced.size(); }
std::size_t LazyArcs::arcs_traced() const { return m->arcs.size(); }
const ArcCounts& LazyArcs::counts() const { return m->counts; }

std::vector<Arc> SkeletonArcs::between(const SkeletonScene& scene, const SkeletonNodes& nodes, int p, int q) {
  return LazyArcs(scene, nodes).between(p, q);
}

SkeletonArcs SkeletonArcs::build(const SkeletonScene& scene, const SkeletonNodes& nodes, Predicates predicates,
                                 unsigned threads, const ProgressSink& progress) {
  auto t0 = std::chrono::steady_clock::now();
  SkeletonArcs out;
  out.m_plane_of = face_planes(scene);
  Builder(scene, nodes, out.m_plane_of, predicates).run(out.m_arcs, out.m_counts, {}, resolve_threads(threads),
                                                              &progress);
  out.m_node_arcs.resize(nodes.nodes().size());
  out.m_polygon_links.resize(scene.faces().size());
  out.m_vertex_links.resize(scene.vertices().size());
  for (std::size_t i = 0; i < out.m_arcs.size(); ++i) {
    const Arc& a = out.m_arcs[i];
    int id = static_cast<int>(i);
    out.m_node_arcs[static_cast<std::size_t>(a.nodes[0])].push_back(id);
    if (a.nodes[1] != a.nodes[0]) out.m_node_arcs[static_cast<std::size_t>(a.nodes[1])].push_back(id);
    auto [p, q] = a.extremities;
    if (q < 0)
      out.m_null_arcs.push_back(id);
    else {
      out.m_polygon_links[static_cast<std::size_t>(q)][p].push_back(id);
      if (p >= 0 && p != q) out.m_polygon_links[static_cast<std::size_t>(p)][q].push_back(id);
    }
    if (a.support.type == ArcType::EV || a.support.type == ArcType::Fv) {
      auto& links = out.m_vertex_links[static_cast<std::size_t>(a.support.vertex)];
      links[p].push_back(id);
      if (q != p) links[q].push_back(id);
    }
  }
  out.m_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::size_t SkeletonArcs::bytes() const {
  std::size_t b = sizeof(*this) + m_arcs.capacity() * sizeof(Arc);
  for (const Arc& a : m_arcs)
    b += (a.extra_vertices.capacity() + a.extra_edges.capacity() + a.extra_planes.capacity()) * sizeof(int) +
         a.tags.capacity();
  b += m_node_arcs.capacity() * sizeof(std::vector<int>) + m_null_arcs.capacity() * sizeof(int);
  for (const auto& v : m_node_arcs) b += v.capacity() * sizeof(int);
  // A tree node holds its key, the arc list and about four words of links and colour
  constexpr std::size_t tree_node = sizeof(std::pair<const int, std::vector<int>>) + 4 * sizeof(void*);
  for (const auto* links : {&m_polygon_links, &m_vertex_links}) {
    b += links->capacity() * sizeof(std::map<int, std::vector<int>>);
    for (const auto& tree : *links)
      for (const auto& [q, list] : tree) b += tree_node + list.capacity() * sizeof(int);
  }
  return b;
}

} // namespace penumbra
