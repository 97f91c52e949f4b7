#include "penumbra/radiosity/internal/event_oracle.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/scene/scene.hpp"
#include "penumbra/skeleton/skeleton.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace penumbra::internal {

namespace {

Vec3 to_vec(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

/// The distance from x to the segment ab (a point when a == b).
double distance_to_segment(const Vec3& x, const std::array<Vec3, 2>& s) {
  Vec3 d{s[1][0] - s[0][0], s[1][1] - s[0][1], s[1][2] - s[0][2]};
  double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double t = 0;
  if (len2 > 0)
    t = std::clamp(((x[0] - s[0][0]) * d[0] + (x[1] - s[0][1]) * d[1] + (x[2] - s[0][2]) * d[2]) / len2, 0.0, 1.0);
  return distance(x, {s[0][0] + t * d[0], s[0][1] + t * d[1], s[0][2] + t * d[2]});
}

/// 2 × the signed area of (a, b, c), exact.
Rational area_2x(const Point_2& a, const Point_2& b, const Point_2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// The part of segment ab in the closed triangle, as parameters t0 <= t1 along it; nullopt if none.
std::optional<std::pair<Rational, Rational>> clip_to_triangle(const Point_2& a, const Point_2& b,
                                                              const std::array<Point_2, 3>& tri) {
  const bool ccw = sgn(area_2x(tri[0], tri[1], tri[2])) > 0;
  Rational t0 = 0, t1 = 1;
  for (std::size_t k = 0; k < 3; ++k) {
    const Point_2& c = tri[k];
    const Point_2& d = tri[(k + 1) % 3];
    // f(t) = f0 + t (f1 - f0) >= 0 inside the edge's closed half-plane
    Rational f0 = area_2x(c, d, a), f1 = area_2x(c, d, b);
    if (!ccw) f0 = -f0, f1 = -f1;
    const Rational slope = f1 - f0;
    if (sgn(slope) == 0) {
      if (sgn(f0) < 0) return std::nullopt;
      continue;
    }
    const Rational t = -f0 / slope; // where the edge's line is crossed
    if (sgn(slope) > 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

Point_2 at(const Point_2& a, const Point_2& b, const Rational& t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
}

bool strictly_inside(const Point_2& p, const std::array<Point_2, 3>& tri) {
  const int turn = sgn(area_2x(tri[0], tri[1], tri[2]));
  for (std::size_t k = 0; k < 3; ++k)
    if (sgn(area_2x(tri[k], tri[(k + 1) % 3], p)) != turn) return false;
  return true;
}

/// Each segment of the path's pieces inside the closed triangle that reach its open interior.
template <class F>
void for_each_piece_inside(const OracleEvent& e, const std::array<Point_2, 3>& tri, F&& f) {
  for (std::size_t k = 0; k + 1 < e.path.size(); ++k) {
    const Point_2 &a = e.path[k], &b = e.path[k + 1];
    if (a == b) continue; // a point: no piece
    std::optional<std::pair<Rational, Rational>> t = clip_to_triangle(a, b, tri);
    if (!t || t->first == t->second) continue;
    const Point_2 p = at(a, b, t->first), q = at(a, b, t->second);
    // A piece of a segment in the closed triangle misses its interior only along one edge: then
    // its midpoint is on that edge too
    const Point_2 mid{(p.x + q.x) / 2, (p.y + q.y) / 2};
    if (!strictly_inside(mid, tri)) continue;
    if (f(std::array<Point_2, 2>{p, q})) return;
  }
}

} // namespace

EventOracle::EventOracle(const Scene& scene, Skeleton& skeleton, const ExactViewer& viewer,
                         std::vector<std::pair<int, bool>> frames)
    : m_scene(scene), m_skeleton(skeleton), m_viewer(viewer), m_frames(std::move(frames)), m_arcs(skeleton.event_arcs()) {
  m_finders.push_back(std::make_unique<EventFinder>(skeleton.events(viewer, m_arcs)));
  for (const Polygon& p : scene.polygons) {
    std::vector<Vec3> pts;
    for (const Point_3& q : scene.points_of(p)) pts.push_back(to_vec(q));
    m_diameters.push_back(diameter(pts));
  }
}

EventOracle::~EventOracle() = default;

const std::vector<OracleEvent>& EventOracle::events(int source, int receiver) {
  if (auto failed = m_failed.find({source, receiver}); failed != m_failed.end()) throw std::runtime_error(failed->second);
  auto it = m_cache.find({source, receiver});
  if (it == m_cache.end()) it = m_cache.emplace(std::pair{source, receiver}, find(*m_finders.front(), source, receiver)).first;
  return it->second;
}

void EventOracle::prefetch(std::vector<std::pair<int, int>> pairs, unsigned threads, const ProgressSink* progress) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::erase_if(pairs, [&](const std::pair<int, int>& p) { return m_cache.count(p) > 0 || m_failed.count(p) > 0; });
  if (pairs.empty()) return;
  // A receiver's pairs on one thread, in a row: its finder reads the arcs landing on the receiver
  // (and traces what they need) once for all its sources
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  std::vector<std::size_t> group{0}; // where each receiver's pairs begin
  for (std::size_t i = 1; i < pairs.size(); ++i)
    if (pairs[i].second != pairs[i - 1].second) group.push_back(i);
  group.push_back(pairs.size());
  const std::size_t groups = group.size() - 1;
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(groups)));
  while (m_finders.size() < threads) m_finders.push_back(std::make_unique<EventFinder>(m_skeleton.events(m_viewer, m_arcs)));
  // The arcs the finders will read, traced once on all threads (the finders then only read them)
  std::vector<int> read;
  for (std::size_t g = 0; g < groups; ++g)
    for (int p : m_finders.front()->polygons_read(pairs[group[g]].second)) read.push_back(p);
  std::sort(read.begin(), read.end());
  read.erase(std::unique(read.begin(), read.end()), read.end());
  m_arcs->prepare(read, threads, progress);
  std::vector<std::vector<OracleEvent>> found(pairs.size());
  std::vector<std::optional<std::string>> error(pairs.size());
  PhaseProgress meter(progress, "vdhr events", pairs.size(), "polygon pairs");
  // The receivers with most pairs first, so that the threads finish together
  std::vector<std::size_t> order(groups);
  for (std::size_t g = 0; g < groups; ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return group[a + 1] - group[a] > group[b + 1] - group[b];
  });
  parallel_for(groups, threads, [&](std::size_t k, unsigned worker) {
    const std::size_t g = order[k];
    for (std::size_t i = group[g]; i < group[g + 1]; ++i) {
      try {
        found[i] = find(*m_finders[worker], pairs[i].first, pairs[i].second);
      } catch (const std::exception& e) {
        error[i] = e.what();
      }
      meter.advance();
    }
  });
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (error[i]) m_failed.emplace(pairs[i], *error[i]);
    else m_cache.emplace(pairs[i], std::move(found[i]));
  }
}

std::vector<OracleEvent> EventOracle::find(EventFinder& finder, int source, int receiver) const {
  // The ranking needs the curves and their generators, not the kinds (an exact view a piece)
  std::vector<OracleEvent> out;
  ReceiverEvents found = finder.between(source, receiver, 1e-6 * polygon_diameter(m_scene, receiver), false);
  out.reserve(found.events.size()); // Rational's moves may throw: growth would copy
  for (const ReceiverEvent& e : found.events) {
    OracleEvent o = convert(e, receiver);
    if (o.blocker_polygons.empty() || o.path.size() < 2) continue;
    o.source = source;
    out.push_back(std::move(o));
  }
  // The finder's order and a path's direction depend on what its caches hold from earlier pairs:
  // each path from its smaller end, the events sorted by generators, path and blockers, so that a
  // pair's events (and the ranking's ties) are the same whichever finder found them
  for (OracleEvent& o : out)
    if (compare_xy(o.path.front(), o.path.back()) > 0) {
      std::reverse(o.path.begin(), o.path.end());
      std::swap(o.ends[0], o.ends[1]);
    }
  auto path_less = [](const std::vector<Point_2>& a, const std::vector<Point_2>& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(),
                                        [](const Point_2& p, const Point_2& q) { return compare_xy(p, q) < 0; });
  };
  std::sort(out.begin(), out.end(), [&](const OracleEvent& a, const OracleEvent& b) {
    if (a.provenance.generators != b.provenance.generators) return a.provenance.generators < b.provenance.generators;
    if (path_less(a.path, b.path)) return true;
    if (path_less(b.path, a.path)) return false;
    return a.blocker_polygons < b.blocker_polygons;
  });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = i;
  return out;
}

OracleEvent EventOracle::convert(const ReceiverEvent& e, int receiver) const {
  OracleEvent o;
  if (e.crossing_polygon >= 0) return o; // a polygon passing through the receiver: a contact
  const SkeletonScene& sk = m_skeleton.skeleton_scene();
  const auto [axis, flip] = m_frames[static_cast<std::size_t>(receiver)];
  std::vector<Point_3> curve = e.polyline;
  if (curve.size() < 2) curve = {e.ends[0].rational, e.ends[1].rational};
  for (const Point_3& q : curve) {
    Point_2 p = project(q, axis, flip);
    if (o.path.empty() || !(o.path.back() == p)) o.path.push_back(std::move(p));
  }
  o.ends = {to_vec(curve.front()), to_vec(curve.back())};
  o.coincident = !e.coincident.empty() ||
                 std::find(e.tags.begin(), e.tags.end(), Degeneracy::coincident_discontinuities) != e.tags.end();
  o.provenance.kind = ProvenanceKind::event;
  for (const EventGenerator& g : e.generators) {
    const auto index = static_cast<std::uint32_t>(g.index);
    switch (g.kind) {
    case EventGenerator::Kind::vertex: {
      o.provenance.generators.push_back(encode_generator(GeneratorCode::vertex, index));
      if (g.role != GeneratorRole::blocker) break;
      const Vec3 p = to_vec(sk.point(g.index));
      o.blocker_parts.push_back({p, p});
      const std::vector<int>& faces = sk.vertices()[index].faces;
      o.blocker_polygons.insert(o.blocker_polygons.end(), faces.begin(), faces.end());
      break;
    }
    case EventGenerator::Kind::edge: {
      o.provenance.generators.push_back(encode_generator(GeneratorCode::edge, index));
      if (g.role != GeneratorRole::blocker) break;
      const SkeletonEdge& edge = sk.edges()[index];
      o.blocker_parts.push_back({to_vec(sk.point(edge.v0)), to_vec(sk.point(edge.v1))});
      o.blocker_polygons.insert(o.blocker_polygons.end(), edge.faces.begin(), edge.faces.end());
      break;
    }
    case EventGenerator::Kind::plane: {
      o.provenance.generators.push_back(encode_generator(GeneratorCode::plane, index));
      if (g.role != GeneratorRole::blocker) break;
      o.blocker_polygons.push_back(g.index);
      // The line lies in the blocker's plane: measured to the polygon's outline
      std::vector<Point_3> pts = m_scene.points_of(m_scene.polygons[index]);
      for (std::size_t k = 0; k < pts.size(); ++k)
        o.blocker_parts.push_back({to_vec(pts[k]), to_vec(pts[(k + 1) % pts.size()])});
      break;
    }
    }
  }
  std::sort(o.blocker_polygons.begin(), o.blocker_polygons.end());
  o.blocker_polygons.erase(std::unique(o.blocker_polygons.begin(), o.blocker_polygons.end()), o.blocker_polygons.end());
  for (int b : o.blocker_polygons)
    o.blocker_diameter = std::max(o.blocker_diameter, m_diameters[static_cast<std::size_t>(b)]);
  return o;
}

bool meets_interior(const OracleEvent& e, const std::array<Point_2, 3>& triangle) {
  bool found = false;
  for_each_piece_inside(e, triangle, [&](const std::array<Point_2, 2>&) { return found = true; });
  return found;
}

std::vector<std::array<Point_2, 2>> pieces_inside(const OracleEvent& e, const std::array<Point_2, 3>& triangle) {
  std::vector<std::array<Point_2, 2>> out;
  for_each_piece_inside(e, triangle, [&](const std::array<Point_2, 2>& piece) {
    out.push_back(piece);
    return false;
  });
  return out;
}

double shadow_factor(const OracleEvent& e, std::span<const Vec3> source, double source_area, double receiver_diameter) {
  if (source.empty() || !(source_area > 0)) return 0;
  Vec3 centre{0, 0, 0};
  for (const Vec3& q : source)
    for (std::size_t i = 0; i < 3; ++i) centre[i] += q[i] / static_cast<double>(source.size());
  const double d_source = diameter(source);
  double best = 0;
  for (const Vec3& x : e.ends) {
    double l1 = std::numeric_limits<double>::infinity();
    for (const std::array<Vec3, 2>& part : e.blocker_parts) l1 = std::min(l1, distance_to_segment(x, part));
    const double l2 = distance(x, centre);
    if (!(l2 > 0) || !std::isfinite(l1)) continue;
    // A blocker touching the receiver at x hides the source and casts a sharp shadow there
    const double occlusion = l1 > 0 ? std::min(1.0, std::pow(e.blocker_diameter * l2 / l1, 2) / source_area) : 1.0;
    const double penumbra = d_source * l1 / l2;
    const double sharpness = penumbra < receiver_diameter ? 1.0 : receiver_diameter / penumbra;
    best = std::max(best, occlusion * sharpness);
  }
  return best;
}

double diameter(std::span<const Vec3> points) {
  double d = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) d = std::max(d, distance(points[i], points[j]));
  return d;
}

} // namespace penumbra::internal
