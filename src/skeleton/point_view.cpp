#include "penumbra/skeleton/point_view.hpp"

#include "penumbra/skeleton/internal/face_location.hpp"
#include "penumbra/skeleton/internal/line_trace.hpp"

#include <algorithm>
#include <cmath>
#include <compare>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

namespace penumbra {

namespace {

using internal::locate_in_face;
using internal::Location;

int sign(const Rational& q) { return sgn(q); }

std::strong_ordering compare_vectors(const Vector_3& a, const Vector_3& b) {
  if (int c = cmp(a.x, b.x); c != 0) return c < 0 ? std::strong_ordering::less : std::strong_ordering::greater;
  if (int c = cmp(a.y, b.y); c != 0) return c < 0 ? std::strong_ordering::less : std::strong_ordering::greater;
  if (int c = cmp(a.z, b.z); c != 0) return c < 0 ? std::strong_ordering::less : std::strong_ordering::greater;
  return std::strong_ordering::equal;
}

struct LessVector {
  bool operator()(const Vector_3& a, const Vector_3& b) const { return compare_vectors(a, b) < 0; }
};

/// v scaled so that its first non-zero coordinate is 1: one representative per line through 0.
Vector_3 canonical_line(const Vector_3& v) {
  const Rational& f = sgn(v.x) != 0 ? v.x : sgn(v.y) != 0 ? v.y : v.z;
  Rational inv = 1 / f;
  return inv * v;
}

std::array<double, 3> to_doubles(const Point_3& p) { return {to_real(p.x), to_real(p.y), to_real(p.z)}; }
std::array<double, 3> to_doubles(const Vector_3& v) { return {to_real(v.x), to_real(v.y), to_real(v.z)}; }

/// The sign of m·(q - p) from the rounded coordinates when the rounding cannot change it, else 2
/// (undecided: compute exactly). Each input is within a relative 2^-53 of the exact value; the
/// evaluation adds at most 4 more roundings per term, so the error stays below 9·2^-53·S with
/// S = Σ |m_i| (|q_i| + |p_i|); 1e-15·S is above that. Tiny S (underflow) is left undecided.
int filtered_sign(const std::array<double, 3>& m, const std::array<double, 3>& q, const std::array<double, 3>& p) {
  double v = 0, bound = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    v += m[i] * (q[i] - p[i]);
    bound += std::abs(m[i]) * (std::abs(q[i]) + std::abs(p[i]));
  }
  if (!(bound > 1e-290) || !std::isfinite(bound)) return 2;
  bound *= 1e-15;
  return v > bound ? 1 : v < -bound ? -1 : 2;
}

/// Differences q - p of rounded points and their magnitudes |q_i| + |p_i| (error scale).
struct RoundedDiff {
  std::array<double, 3> d, mag;
};
RoundedDiff rounded_diff(const std::array<double, 3>& q, const std::array<double, 3>& p) {
  RoundedDiff r;
  for (std::size_t i = 0; i < 3; ++i) {
    r.d[i] = q[i] - p[i];
    r.mag[i] = std::abs(q[i]) + std::abs(p[i]);
  }
  return r;
}

/// w × r is certainly not zero (from rounded inputs; a few roundings per term, bounded by 1e-14 of
/// the magnitudes' products). False: undecided.
bool surely_not_parallel(const RoundedDiff& w, const RoundedDiff& r) {
  for (std::size_t i = 0; i < 3; ++i) {
    std::size_t j = (i + 1) % 3, k = (i + 2) % 3;
    double c = w.d[j] * r.d[k] - w.d[k] * r.d[j];
    double bound = 1e-14 * (w.mag[j] * r.mag[k] + w.mag[k] * r.mag[j]);
    if (bound > 1e-290 && std::isfinite(bound) && std::abs(c) > bound) return true;
  }
  return false;
}

/// det(a, b, c) is certainly not zero (same reasoning). False: undecided.
bool surely_not_coplanar(const RoundedDiff& a, const RoundedDiff& b, const RoundedDiff& c) {
  double det = a.d[0] * (b.d[1] * c.d[2] - b.d[2] * c.d[1]) - a.d[1] * (b.d[0] * c.d[2] - b.d[2] * c.d[0]) +
               a.d[2] * (b.d[0] * c.d[1] - b.d[1] * c.d[0]);
  double bound = a.mag[0] * (b.mag[1] * c.mag[2] + b.mag[2] * c.mag[1]) +
                 a.mag[1] * (b.mag[0] * c.mag[2] + b.mag[2] * c.mag[0]) +
                 a.mag[2] * (b.mag[0] * c.mag[1] + b.mag[1] * c.mag[0]);
  bound *= 1e-14;
  return bound > 1e-290 && std::isfinite(bound) && std::abs(det) > bound;
}

/// Exact rational bounding box of a face.
struct ExactBox {
  Point_3 lo, hi;
};

ExactBox box_of(const SkeletonScene& s, const SkeletonFace& f) {
  ExactBox b{s.point(f.vertices[0]), s.point(f.vertices[0])};
  for (int v : f.vertices) {
    const Point_3& p = s.point(v);
    if (p.x < b.lo.x) b.lo.x = p.x;
    if (p.y < b.lo.y) b.lo.y = p.y;
    if (p.z < b.lo.z) b.lo.z = p.z;
    if (p.x > b.hi.x) b.hi.x = p.x;
    if (p.y > b.hi.y) b.hi.y = p.y;
    if (p.z > b.hi.z) b.hi.z = p.z;
  }
  return b;
}

bool boxes_meet(const ExactBox& a, const ExactBox& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}

/// The open intervals of parameters s where p0 + s·u (a line in face f's plane) is strictly inside f.
std::vector<std::pair<Rational, Rational>> inside_intervals(const SkeletonScene& s, const SkeletonFace& face,
                                                           const Point_3& p0, const Vector_3& u) {
  Rational uu = dot(u, u);
  std::size_t n = face.vertices.size();
  std::vector<int> side(n);
  std::vector<Rational> params;
  for (std::size_t i = 0; i < n; ++i) {
    const Point_3& q = s.point(face.vertices[i]);
    side[i] = sign(dot(cross(u, q - p0), face.normal));
    if (side[i] == 0) params.push_back(dot(q - p0, u) / uu);
  }
  for (std::size_t i = 0; i < n; ++i) {
    int a = side[i], b = side[(i + 1) % n];
    if (a * b >= 0) continue;
    const Point_3 &qa = s.point(face.vertices[i]), &qb = s.point(face.vertices[(i + 1) % n]);
    Rational sa = dot(cross(u, qa - p0), face.normal), sb = dot(cross(u, qb - p0), face.normal);
    Rational lam = sa / (sa - sb);
    Point_3 x = qa + lam * (qb - qa);
    params.push_back(dot(x - p0, u) / uu);
  }
  std::sort(params.begin(), params.end());
  params.erase(std::unique(params.begin(), params.end()), params.end());
  std::vector<std::pair<Rational, Rational>> out;
  for (std::size_t i = 0; i + 1 < params.size(); ++i) {
    Rational mid = (params[i] + params[i + 1]) / 2;
    if (locate_in_face(s, face, p0 + mid * u).kind == Location::Kind::inside) out.emplace_back(params[i], params[i + 1]);
  }
  return out;
}

/// Creases: where the interiors of two faces with non-parallel planes cross.
std::vector<Crease> find_creases(const SkeletonScene& s) {
  const std::vector<SkeletonFace>& faces = s.faces();
  std::vector<ExactBox> boxes;
  boxes.reserve(faces.size());
  for (const SkeletonFace& f : faces) boxes.push_back(box_of(s, f));
  std::vector<Crease> out;
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (std::size_t j = i + 1; j < faces.size(); ++j) {
      if (!boxes_meet(boxes[i], boxes[j])) continue;
      const SkeletonFace &f = faces[i], &g = faces[j];
      Vector_3 u = cross(f.normal, g.normal);
      if (u.is_zero()) continue;
      // A point of both planes n·x = d: (d_f (n_g × u) + d_g (u × n_f)) / |u|^2
      Vector_3 of{f.origin.x, f.origin.y, f.origin.z}, og{g.origin.x, g.origin.y, g.origin.z};
      Rational df = dot(f.normal, of), dg = dot(g.normal, og), uu = dot(u, u);
      Vector_3 v = df * cross(g.normal, u) + dg * cross(u, f.normal);
      Rational inv = 1 / uu;
      Point_3 p0 = Point_3{0, 0, 0} + inv * v;
      std::vector<std::pair<Rational, Rational>> a = inside_intervals(s, f, p0, u), b = inside_intervals(s, g, p0, u);
      for (const auto& [alo, ahi] : a)
        for (const auto& [blo, bhi] : b) {
          const Rational& lo = alo > blo ? alo : blo;
          const Rational& hi = ahi < bhi ? ahi : bhi;
          if (lo < hi) out.push_back({p0 + lo * u, p0 + hi * u, {static_cast<int>(i), static_cast<int>(j)}});
        }
    }
  return out;
}

/// Where a line first meets a face, and on which sides of the swath plane nearby lines do too.
struct Contact {
  int polygon = 0;
  Rational t;          ///< along the traced direction
  Rational rate;       ///< d t / d ε for lines tilted towards +plane normal (negated for the - side)
  unsigned sides = 0;  ///< bit 0: the - side, bit 1: the + side
};

/// (t, ±rate) lexicographically.
int compare_keys(const Contact& a, const Contact& b, int side_sign) {
  if (int c = cmp(a.t, b.t); c != 0) return c;
  int c = cmp(a.rate, b.rate);
  return side_sign > 0 ? c : -c;
}

/// 2D coordinates of directions in a swath plane, for angular order.
struct PlaneFrame {
  Vector_3 b1, b2;
  std::pair<Rational, Rational> of(const Vector_3& d) const { return {dot(d, b1), dot(d, b2)}; }
};

Rational cross2(const std::pair<Rational, Rational>& a, const std::pair<Rational, Rational>& b) {
  return a.first * b.second - a.second * b.first;
}

bool lower_half(const std::pair<Rational, Rational>& a) {
  return sgn(a.second) < 0 || (sgn(a.second) == 0 && sgn(a.first) < 0);
}

/// The generator kind of a scene edge seen from a view of `source`: the source's own side, or a
/// blocker's (first face of the edge).
ViewGenerator edge_generator(const SkeletonScene& s, int e, int source) {
  const SkeletonEdge& edge = s.edges()[static_cast<std::size_t>(e)];
  int poly = edge.faces.front();
  if (std::find(edge.faces.begin(), edge.faces.end(), source) != edge.faces.end()) poly = source;
  const SkeletonFace& f = s.faces()[static_cast<std::size_t>(poly)];
  int side = 0, n = static_cast<int>(f.edges.size());
  for (int i = 0; i < n; ++i)
    if (f.edges[static_cast<std::size_t>(i)] == e) side = f.reversed ? (2 * n - 2 - i) % n : i; // the polygon's side
  return {poly == source ? ViewGenerator::Kind::source_edge : ViewGenerator::Kind::blocker_edge, poly, side};
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Canonical chains

std::vector<ChainSegment> canonical_chain(const std::vector<ChainSegment>& segments) {
  // Line key: canonical direction u and the foot of the perpendicular from the origin
  struct LineKey {
    Vector_3 u;
    Vector_3 foot;
    bool operator<(const LineKey& o) const {
      if (auto c = compare_vectors(u, o.u); c != 0) return c < 0;
      return compare_vectors(foot, o.foot) < 0;
    }
  };
  std::map<LineKey, std::map<Rational, int>> lines;
  for (const ChainSegment& s : segments) {
    Vector_3 d = s.b - s.a;
    if (d.is_zero()) continue;
    Vector_3 u = canonical_line(d);
    int orient = sgn(dot(d, u)) > 0 ? 1 : -1;
    Vector_3 a{s.a.x, s.a.y, s.a.z};
    Rational uu = dot(u, u);
    Rational k = dot(a, u) / uu;
    Vector_3 foot = a - k * u;
    Rational pa = dot(a, u), pb = dot(Vector_3{s.b.x, s.b.y, s.b.z}, u);
    std::map<Rational, int>& delta = lines[LineKey{u, foot}];
    const Rational& lo = pa < pb ? pa : pb;
    const Rational& hi = pa < pb ? pb : pa;
    delta[lo] += orient;
    delta[hi] -= orient;
  }
  std::vector<ChainSegment> out;
  for (const auto& line : lines) {
    const LineKey& key = line.first;
    const std::map<Rational, int>& delta = line.second;
    Rational uu = dot(key.u, key.u);
    auto at = [&key, &uu](const Rational& param) {
      Rational k = param / uu;
      return Point_3{0, 0, 0} + (key.foot + k * key.u);
    };
    int w = 0;
    std::optional<Rational> start;
    int start_w = 0;
    for (const auto& [param, change] : delta) {
      int next = w + change;
      if (next != w) {
        if (start && start_w != 0)
          for (int c = 0; c < std::abs(start_w); ++c)
            out.push_back(start_w > 0 ? ChainSegment{at(*start), at(param)} : ChainSegment{at(param), at(*start)});
        start = param;
        start_w = next;
      }
      w = next;
    }
  }
  return out;
}

std::vector<ChainSegment> canonical_chain(const std::vector<std::vector<Point_3>>& loops) {
  std::vector<ChainSegment> segs;
  for (const std::vector<Point_3>& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) segs.push_back({loop[i], loop[(i + 1) % loop.size()]});
  return canonical_chain(segs);
}

// ---------------------------------------------------------------------------------------------
// The viewer

PointViewer::PointViewer(const SkeletonScene& scene, Predicates predicates)
    : m_scene(&scene), m_predicates(predicates), m_creases(find_creases(scene)) {
  for (std::size_t e = 0; e < scene.edges().size(); ++e) {
    const SkeletonEdge& edge = scene.edges()[e];
    m_segments.push_back({scene.point(edge.v0), scene.point(edge.v1), edge.faces, static_cast<int>(e)});
  }
  for (std::size_t c = 0; c < m_creases.size(); ++c)
    m_segments.push_back({m_creases[c].a, m_creases[c].b, {m_creases[c].polygons[0], m_creases[c].polygons[1]},
                          -1 - static_cast<int>(c)});
  for (std::size_t v = 0; v < scene.vertices().size(); ++v) m_points.push_back(scene.point(static_cast<int>(v)));
  for (const Crease& c : m_creases) {
    m_points.push_back(c.a);
    m_points.push_back(c.b);
  }
  std::sort(m_points.begin(), m_points.end(), LessXYZ{});
  m_points.erase(std::unique(m_points.begin(), m_points.end()), m_points.end());
  for (const Point_3& p : m_points) m_points_d.push_back(to_doubles(p));
  for (std::size_t v = 0; v < scene.vertices().size(); ++v) m_vertices_d.push_back(to_doubles(scene.point(static_cast<int>(v))));
  for (const Segment& seg : m_segments) {
    m_segments_d.push_back({to_doubles(seg.a), to_doubles(seg.b)});
    m_segments_iv.push_back({to_interval(seg.a), to_interval(seg.b)});
  }
}

namespace {

using Double3 = std::array<double, 3>;
using Plane2 = std::pair<Rational, Rational>;

double dot_d(const Double3& a, const Double3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Double3 sub_d(const Double3& a, const Double3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
int sign_d(double v) { return v > 0 ? 1 : v < 0 ? -1 : 0; }

/// A segment's directions from P in a swath plane, counter-clockwise, less than a half turn.
struct Span {
  Plane2 from, to;
  int segment;
};

/// A span's ends in intervals, for the filter of candidate directions.
struct SpanIv {
  std::pair<Interval, Interval> from, to;
};

Interval cross2_iv(const std::pair<Interval, Interval>& a, const std::pair<Interval, Interval>& b) {
  return a.first * b.second - a.second * b.first;
}

/// A candidate node direction in a swath plane and its 2D coordinates.
struct Dir {
  Vector_3 d;
  Plane2 xy;
};

/// 2D coordinates in a swath plane: exact, or (inexact mode) computed in double.
struct PlaneCoords {
  PlaneFrame frame;
  bool inexact = false;
  Double3 b1d{}, b2d{};
  IntervalVector_3 b1_iv{}, b2_iv{};
  std::pair<Interval, Interval> of_iv(const IntervalVector_3& d) const { return {dot(d, b1_iv), dot(d, b2_iv)}; }
  Plane2 of(const Vector_3& d) const {
    if (!inexact) return frame.of(d);
    Double3 dd = to_doubles(d);
    return Plane2{Rational(dot_d(dd, b1d)), Rational(dot_d(dd, b2d))};
  }
};

} // namespace

/// One view's work (paper sec. 4.2.1): the faces' offsets and sides seen from P, then for each
/// swath plane (a plane through P and a segment) its candidate node directions, and for each
/// interval between two of them that some segment spans one traced line, whose first contacts on
/// the plane's two sides are the arc's extremities.
struct PointViewer::Trace {
  const PointViewer& viewer;
  const SkeletonScene& s;
  const Point_3& P;
  const bool inexact;
  const Double3 pd;
  const IntervalVector_3 P_iv;
  std::vector<int> front;         ///< per face: +1 when P sees its front
  std::vector<Rational> offset;   ///< n·(origin - P)
  std::vector<double> offset_d;   ///< the same in double
  std::vector<Double3> normal_d;
  std::vector<int> all_faces;
  bool use_bvh = false;           ///< P within the scene's extent: trace with the BVH
  PointView out;

  Trace(const PointViewer& v, const Point_3& p)
      : viewer(v), s(*v.m_scene), P(p), inexact(v.m_predicates == Predicates::inexact), pd(to_doubles(p)),
        P_iv(to_interval(p)) {
    const std::vector<SkeletonFace>& faces = s.faces();
    out.viewpoint = P;
    front.resize(faces.size());
    offset.resize(faces.size());
    offset_d.resize(faces.size());
    normal_d.resize(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      offset[f] = dot(faces[f].normal, faces[f].origin - P);
      normal_d[f] = to_doubles(faces[f].normal);
      offset_d[f] = dot_d(normal_d[f], sub_d(to_doubles(faces[f].origin), pd));
      // Light is one-sided about the polygon's own normal (a hollow shell's faces are reversed)
      front[f] = (inexact ? -sign_d(offset_d[f]) : -sign(offset[f])) * (faces[f].reversed ? -1 : 1);
      all_faces.push_back(static_cast<int>(f));
    }
    const Double3 c = s.centre();
    double dist2 = 0;
    for (std::size_t k = 0; k < 3; ++k) dist2 += (pd[k] - c[k]) * (pd[k] - c[k]);
    use_bvh = dist2 <= s.extent() * s.extent();
  }

  /// The swath planes: one per plane through P and a segment, with the segments in it.
  std::map<Vector_3, std::vector<int>, LessVector> swath_planes() const {
    std::map<Vector_3, std::vector<int>, LessVector> planes;
    for (std::size_t i = 0; i < viewer.m_segments.size(); ++i) {
      Vector_3 m = cross(viewer.m_segments[i].a - P, viewer.m_segments[i].b - P);
      if (m.is_zero()) continue; // P on the segment's line: its lines through P are one line
      planes[canonical_line(m)].push_back(static_cast<int>(i));
    }
    return planes;
  }

  void plane(const Vector_3& m, const std::vector<int>& group) {
    ++out.planes;
    PlaneCoords coords;
    coords.inexact = inexact;
    coords.frame.b1 = viewer.m_segments[static_cast<std::size_t>(group[0])].a - P;
    if (coords.frame.b1.is_zero()) coords.frame.b1 = viewer.m_segments[static_cast<std::size_t>(group[0])].b - P;
    coords.frame.b2 = cross(m, coords.frame.b1);
    coords.b1d = to_doubles(coords.frame.b1);
    coords.b2d = to_doubles(coords.frame.b2);
    coords.b1_iv = to_interval(coords.frame.b1);
    coords.b2_iv = to_interval(coords.frame.b2);
    std::vector<Span> spans;
    for (int g : group) {
      const Segment& seg = viewer.m_segments[static_cast<std::size_t>(g)];
      Plane2 a = coords.of(seg.a - P), b = coords.of(seg.b - P);
      if (sgn(cross2(a, b)) < 0) std::swap(a, b);
      spans.push_back({a, b, g});
    }
    const std::vector<Dir> dirs = directions(m, coords, spans);
    if (dirs.size() < 2) return;
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      const Dir &d1 = dirs[k], &d2 = dirs[(k + 1) % dirs.size()];
      if (sgn(cross2(d1.xy, d2.xy)) <= 0) continue; // a half turn or more: no span holds it
      Vector_3 mid = d1.d + d2.d;
      Plane2 mxy = coords.of(mid);
      std::vector<int> arc_edges;
      for (const Span& sp : spans)
        if (sgn(cross2(sp.from, mxy)) > 0 && sgn(cross2(mxy, sp.to)) > 0)
          arc_edges.push_back(viewer.m_segments[static_cast<std::size_t>(sp.segment)].id);
      if (arc_edges.empty()) continue;
      add_arc(m, d1.d, d2.d, std::move(arc_edges), contacts_along(m, mid));
    }
  }

  /// The filter of a segment's piercing point: true when, in intervals, the segment certainly
  /// crosses the plane of normal m and the direction from P to the crossing certainly lies outside
  /// every span's closed wedge (so the exact construction would be dropped). The direction is
  /// sa (b - P) - sb (a - P) with sa, sb the ends' sides, oriented by sa - sb.
  bool certainly_outside_spans(const IntervalVector_3& m_iv, const PlaneCoords& coords,
                               const std::vector<SpanIv>& spans_iv,
                               const std::array<IntervalVector_3, 2>& ends) const {
    const IntervalVector_3 ea = ends[0] - P_iv, eb = ends[1] - P_iv;
    const Interval sa = dot(m_iv, ea), sb = dot(m_iv, eb);
    const int orient = certain_sign(sa - sb);
    if (orient != 1 && orient != -1) return false;
    IntervalVector_3 d = sa * eb - sb * ea;
    if (orient < 0) d = Interval::point(-1) * d;
    const std::pair<Interval, Interval> xy = coords.of_iv(d);
    for (const SpanIv& sp : spans_iv)
      if (certain_sign(cross2_iv(sp.from, xy)) != -1 && certain_sign(cross2_iv(xy, sp.to)) != -1) return false;
    return true;
  }

  /// Candidate node directions in the plane of normal m, in angular order, each once: the points
  /// in the plane and where segments pierce it, within the closed span of some segment.
  std::vector<Dir> directions(const Vector_3& m, const PlaneCoords& coords, const std::vector<Span>& spans) const {
    auto in_closed_span = [&](const Plane2& d) {
      for (const Span& sp : spans)
        if (sgn(cross2(sp.from, d)) >= 0 && sgn(cross2(d, sp.to)) >= 0) return true;
      return false;
    };
    std::vector<Dir> dirs;
    auto consider = [&](const Vector_3& d) {
      if (d.is_zero()) return; // a segment through P: its lines through P are in every plane
      Plane2 xy = coords.of(d);
      if (in_closed_span(xy)) dirs.push_back({d, std::move(xy)});
    };
    const Double3 md = to_doubles(m);
    const IntervalVector_3 m_iv = to_interval(m);
    std::vector<SpanIv> spans_iv;
    for (const Span& sp : spans)
      spans_iv.push_back({{to_interval(sp.from.first), to_interval(sp.from.second)},
                          {to_interval(sp.to.first), to_interval(sp.to.second)}});
    for (std::size_t i = 0; i < viewer.m_points.size(); ++i) {
      if (inexact) {
        if (dot_d(md, sub_d(viewer.m_points_d[i], pd)) == 0) consider(viewer.m_points[i] - P);
        continue;
      }
      if (filtered_sign(md, viewer.m_points_d[i], pd) != 2) continue; // off the plane
      Vector_3 w = viewer.m_points[i] - P;
      if (!w.is_zero() && sign(dot(m, w)) == 0) consider(w);
    }
    for (std::size_t i = 0; i < viewer.m_segments.size(); ++i) {
      const Segment& seg = viewer.m_segments[i];
      const auto& ends_d = viewer.m_segments_d[i];
      Rational sa, sb;
      if (inexact) {
        if (sign_d(dot_d(md, sub_d(ends_d[0], pd))) * sign_d(dot_d(md, sub_d(ends_d[1], pd))) >= 0) continue;
        sa = dot(m, seg.a - P);
        sb = dot(m, seg.b - P);
        if (sa == sb) continue;
      } else {
        int fa = filtered_sign(md, ends_d[0], pd), fb = filtered_sign(md, ends_d[1], pd);
        if (fa != 2 && fb != 2 && fa * fb > 0) continue; // both ends strictly on one side
        if (certainly_outside_spans(m_iv, coords, spans_iv, viewer.m_segments_iv[i])) continue;
        sa = dot(m, seg.a - P);
        sb = dot(m, seg.b - P);
        if (sign(sa) * sign(sb) >= 0) continue;
      }
      Rational lam = sa / (sa - sb);
      Point_3 x = seg.a + lam * (seg.b - seg.a);
      consider(x - P);
    }
    std::sort(dirs.begin(), dirs.end(), [](const Dir& a, const Dir& b) {
      bool ha = lower_half(a.xy), hb = lower_half(b.xy);
      if (ha != hb) return !ha;
      return sgn(cross2(a.xy, b.xy)) > 0;
    });
    auto same_direction = [](const Dir& a, const Dir& b) {
      return sgn(cross2(a.xy, b.xy)) == 0 && sgn(a.xy.first * b.xy.first + a.xy.second * b.xy.second) > 0;
    };
    dirs.erase(std::unique(dirs.begin(), dirs.end(), same_direction), dirs.end());
    return dirs;
  }

  /// The faces whose exact test can add a first contact to the line through P along `mid`: the
  /// interval filter drops faces certainly missed or met behind P, and faces met (certainly or
  /// perhaps) beyond a face certainly met inside ahead of P (that one comes first on both sides).
  std::vector<int> unfiltered_faces(const Vector_3& mid, const std::vector<int>& faces) const {
    const IntervalVector_3 mid_iv = to_interval(mid);
    const Interval zero = Interval::point(0);
    std::vector<internal::FilteredFace> found;
    double nearest = std::numeric_limits<double>::infinity();
    for (int f : faces) {
      found.push_back(internal::filter_face(s, f, P_iv, mid_iv, zero, zero));
      if (found.back().kind == internal::FaceFilter::above) nearest = std::min(nearest, found.back().t.hi);
    }
    std::vector<int> kept;
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const internal::FilteredFace& r = found[k];
      if (r.kind == internal::FaceFilter::miss || r.kind == internal::FaceFilter::below) continue;
      if (r.has_t && (r.t.hi < 0 || r.t.lo > nearest)) continue; // behind P, or beyond the nearest
      kept.push_back(faces[k]);
    }
    std::sort(kept.begin(), kept.end());
    return kept;
  }

  /// The faces the line through P along `mid` (in the plane of normal m) meets ahead of P, and the
  /// sides of the plane on which nearby lines meet them too.
  std::vector<Contact> contacts_along(const Vector_3& m, const Vector_3& mid) {
    const std::vector<SkeletonFace>& faces = s.faces();
    ++out.lines_traced;
    std::vector<Contact> contacts;
    std::vector<int> near;
    if (use_bvh) near = s.faces_near_line(pd, to_doubles(mid));
    std::vector<int> candidates = use_bvh ? std::move(near) : all_faces;
    if (!inexact) candidates = unfiltered_faces(mid, candidates);
    const Double3 md = to_doubles(m);
    for (int f : candidates) {
      const SkeletonFace& face = faces[static_cast<std::size_t>(f)];
      std::size_t fi = static_cast<std::size_t>(f);
      double nd_d = 0, t_d = 0;
      if (inexact) {
        nd_d = dot_d(normal_d[fi], to_doubles(mid));
        if (offset_d[fi] == 0 || nd_d == 0) continue;
        t_d = offset_d[fi] / nd_d;
        if (t_d <= 0) continue;
      }
      if (sign(offset[fi]) == 0) continue; // plane through P: meets its lines only at P
      Rational nd = dot(face.normal, mid);
      if (sign(nd) == 0) continue;
      Rational t = offset[fi] / nd;
      if (!inexact && sign(t) <= 0) continue;
      Point_3 x = P + t * mid;
      Location loc = locate_in_face(s, face, x);
      if (loc.kind == Location::Kind::outside) continue;
      // Both cases below cannot happen with exact predicates (the line would be a node); with
      // inexact ones they do, and the contact is dropped and counted
      if (loc.kind == Location::Kind::on_vertex) {
        if (!inexact)
          throw std::logic_error("point view: a traced line passes through a vertex of polygon " + std::to_string(f));
        ++out.inconsistencies;
        continue;
      }
      unsigned sides = 3;
      if (loc.kind == Location::Kind::on_edge) {
        // The side lies in the plane (else it pierces it, a node): the face reaches one side only,
        // the one its interior lies on next to that side (left of it about the face's normal)
        std::size_t i = static_cast<std::size_t>(loc.index);
        const Point_3 &a = s.point(face.vertices[i]), &b = s.point(face.vertices[(i + 1) % face.vertices.size()]);
        int inward = sign(dot(m, cross(face.normal, b - a)));
        if (inward == 0) {
          if (!inexact) throw std::logic_error("point view: a face seen edge-on in a swath plane");
          ++out.inconsistencies;
          continue;
        }
        sides = inward > 0 ? 2u : 1u;
      }
      Rational rate = -t * dot(face.normal, m) / nd;
      if (inexact) { // keys in double
        t = Rational(t_d);
        rate = Rational(-t_d * dot_d(normal_d[fi], md) / nd_d);
      }
      contacts.push_back({f, t, rate, sides});
    }
    return contacts;
  }

  /// The arc from d1 to d2: its extremities (the first contacts on each side), kept when some
  /// polygon whose front P sees is reached on one side only (the arc bounds its region).
  void add_arc(const Vector_3& m, const Vector_3& d1, const Vector_3& d2, std::vector<int> arc_edges,
               const std::vector<Contact>& contacts) {
    PointViewArc arc;
    arc.plane_normal = m;
    arc.from = d1;
    arc.to = d2;
    arc.edges = std::move(arc_edges);
    std::sort(arc.edges.begin(), arc.edges.end());
    for (int side = 0; side < 2; ++side) {
      int side_sign = side == 0 ? -1 : 1;
      const Contact* best = nullptr;
      for (const Contact& ct : contacts)
        if (ct.sides & (1u << side))
          if (!best || compare_keys(ct, *best, side_sign) < 0) best = &ct;
      if (!best) continue;
      std::vector<int>& ends = arc.extremities[static_cast<std::size_t>(side)];
      for (const Contact& ct : contacts)
        if ((ct.sides & (1u << side)) && compare_keys(ct, *best, side_sign) == 0) ends.push_back(ct.polygon);
      std::sort(ends.begin(), ends.end());
    }
    std::vector<std::pair<int, int>> bounds;
    for (int side = 0; side < 2; ++side)
      for (int q : arc.extremities[static_cast<std::size_t>(side)]) {
        const std::vector<int>& other = arc.extremities[static_cast<std::size_t>(1 - side)];
        if (front[static_cast<std::size_t>(q)] > 0 && !std::binary_search(other.begin(), other.end(), q))
          bounds.emplace_back(q, side);
      }
    if (bounds.empty()) return;
    int index = static_cast<int>(out.arcs.size());
    out.arcs.push_back(std::move(arc));
    for (const auto& [q, side] : bounds) out.arcs_of[q].emplace_back(index, side);
  }
};

PointView PointViewer::view(const Point_3& P) const {
  Trace trace(*this, P);
  for (const auto& [m, group] : trace.swath_planes()) trace.plane(m, group);
  return std::move(trace.out);
}

VisibleRegion PointViewer::visible_region(const PointView& view, int source) const {
  const SkeletonScene& s = *m_scene;
  const SkeletonFace& face = s.faces()[static_cast<std::size_t>(source)];
  // The source's own orientation (light is one-sided; a hollow shell's skeleton face is reversed)
  const Vector_3 normal = face.reversed ? -face.normal : face.normal;
  const Point_3& P = view.viewpoint;
  VisibleRegion region;
  region.source = source;
  region.viewpoint = P;
  Rational offset = dot(normal, face.origin - P);
  if (sign(offset) >= 0) return region; // not strictly in front
  auto it = view.arcs_of.find(source);
  if (it == view.arcs_of.end()) return region;

  // The arcs' traces on the source's plane, oriented with the seen side on the left
  auto project = [&](const Vector_3& d) {
    Rational nd = dot(normal, d);
    if (sign(nd) == 0) throw std::logic_error("point view: an arc of polygon " + std::to_string(source) +
                                              " ends on a line parallel to its plane");
    Rational t = offset / nd;
    return P + t * d;
  };
  std::vector<ChainSegment> segments;
  std::set<int> blockers;
  for (const auto& [a, side] : it->second) {
    const PointViewArc& arc = view.arcs[static_cast<std::size_t>(a)];
    Point_3 A = project(arc.from), B = project(arc.to);
    int want = side == 0 ? -1 : 1;
    int o = sign(dot(arc.plane_normal, cross(normal, B - A)));
    if (o == 0) throw std::logic_error("point view: an arc of polygon " + std::to_string(source) + " has no side");
    if (o != want) std::swap(A, B);
    segments.push_back({A, B});
    for (int e : arc.edges) {
      // m_segments holds the edges (index = edge id), then the creases (id -1 - c)
      std::size_t k = e >= 0 ? static_cast<std::size_t>(e) : s.edges().size() + static_cast<std::size_t>(-1 - e);
      const std::vector<int>& fs = m_segments[k].faces;
      if (std::find(fs.begin(), fs.end(), source) == fs.end()) blockers.insert(fs.front());
    }
  }
  std::vector<ChainSegment> chain = canonical_chain(segments);

  // Loops: walk the chain (every point has as many segments in as out when it closes)
  std::map<Point_3, std::vector<std::size_t>, LessXYZ> leaving;
  for (std::size_t i = 0; i < chain.size(); ++i) leaving[chain[i].a].push_back(i);
  std::vector<bool> used(chain.size(), false);
  std::vector<std::vector<Point_3>> loops;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (used[i]) continue;
    std::vector<Point_3> loop;
    std::size_t cur = i;
    while (true) {
      used[cur] = true;
      loop.push_back(chain[cur].a);
      const Point_3& next = chain[cur].b;
      if (next == chain[i].a) break;
      std::vector<std::size_t>& options = leaving[next];
      auto open = std::find_if(options.begin(), options.end(), [&](std::size_t j) { return !used[j]; });
      if (open == options.end())
        throw std::logic_error("point view: the boundary of polygon " + std::to_string(source) + " seen from " +
                               to_string(P) + " does not close at " + to_string(next));
      cur = *open;
    }
    loops.push_back(std::move(loop));
  }

  // Tag every region vertex with the stabbing line through P that generates it
  for (const std::vector<Point_3>& loop : loops) {
    std::vector<RegionVertex> out_loop;
    for (const Point_3& A : loop) {
      RegionVertex rv;
      rv.point = A;
      Vector_3 r = A - P;
      Rational rr = dot(r, r);
      std::array<double, 3> pd = to_doubles(P);
      RoundedDiff rd = rounded_diff(to_doubles(A), pd);
      std::set<Point_3, LessXYZ> vertex_positions;
      for (std::size_t v = 0; v < s.vertices().size(); ++v) {
        if (surely_not_parallel(rounded_diff(m_vertices_d[v], pd), rd)) continue;
        Vector_3 w = s.point(static_cast<int>(v)) - P;
        if (!cross(w, r).is_zero()) continue;
        Rational wr = dot(w, r);
        if (sign(wr) <= 0 || wr > rr) continue;
        const SkeletonVertex& sv = s.vertices()[v];
        if (sv.faces.empty()) continue;
        int poly = std::binary_search(sv.faces.begin(), sv.faces.end(), source) ? source : sv.faces.front();
        const SkeletonFace& pf = s.faces()[static_cast<std::size_t>(poly)];
        int index = static_cast<int>(std::find(pf.vertices.begin(), pf.vertices.end(), static_cast<int>(v)) -
                                     pf.vertices.begin());
        if (pf.reversed) index = static_cast<int>(pf.vertices.size()) - 1 - index; // the polygon's vertex
        rv.generators.push_back(
            {poly == source ? ViewGenerator::Kind::source_vertex : ViewGenerator::Kind::blocker_vertex, poly, index});
        vertex_positions.insert(s.point(static_cast<int>(v)));
      }
      int edges = 0, plane_lines = 0;
      for (std::size_t i = 0; i < m_segments.size(); ++i) {
        const Segment& seg = m_segments[i];
        if (surely_not_coplanar(rounded_diff(m_segments_d[i][0], pd), rounded_diff(m_segments_d[i][1], pd), rd))
          continue;
        if (vertex_positions.count(seg.a) || vertex_positions.count(seg.b)) continue;
        Vector_3 ea = seg.a - P, ab = seg.b - seg.a;
        Vector_3 me = cross(ea, seg.b - P);
        if (me.is_zero() || sign(dot(me, r)) != 0) continue;
        Rational den = dot(cross(r, ab), me);
        if (sign(den) == 0) continue; // parallel
        Rational mu = -dot(cross(r, ea), me) / den;
        // Inside an edge (its end points are vertices, counted above); anywhere on a crease (its end
        // points, where it leaves one of its polygons, are no scene vertices)
        if (seg.id >= 0 ? (sign(mu) <= 0 || mu >= 1) : (sign(mu) < 0 || mu > 1)) continue;
        Vector_3 x = ea + mu * ab;
        Rational lam = dot(x, r) / rr;
        if (sign(lam) <= 0 || lam > 1) continue;
        if (seg.id >= 0) {
          rv.generators.push_back(edge_generator(s, seg.id, source));
          ++edges;
        } else {
          const Crease& cr = m_creases[static_cast<std::size_t>(-1 - seg.id)];
          rv.generators.push_back({ViewGenerator::Kind::blocker_plane,
                                   cr.polygons[0] == source ? cr.polygons[1] : cr.polygons[0], 0});
          ++plane_lines;
        }
      }
      classify_region_vertex(rv, vertex_positions.size(), static_cast<std::size_t>(edges + plane_lines), plane_lines);
      out_loop.push_back(std::move(rv));
    }
    region.loops.push_back(std::move(out_loop));
  }
  region.blockers = static_cast<int>(blockers.size());
  std::vector<std::vector<Point_3>> own(1);
  for (int v : s.scene().polygons[static_cast<std::size_t>(source)].vertices) own[0].push_back(s.point(v));
  region.unoccluded = chain == canonical_chain(own);
  return region;
}

} // namespace penumbra
