#include "penumbra/skeleton/check.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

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
    return sgn(dot(f.normal, P - f.origin)) > 0;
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

VertexLinkCheck check_vertex_links(const PointViewer& viewer) {
  VertexLinkCheck out;
  const SkeletonScene& s = viewer.skeleton_scene();
  for (std::size_t v = 0; v < s.vertices().size(); ++v) {
    if (s.vertices()[v].faces.empty()) continue;
    PointView view;
    try {
      view = viewer.view(s.point(static_cast<int>(v)));
    } catch (const std::logic_error& e) {
      out.violations.push_back("vertex " + std::to_string(v) + ": " + e.what());
      continue;
    }
    ++out.vertices;
    out.arcs += view.arcs.size();
    out.links += view.arcs_of.size();
    for (std::string& w : check_point_view(viewer, view)) out.violations.push_back("vertex " + std::to_string(v) + ": " + w);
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

} // namespace penumbra
