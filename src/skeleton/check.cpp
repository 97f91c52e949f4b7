#include "penumbra/skeleton/check.hpp"

#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"

#include "penumbra/skeleton/internal/line_trace.hpp"
#include "penumbra/skeleton/internal/tangency.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace penumbra {

namespace {

std::string describe_arc(const PointView& view, std::size_t a) {
  const PointViewArc& arc = view.arcs[a];
  std::ostringstream os;
  os << "arc " << a << " of " << to_string(view.viewpoint) << " (plane normal "
     << to_string(Point_3{0, 0, 0} + arc.plane_normal) << ", from " << to_string(Point_3{0, 0, 0} + arc.from)
     << " to " << to_string(Point_3{0, 0, 0} + arc.to) << ")";
  return os.str();
}

} // namespace

std::vector<std::string> check_point_view(const PointViewer& viewer, const PointView& view) {
  std::vector<std::string> out;
  const SkeletonScene& s = viewer.skeleton_scene();
  const Point_3& P = view.viewpoint;
  auto in_front = [&](int q) {
    const SkeletonFace& f = s.faces()[static_cast<std::size_t>(q)];
    return sgn(dot(f.normal, P - f.origin)) * (f.reversed ? -1 : 1) > 0; // the polygon's own front
  };
  if (view.inconsistencies > 0)
    out.push_back(std::to_string(view.inconsistencies) + " traced lines of " + to_string(P) +
                  " met a vertex or an edge-on face (nodes the predicates missed)");
  std::vector<int> referenced(view.arcs.size(), 0);
  for (const auto& [q, list] : view.arcs_of)
    for (const auto& [a, side] : list) {
      if (a < 0 || static_cast<std::size_t>(a) >= view.arcs.size() || (side != 0 && side != 1)) {
        out.push_back("polygon " + std::to_string(q) + " lists a missing arc");
        continue;
      }
      ++referenced[static_cast<std::size_t>(a)];
      const PointViewArc& arc = view.arcs[static_cast<std::size_t>(a)];
      const std::vector<int>&mine = arc.extremities[static_cast<std::size_t>(side)],
      &other = arc.extremities[static_cast<std::size_t>(1 - side)];
      if (!std::binary_search(mine.begin(), mine.end(), q) || std::binary_search(other.begin(), other.end(), q))
        out.push_back("polygon " + std::to_string(q) + " lists " + describe_arc(view, static_cast<std::size_t>(a)) +
                      " on a side where it is not seen alone");
    }
  for (std::size_t a = 0; a < view.arcs.size(); ++a) {
    const PointViewArc& arc = view.arcs[a];
    if (referenced[a] == 0) out.push_back(describe_arc(view, a) + " bounds no polygon");
    if (sgn(dot(arc.plane_normal, arc.from)) != 0 || sgn(dot(arc.plane_normal, arc.to)) != 0)
      out.push_back(describe_arc(view, a) + " ends off its plane");
    if (sgn(dot(arc.plane_normal, cross(arc.from, arc.to))) <= 0)
      out.push_back(describe_arc(view, a) + " is not a counter-clockwise turn of less than half");
    for (int e : arc.edges) {
      if (e < 0) continue;
      const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
      if (sgn(dot(arc.plane_normal, s.point(edge.v0) - P)) != 0 || sgn(dot(arc.plane_normal, s.point(edge.v1) - P)) != 0)
        out.push_back(describe_arc(view, a) + " names edge " + std::to_string(e) + " off its plane");
    }
    // Symmetric storage: every polygon seen on one side only lists the arc
    for (int side = 0; side < 2; ++side)
      for (int q : arc.extremities[static_cast<std::size_t>(side)]) {
        const std::vector<int>& other = arc.extremities[static_cast<std::size_t>(1 - side)];
        if (std::binary_search(other.begin(), other.end(), q) || !in_front(q)) continue;
        auto it = view.arcs_of.find(q);
        bool listed = it != view.arcs_of.end() &&
                      std::find(it->second.begin(), it->second.end(), std::make_pair(static_cast<int>(a), side)) !=
                          it->second.end();
        if (!listed) out.push_back(describe_arc(view, a) + " is missing from polygon " + std::to_string(q) + "'s link");
      }
  }
  // No two arcs of one plane overlap: one's interior direction or an end strictly inside the other
  auto less = [](const Vector_3& a, const Vector_3& b) {
    if (int c = cmp(a.x, b.x); c != 0) return c < 0;
    if (int c = cmp(a.y, b.y); c != 0) return c < 0;
    return cmp(a.z, b.z) < 0;
  };
  std::map<Vector_3, std::vector<std::size_t>, decltype(less)> by_plane(less);
  for (std::size_t a = 0; a < view.arcs.size(); ++a) by_plane[view.arcs[a].plane_normal].push_back(a);
  auto strictly_inside = [](const PointViewArc& w, const Vector_3& d) {
    return sgn(dot(w.plane_normal, cross(w.from, d))) > 0 && sgn(dot(w.plane_normal, cross(d, w.to))) > 0;
  };
  for (const auto& [normal, arcs] : by_plane)
    for (std::size_t i = 0; i < arcs.size(); ++i)
      for (std::size_t j = i + 1; j < arcs.size(); ++j) {
        const PointViewArc &x = view.arcs[arcs[i]], &y = view.arcs[arcs[j]];
        if (strictly_inside(x, y.from + y.to) || strictly_inside(y, x.from + x.to) || strictly_inside(x, y.from) ||
            strictly_inside(x, y.to))
          out.push_back(describe_arc(view, arcs[i]) + " overlaps arc " + std::to_string(arcs[j]));
      }
  // Every polygon's arcs close into a well-formed region
  for (const auto& [q, list] : view.arcs_of) {
    try {
      VisibleRegion r = viewer.visible_region(view, q);
      std::ostringstream why;
      if (!r.is_valid(&why)) out.push_back("polygon " + std::to_string(q) + " from " + to_string(P) + ": " + why.str());
    } catch (const std::logic_error& e) {
      out.push_back(e.what());
    }
  }
  return out;
}

namespace {

/// One vertex's part of check_vertex_links.
struct VertexLink {
  bool viewed = false;
  std::size_t arcs = 0, links = 0;
  std::vector<std::string> violations;
};

VertexLink check_vertex_link(const PointViewer& viewer, std::size_t v) {
  const SkeletonScene& s = viewer.skeleton_scene();
  VertexLink one;
  if (s.vertices()[v].faces.empty()) return one;
  PointView view;
  try {
    view = viewer.view(s.point(static_cast<int>(v)));
  } catch (const std::logic_error& e) {
    one.violations.push_back("vertex " + std::to_string(v) + ": " + e.what());
    return one;
  }
  one.viewed = true;
  one.arcs = view.arcs.size();
  one.links = view.arcs_of.size();
  for (std::string& w : check_point_view(viewer, view)) one.violations.push_back("vertex " + std::to_string(v) + ": " + w);
  return one;
}

} // namespace

VertexLinkCheck check_vertex_links(const PointViewer& viewer, unsigned threads, const ProgressSink& progress) {
  // Each vertex's view and its findings, computed on threads, then summed in vertex order
  std::vector<VertexLink> per_vertex(viewer.skeleton_scene().vertices().size());
  PhaseProgress meter(&progress, "vertex links", per_vertex.size(), "vertices");
  parallel_for(per_vertex.size(), resolve_threads(threads), [&](std::size_t v, unsigned) {
    per_vertex[v] = check_vertex_link(viewer, v);
    meter.advance();
  });
  VertexLinkCheck out;
  for (VertexLink& one : per_vertex) {
    out.vertices += one.viewed;
    out.arcs += one.arcs;
    out.links += one.links;
    for (std::string& w : one.violations) out.violations.push_back(std::move(w));
  }
  return out;
}

std::vector<std::string> check_nodes(const SkeletonNodes& nodes) {
  std::ostringstream why;
  std::vector<std::string> out;
  if (nodes.is_valid(&why)) return out;
  std::istringstream lines(why.str());
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) out.push_back(line);
  if (out.empty()) out.push_back("the nodes are not valid");
  return out;
}

std::vector<std::string> check_nodes_exact(const SkeletonScene& s, const SkeletonNodes& nodes) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < nodes.nodes().size(); ++i) {
    const Node& n = nodes.nodes()[i];
    std::string what = "node " + std::to_string(i) + " (" + std::string(to_string(n.type)) + ")";
    const QuadraticPoint_3& p = n.point;
    const QuadraticVector_3& d = n.direction;
    QuadraticNumber dd = dot(d, d);
    std::vector<QuadraticNumber> ts;
    bool on = true;
    for (int v : n.vertices) {
      QuadraticVector_3 w = lift(s.point(v)) - p;
      if (!cross(w, d).is_zero()) {
        out.push_back(what + ": vertex " + std::to_string(v) + " is not on its line");
        on = false;
        continue;
      }
      ts.push_back(dot(w, d) / dd);
    }
    for (int e : n.edges) {
      const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
      QuadraticPoint_3 a = lift(s.point(edge.v0));
      QuadraticVector_3 u = lift(s.point(edge.v1) - s.point(edge.v0)), du = cross(d, u);
      if (du.is_zero() || sign_of(dot(a - p, du)) != Sign::zero) {
        out.push_back(what + ": edge " + std::to_string(e) + " does not meet its line at one point");
        on = false;
        continue;
      }
      ts.push_back(dot(cross(a - p, u), du) / dot(du, du));
    }
    if (!on) continue;
    // The span: the generators strictly inside the free segment (those at an end, where it lands
    // or meets a contact, are found again as its ends). Where none is, for a face-plane node, the
    // faces' extents on the line too, as the finder joined them (a vertex generator at an end of
    // the free segment alone would be traced into the face it lands on); else all generators
    auto inner = [&](const std::vector<QuadraticNumber>& all) {
      std::vector<QuadraticNumber> in;
      for (const QuadraticNumber& t : all)
        if ((!n.lo.t || compare(t, *n.lo.t) > 0) && (!n.hi.t || compare(t, *n.hi.t) < 0)) in.push_back(t);
      return in;
    };
    TraceLine<QuadraticNumber> line{p, d};
    std::vector<QuadraticNumber> inside = inner(ts);
    if (inside.empty() && !n.faces.empty()) {
      for (int f : n.faces)
        if (auto ext = in_plane_extent(s, f, line)) {
          ts.push_back(ext->first);
          ts.push_back(ext->second);
        }
      inside = inner(ts);
    }
    if (ts.empty()) {
      out.push_back(what + ": no generator to trace from");
      continue;
    }
    if (!inside.empty()) ts = inside;
    QuadraticNumber lo = ts[0], hi = ts[0];
    for (const QuadraticNumber& t : ts) {
      if (compare(t, lo) < 0) lo = t;
      if (compare(t, hi) > 0) hi = t;
    }
    if (n.vertices.empty() && n.edges.empty()) lo = hi = (lo + hi) / QuadraticNumber(2);
    TraceResult<QuadraticNumber> r = trace_line(s, line, lo, hi, {}, {}, false);
    if (r.blocked) {
      out.push_back(what + ": its line is blocked between its generators");
      continue;
    }
    if (r.vertices != n.vertices || r.edges != n.edges || r.plane_faces != n.faces)
      out.push_back(what + ": traced exactly, its line has other generators or face planes");
    else if (r.extremity_lo != n.lo.polygon || r.extremity_hi != n.hi.polygon)
      out.push_back(what + ": traced exactly, its line ends on polygons " + std::to_string(r.extremity_lo) + " and " +
                    std::to_string(r.extremity_hi) + ", not " + std::to_string(n.lo.polygon) + " and " +
                    std::to_string(n.hi.polygon));
  }
  return out;
}

namespace {

std::string describe(const std::vector<Arc>& arcs, std::size_t a) {
  return "arc " + std::to_string(a) + " " + to_string(arcs[a].support);
}

} // namespace

namespace {

/// The arc checker's state: the skeleton's parts, and where violations and gaps go.
struct ArcChecker {
  const SkeletonScene& s;
  const std::vector<Node>& ns;
  const SkeletonArcs& sk;
  const std::vector<Arc>& arcs;
  const std::vector<int>& plane_of;
  std::vector<std::string>& out;
  std::vector<std::string>& gaps;
  std::size_t stored_pairs = 0, stored_vertices = 0; ///< tree entries the arcs account for
  std::vector<std::optional<std::vector<int>>> reached; ///< per node, computed once when asked

  /// Each arc: end nodes on its support and listing it, no duplicate, filed in the trees of its
  /// extremities (and of its vertex), extremities reached from its end nodes.
  void each_arc() {
    auto node_ok = [&](int n) { return n >= 0 && static_cast<std::size_t>(n) < ns.size(); };
    std::map<std::tuple<ArcSupport, int, int>, std::size_t> seen;
    reached.assign(ns.size(), std::nullopt);
    for (std::size_t a = 0; a < arcs.size(); ++a) {
      const Arc& arc = arcs[a];
      bool ends_ok = node_ok(arc.nodes[0]) && node_ok(arc.nodes[1]);
      if (!ends_ok) {
        out.push_back(describe(arcs, a) + " names a missing end node");
        continue;
      }
      bool pencil = arc.support.type == ArcType::Fv || arc.support.type == ArcType::FE;
      if (arc.nodes[0] == arc.nodes[1] && !pencil) out.push_back(describe(arcs, a) + " begins and ends at one node");
      for (int n : arc.nodes) {
        if (!SkeletonArcs::incident(s, plane_of, ns[static_cast<std::size_t>(n)], arc.support))
          out.push_back(describe(arcs, a) + ": end node " + std::to_string(n) + " is not on its support");
        const std::vector<int>& adj = sk.arcs_of_node(n);
        if (std::count(adj.begin(), adj.end(), static_cast<int>(a)) != 1)
          out.push_back(describe(arcs, a) + " is not listed once at its end node " + std::to_string(n));
      }
      auto [it, fresh] = seen.emplace(std::make_tuple(arc.support, arc.nodes[0], arc.nodes[1]), a);
      if (!fresh) out.push_back(describe(arcs, a) + " duplicates arc " + std::to_string(it->second));
      // Storage
      auto [p, q] = arc.extremities;
      auto listed = [&](const std::map<int, std::vector<int>>& tree, int key) {
        auto f = tree.find(key);
        return f != tree.end() && std::count(f->second.begin(), f->second.end(), static_cast<int>(a)) == 1;
      };
      if (p > q) out.push_back(describe(arcs, a) + ": extremities not sorted");
      if (q < 0) {
        if (std::count(sk.null_arcs().begin(), sk.null_arcs().end(), static_cast<int>(a)) != 1)
          out.push_back(describe(arcs, a) + " (null both ways) is not among the null arcs");
      } else {
        ++stored_pairs;
        if (!listed(sk.polygon_links(q), p))
          out.push_back(describe(arcs, a) + " is missing from polygon " + std::to_string(q) + "'s tree");
        if (p >= 0 && p != q) {
          ++stored_pairs;
          if (!listed(sk.polygon_links(p), q))
            out.push_back(describe(arcs, a) + " is missing from polygon " + std::to_string(p) + "'s tree");
        }
      }
      if (arc.support.type == ArcType::EV || arc.support.type == ArcType::Fv) {
        const auto& tree = sk.vertex_links(arc.support.vertex);
        stored_vertices += p == q ? 1 : 2;
        if (!listed(tree, p) || !listed(tree, q))
          out.push_back(describe(arcs, a) + " is missing from vertex " + std::to_string(arc.support.vertex) + "'s tree");
      }
      // Extremities reached from the end nodes
      for (int x : arc.extremities) {
        if (x < 0) continue;
        bool explained = false;
        for (int n : arc.nodes) {
          std::optional<std::vector<int>>& near = reached[static_cast<std::size_t>(n)];
          if (!near) near = SkeletonArcs::reached_polygons(s, plane_of, ns[static_cast<std::size_t>(n)]);
          explained = explained || std::binary_search(near->begin(), near->end(), x);
        }
        if (!explained)
          gaps.push_back(describe(arcs, a) + ": extremity polygon " + std::to_string(x) + " is reached by neither end node");
      }
    }
  }

  /// Nothing stored that is not an arc's, and every node's arcs end there.
  void no_strays() {
    std::size_t in_pairs = 0, in_vertices = 0;
    for (std::size_t p = 0; p < s.faces().size(); ++p)
      for (const auto& [q, list] : sk.polygon_links(static_cast<int>(p))) in_pairs += list.size();
    for (std::size_t v = 0; v < s.vertices().size(); ++v)
      for (const auto& [q, list] : sk.vertex_links(static_cast<int>(v))) in_vertices += list.size();
    if (in_pairs != stored_pairs) out.push_back("the polygon trees hold entries that are no arc's");
    if (in_vertices != stored_vertices) out.push_back("the vertex trees hold entries that are no arc's");
    for (std::size_t n = 0; n < ns.size(); ++n)
      for (int a : sk.arcs_of_node(static_cast<int>(n)))
        if (a < 0 || static_cast<std::size_t>(a) >= arcs.size() ||
            (arcs[static_cast<std::size_t>(a)].nodes[0] != static_cast<int>(n) &&
             arcs[static_cast<std::size_t>(a)].nodes[1] != static_cast<int>(n)))
          out.push_back("node " + std::to_string(n) + " lists arc " + std::to_string(a) + ", which does not end there");

  }

  /// The catalogue of untagged VV, VEE and E4 nodes: how many arcs each support at them must have.
  void catalogue() {
    auto arcs_on = [&](std::size_t n, const ArcSupport& support) {
      std::size_t k = 0;
      for (int a : sk.arcs_of_node(static_cast<int>(n)))
        if (arcs[static_cast<std::size_t>(a)].support == support) ++k;
      return k;
    };
    auto expect = [&](std::size_t n, const ArcSupport& support, std::size_t lo, std::size_t hi) {
      if (!SkeletonArcs::incident(s, plane_of, ns[n], support)) return; // not parameterisable: no rule
      std::size_t k = arcs_on(n, support);
      if (k < lo || k > hi)
        gaps.push_back("node " + std::to_string(n) + " (" + std::string(to_string(ns[n].type)) + ") has " +
                      std::to_string(k) + " arcs on " + to_string(support) + ", its catalogue requires " +
                      (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)));
    };
    auto sorted3 = [](int a, int b, int c) {
      std::array<int, 3> e{a, b, c};
      std::sort(e.begin(), e.end());
      return ArcSupport{ArcType::EEE, -1, e, -1};
    };
    // Sliding a generator at an end of the span along an edge e at it, lines towards the span
    // (direction `to_span`) meet e: a silhouette e keeps them going (one arc); a crossing e ends
    // their free segment there when the span side is in front of both its faces (one arc, e at the
    // extremity); otherwise they run into the object (none). A generator inside the span slides
    // only along silhouettes.
    // (A vertex where several sheets meet, or an edge of more than two faces, has no rule: lines
    // sliding from it pass between the sheets or into them, as the local order of sheets says.)
    auto manifold = [&](int v) {
      const SkeletonVertex& sv = s.vertices()[static_cast<std::size_t>(v)];
      if (sv.fans.size() != 1) return false;
      for (int e : sv.edges)
        if (s.edges()[static_cast<std::size_t>(e)].faces.size() > 2) return false;
      return true;
    };
    // At an object's corner or on a flat sheet the sliding line meets only e's faces near v; at a
    // room's corner seen from outside (a convex cone K of free space, the faces facing into it), a
    // line landing on e near v from in front of both e's faces runs into K and out through its other
    // faces at once: none. Saddles have no rule.
    auto expected = [&](int v, int e, const Vector_3& to_span, bool span_end) -> std::optional<std::size_t> {
      Tangency k = edge_tangency(s, e, to_span);
      if (k == Tangency::tangent) return 1;
      if (k != Tangency::crossing || !span_end || !lands_from(s, e, false, to_span)) return 0;
      const VertexFan& fan = s.vertices()[static_cast<std::size_t>(v)].fans.front();
      auto all = [&](int side) {
        return std::all_of(fan.inner_side.begin(), fan.inner_side.end(), [side](int x) { return x == side; });
      };
      if (fan.flat || (fan.convex && all(-1))) return 1;
      if (fan.convex && all(1)) return 0;
      return std::nullopt;
    };
    auto ends_at = [&](int e, int v) {
      const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
      return edge.v0 == v || edge.v1 == v;
    };
    for (std::size_t n = 0; n < ns.size(); ++n) {
      const Node& node = ns[n];
      if (!node.tags.empty() || !node.faces.empty() || node.lo.at_generator || node.hi.at_generator) continue;
      if (node.type == NodeType::VV && node.vertices.size() == 2 && node.edges.empty()) {
        for (int k = 0; k < 2; ++k) {
          int v1 = node.vertices[static_cast<std::size_t>(k)], v2 = node.vertices[static_cast<std::size_t>(1 - k)];
          if (!manifold(v1)) continue;
          Vector_3 d = s.point(v2) - s.point(v1);
          for (int e : s.vertices()[static_cast<std::size_t>(v1)].edges) {
            if (ends_at(e, v2)) continue;
            ArcSupport support{ArcType::EV, v2, {e, -1, -1}, -1};
            if (cross(d, s.point(s.edges()[static_cast<std::size_t>(e)].v0) - s.point(s.edges()[static_cast<std::size_t>(e)].v1)).is_zero())
              continue;
            if (std::optional<std::size_t> want = expected(v1, e, d, true)) expect(n, support, *want, *want);
          }
        }
      } else if (node.type == NodeType::VEE && node.vertices.size() == 1 && node.edges.size() == 2) {
        int v = node.vertices[0], e1 = node.edges[0], e2 = node.edges[1];
        expect(n, ArcSupport{ArcType::EV, v, {e1, -1, -1}, -1}, 1, 2);
        expect(n, ArcSupport{ArcType::EV, v, {e2, -1, -1}, -1}, 1, 2);
        Vector_3 d{node.direction.x.rational_part(), node.direction.y.rational_part(), node.direction.z.rational_part()};
        // v at an end of the span: the other generators all on one side of it
        int side1 = static_cast<int>(sign_of(node.edge_t[0] - node.vertex_t[0]));
        int side2 = static_cast<int>(sign_of(node.edge_t[1] - node.vertex_t[0]));
        bool span_end = side1 == side2;
        Vector_3 to_span = side1 > 0 ? d : Rational(-1) * d;
        for (int e : s.vertices()[static_cast<std::size_t>(v)].edges) {
          if (!manifold(v)) break;
          if (std::optional<std::size_t> want = expected(v, e, to_span, span_end)) expect(n, sorted3(e, e1, e2), *want, *want);
        }
      } else if (node.type == NodeType::E4 && node.edges.size() == 4) {
        const std::vector<int>& e = node.edges;
        expect(n, sorted3(e[1], e[2], e[3]), 1, 2);
        expect(n, sorted3(e[0], e[2], e[3]), 1, 2);
        expect(n, sorted3(e[0], e[1], e[3]), 1, 2);
        expect(n, sorted3(e[0], e[1], e[2]), 1, 2);
      }
    }
  }
};

} // namespace

std::vector<std::string> check_arcs(const SkeletonScene& s, const SkeletonNodes& nodes, const SkeletonArcs& sk,
                                    std::vector<std::string>* gaps_out) {
  std::vector<std::string> out;
  ArcChecker checker{s, nodes.nodes(), sk, sk.arcs(), sk.plane_of(), out, gaps_out ? *gaps_out : out, 0, 0, {}};
  checker.each_arc();
  checker.no_strays();
  checker.catalogue();
  return out;
}

} // namespace penumbra
