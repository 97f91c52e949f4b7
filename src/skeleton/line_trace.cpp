#include "penumbra/skeleton/internal/line_trace.hpp"

#include "penumbra/skeleton/internal/face_location.hpp"
#include "penumbra/skeleton/internal/tangency.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <type_traits>

namespace penumbra {

namespace {

using internal::Exact3;
using internal::compare_n;
using internal::locate_in_face;
using internal::Location;
using internal::sign_int;
using internal::FaceFilter;
using internal::FilteredFace;
using internal::filter_face;

template <class N>
struct Event {
  N t;
  int polygon; ///< for blocks: the polygon hit
  enum class Kind { face, vertex, edge } kind = Kind::face;
  int element = -1; ///< the face crossed inside, or the vertex or edge crossed
};

/// Whether the ray from a block in direction `dir` runs in free space: in front of the face crossed
/// inside, or landing at a vertex or an edge (tangency.hpp). Then the free segment may end at that
/// block with the ray's side free (a generator at the extremity); otherwise the ray runs into the
/// object (or under a one-sided polygon).
template <class N, class V>
bool leaves_to_front(const SkeletonScene& s, const Event<N>& b, const V& dir) {
  switch (b.kind) {
  case Event<N>::Kind::face:
    return sign_int(dot(internal::face_normal<N>(s, b.element), dir)) > 0;
  case Event<N>::Kind::vertex:
    return lands_from(s, b.element, true, dir);
  case Event<N>::Kind::edge:
    return lands_from(s, b.element, false, dir);
  }
  return false;
}

/// A line in face f's plane: its vertices on the line and the sides it crosses at an interior
/// point, with their parameters; the hull of the parameters.
template <class N>
std::optional<std::pair<N, N>> collect_in_plane(const SkeletonScene& s, int f, const TraceLine<N>& line,
                                                std::map<int, N>& vertices, std::map<int, N>& sides) {
  using L = Exact3<N>;
  const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
  decltype(auto) nrm = internal::face_normal<N>(s, f);
  N dd_len = dot(line.d, line.d);
  auto param_of = [&](const typename L::Point& x) { return N(dot(x - line.p, line.d) / dd_len); };
  std::size_t n = face.vertices.size();
  std::vector<N> ts;
  std::vector<int> side(n);
  for (std::size_t i = 0; i < n; ++i) {
    typename L::Point q = internal::scene_point<N>(s, face.vertices[i]);
    side[i] = sign_int(dot(cross(line.d, q - line.p), nrm));
    if (side[i] == 0) {
      N t = param_of(q);
      vertices.emplace(face.vertices[i], t);
      ts.push_back(t);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    int a = side[i], b = side[(i + 1) % n];
    if (a * b >= 0) continue;
    typename L::Point qa = internal::scene_point<N>(s, face.vertices[i]),
                      qb = internal::scene_point<N>(s, face.vertices[(i + 1) % n]);
    N sa = dot(cross(line.d, qa - line.p), nrm), sb = dot(cross(line.d, qb - line.p), nrm);
    typename L::Point x = qa + N(sa / N(sa - sb)) * (qb - qa);
    N t = param_of(x);
    sides.emplace(face.edges[i], t);
    ts.push_back(t);
  }
  if (ts.empty()) return std::nullopt;
  N lo = ts[0], hi = ts[0];
  for (const N& t : ts) {
    if (compare_n(t, lo) < 0) lo = t;
    if (compare_n(t, hi) > 0) hi = t;
  }
  return std::make_pair(lo, hi);
}

/// The candidate faces whose exact test can change the trace's result, or nullopt when a face
/// certainly blocks the span. Faces certainly missed are dropped, and so are faces certainly
/// crossed beyond another certainly crossed face on the same side of the span (they cannot be the
/// free segment's end). `exact` counts the faces left to the exact test.
template <class N>
std::optional<std::vector<int>> filter_faces(const SkeletonScene& s, const TraceLine<N>& line, const N& span_lo,
                                             const N& span_hi, const std::vector<int>& faces) {
  IntervalVector_3 p = to_interval(line.p), d = to_interval(line.d);
  Interval lo = to_interval(span_lo), hi = to_interval(span_hi);
  std::vector<int> kept;
  std::vector<std::pair<int, Interval>> below, above;
  for (int f : faces) {
    FilteredFace r = filter_face(s, f, p, d, lo, hi);
    switch (r.kind) {
    case FaceFilter::miss:
      break;
    case FaceFilter::blocks:
      return std::nullopt;
    case FaceFilter::below:
      below.emplace_back(f, r.t);
      break;
    case FaceFilter::above:
      above.emplace_back(f, r.t);
      break;
    case FaceFilter::unsure:
      kept.push_back(f);
      break;
    }
  }
  double nearest_below = -std::numeric_limits<double>::infinity(), nearest_above = std::numeric_limits<double>::infinity();
  for (const auto& [f, t] : below) nearest_below = std::max(nearest_below, t.lo);
  for (const auto& [f, t] : above) nearest_above = std::min(nearest_above, t.hi);
  for (const auto& [f, t] : below)
    if (t.hi >= nearest_below) kept.push_back(f);
  for (const auto& [f, t] : above)
    if (t.lo <= nearest_above) kept.push_back(f);
  std::sort(kept.begin(), kept.end());
  return kept;
}

} // namespace

FilteredFace internal::filter_face(const SkeletonScene& s, int f, const IntervalVector_3& p, const IntervalVector_3& d,
                         const Interval& span_lo, const Interval& span_hi) {
  const IntervalVector_3& nrm = s.normal_iv(f);
  int c1 = certain_sign(dot(nrm, d));
  if (c1 == uncertain) return {};
  Interval s0 = dot(nrm, p - s.origin_iv(f));
  if (c1 == 0) {
    int c0 = certain_sign(s0);
    return c0 == 1 || c0 == -1 ? FilteredFace{FaceFilter::miss, {}} : FilteredFace{};
  }
  Interval t = -s0 / dot(nrm, d);
  IntervalVector_3 x = p + t * d;
  const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
  int u = (face.axis + 1) % 3, w = (face.axis + 2) % 3;
  const Interval &xu = coord(x, u), &xw = coord(x, w);
  std::size_t n = face.vertices.size();
  int winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const IntervalVector_3 &a = s.point_iv(face.vertices[i]), &b = s.point_iv(face.vertices[(i + 1) % n]);
    const Interval &au = coord(a, u), &aw = coord(a, w), &bu = coord(b, u), &bw = coord(b, w);
    int o = certain_sign((bu - au) * (xw - aw) - (bw - aw) * (xu - au));
    int ya = certain_sign(aw - xw), yb = certain_sign(bw - xw);
    if (o == 0 || o == uncertain || ya == uncertain || yb == uncertain) return {FaceFilter::unsure, t, true};
    if (ya <= 0) {
      if (yb > 0 && o > 0) ++winding;
    } else if (yb <= 0 && o < 0) {
      --winding;
    }
  }
  if (winding == 0) return {FaceFilter::miss, {}};
  if (t.lo > span_lo.hi && t.hi < span_hi.lo) return {FaceFilter::blocks, t, true};
  if (t.hi < span_lo.lo) return {FaceFilter::below, t, true};
  if (t.lo > span_hi.hi) return {FaceFilter::above, t, true};
  return {FaceFilter::unsure, t, true};
}

template <class N>
TraceResult<N> trace_line(const SkeletonScene& s, const TraceLine<N>& line, const N& span_lo, const N& span_hi,
                          const std::array<double, 3>& ref0, const std::array<double, 3>& ref1, bool use_bvh) {
  using L = Exact3<N>;
  using V = typename L::Vector;
  TraceResult<N> out;

  // Candidate faces
  std::vector<int> faces;
  std::array<double, 3> dd{ref1[0] - ref0[0], ref1[1] - ref0[1], ref1[2] - ref0[2]};
  double len2 = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2];
  if (use_bvh && len2 > 1e-6 * s.extent() * s.extent()) {
    faces = s.faces_near_line(ref0, dd);
  } else {
    faces.resize(s.faces().size());
    for (std::size_t i = 0; i < faces.size(); ++i) faces[i] = static_cast<int>(i);
  }

  // The interval filter first (not in the inexact mode, nor in the all-faces reference)
  out.filtered_faces = static_cast<std::uint32_t>(faces.size());
  if constexpr (!std::is_same_v<N, double>) {
    if (use_bvh) {
      std::optional<std::vector<int>> kept = filter_faces(s, line, span_lo, span_hi, faces);
      if (!kept) {
        out.blocked = true;
        return out;
      }
      faces = std::move(*kept);
    }
  }
  out.exact_faces = static_cast<std::uint32_t>(faces.size());

  std::vector<Event<N>> blocks;
  std::map<int, N> vertex_contacts, edge_contacts; // element -> parameter
  std::map<int, std::pair<N, N>> plane_hull;       // in-plane face -> [min t, max t] of its contact points
  std::map<int, N> in_plane_edges;

  for (int f : faces) {
    const SkeletonFace& face = s.faces()[static_cast<std::size_t>(f)];
    decltype(auto) nrm = internal::face_normal<N>(s, f);
    N s0 = dot(nrm, line.p - internal::face_origin<N>(s, f)), s1 = dot(nrm, line.d);
    if (sign_int(s1) != 0) {
      // The line crosses the plane at one point: locate it in the face
      N t = N(-s0 / s1);
      typename L::Point x = line.p + t * line.d;
      Location loc = locate_in_face(s, face, x);
      switch (loc.kind) {
      case Location::Kind::outside:
        break;
      case Location::Kind::inside:
        blocks.push_back({t, f, Event<N>::Kind::face, f});
        break;
      case Location::Kind::on_vertex:
        vertex_contacts.emplace(face.vertices[static_cast<std::size_t>(loc.index)], t);
        break;
      case Location::Kind::on_edge:
        edge_contacts.emplace(face.edges[static_cast<std::size_t>(loc.index)], t);
        break;
      }
      continue;
    }
    if (sign_int(s0) != 0) continue; // parallel to the plane, off it
    // The line lies in the face's plane: its vertices on the line and the sides it crosses
    std::optional<std::pair<N, N>> hull = collect_in_plane(s, f, line, vertex_contacts, in_plane_edges);
    if (hull) plane_hull.emplace(f, *hull);
  }

  // Decide each contact by the tangency of the sheet there
  // A crossing at a vertex or edge several faces share ends the free segment on one of them,
  // chosen by geometry (SkeletonScene::face_rank), not by the file's order
  std::map<int, Tangency> vertex_kind;
  for (const auto& [v, t] : vertex_contacts) {
    Tangency k = vertex_tangency(s, v, line.d);
    vertex_kind[v] = k;
    if (k == Tangency::crossing)
      blocks.push_back({t, s.first_face(s.vertices()[static_cast<std::size_t>(v)].faces), Event<N>::Kind::vertex, v});
  }
  std::map<int, Tangency> edge_kind;
  for (auto* contacts : {&edge_contacts, &in_plane_edges}) {
    for (const auto& [e, t] : *contacts) {
      if (edge_kind.count(e)) continue;
      Tangency k = edge_tangency(s, e, line.d);
      edge_kind[e] = k;
      if (k == Tangency::crossing)
        blocks.push_back({t, s.first_face(s.edges()[static_cast<std::size_t>(e)].faces), Event<N>::Kind::edge, e});
    }
  }

  // The free segment: nearest blocks beyond the span on each side. A block at an end of a span of
  // positive length ends the free segment there if the span's side is free of it
  bool positive = compare_n(span_lo, span_hi) < 0;
  V minus_d = N(-1) * line.d;
  for (const Event<N>& b : blocks) {
    int c_lo = compare_n(b.t, span_lo), c_hi = compare_n(b.t, span_hi);
    bool at_lo = positive && c_lo == 0 && leaves_to_front(s, b, line.d);
    bool at_hi = positive && c_hi == 0 && leaves_to_front(s, b, minus_d);
    if (c_lo >= 0 && c_hi <= 0 && !at_lo && !at_hi) {
      out.blocked = true;
      return out;
    }
    if (c_lo <= 0 && !at_hi) {
      int c = out.lo ? compare_n(b.t, *out.lo) : 1;
      if (c > 0 || (c == 0 && s.face_rank(b.polygon) < s.face_rank(out.extremity_lo))) {
        out.lo = b.t;
        out.extremity_lo = b.polygon;
      }
    } else {
      int c = out.hi ? compare_n(b.t, *out.hi) : -1;
      if (c < 0 || (c == 0 && s.face_rank(b.polygon) < s.face_rank(out.extremity_hi))) {
        out.hi = b.t;
        out.extremity_hi = b.polygon;
      }
    }
  }
  auto inside = [&](const N& t) {
    return (!out.lo || compare_n(t, *out.lo) > 0) && (!out.hi || compare_n(t, *out.hi) < 0);
  };

  // Contacts inside the free segment, and at its ends (where it ends at a vertex or an edge, that
  // contact is a generator at the extremity)
  auto at_end = [&](const N& t) {
    bool lo_end = out.lo && compare_n(t, *out.lo) == 0, hi_end = out.hi && compare_n(t, *out.hi) == 0;
    out.lo_at_generator = out.lo_at_generator || lo_end;
    out.hi_at_generator = out.hi_at_generator || hi_end;
    return lo_end || hi_end;
  };
  for (const auto& [v, t] : vertex_contacts) {
    if (!inside(t) && !at_end(t)) continue;
    out.vertices.push_back(v);
    out.vertex_t.push_back(t);
    out.grazing_vertex = out.grazing_vertex || vertex_kind[v] == Tangency::grazing;
  }
  for (const auto& [e, t] : edge_contacts) {
    if (!inside(t) && (edge_kind[e] == Tangency::grazing || !at_end(t))) continue;
    if (edge_kind[e] == Tangency::grazing)
      out.in_plane_edges.push_back(e);
    else {
      out.edges.push_back(e);
      out.edge_t.push_back(t);
    }
  }
  for (const auto& [e, t] : in_plane_edges)
    if (inside(t) && !edge_contacts.count(e)) out.in_plane_edges.push_back(e);
  std::sort(out.in_plane_edges.begin(), out.in_plane_edges.end());
  out.in_plane_edges.erase(std::unique(out.in_plane_edges.begin(), out.in_plane_edges.end()), out.in_plane_edges.end());
  for (const auto& [f, hull] : plane_hull) {
    bool meets = (!out.hi || compare_n(hull.first, *out.hi) < 0) && (!out.lo || compare_n(hull.second, *out.lo) > 0);
    if (meets) out.plane_faces.push_back(f);
  }
  return out;
}

template <class N>
std::optional<std::pair<N, N>> in_plane_extent(const SkeletonScene& s, int f, const TraceLine<N>& line) {
  std::map<int, N> vertices, sides;
  return collect_in_plane(s, f, line, vertices, sides);
}

template std::optional<std::pair<Rational, Rational>> in_plane_extent(const SkeletonScene&, int,
                                                                      const TraceLine<Rational>&);
template std::optional<std::pair<QuadraticNumber, QuadraticNumber>> in_plane_extent(const SkeletonScene&, int,
                                                                                    const TraceLine<QuadraticNumber>&);

template std::optional<std::pair<double, double>> in_plane_extent(const SkeletonScene&, int, const TraceLine<double>&);
template TraceResult<double> trace_line(const SkeletonScene&, const TraceLine<double>&, const double&, const double&,
                                        const std::array<double, 3>&, const std::array<double, 3>&, bool);
template TraceResult<Rational> trace_line(const SkeletonScene&, const TraceLine<Rational>&, const Rational&,
                                          const Rational&, const std::array<double, 3>&, const std::array<double, 3>&,
                                          bool);
template TraceResult<QuadraticNumber> trace_line(const SkeletonScene&, const TraceLine<QuadraticNumber>&,
                                                 const QuadraticNumber&, const QuadraticNumber&,
                                                 const std::array<double, 3>&, const std::array<double, 3>&, bool);

} // namespace penumbra
