#include "penumbra/view/internal/convex_difference.hpp"

#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/predicates.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>

namespace penumbra::internal {

namespace {

/// A point with its coordinates' enclosures, for the filtered signs.
struct Vertex {
  Point_2 p;
  Interval x, y;
};

Vertex make_vertex(Point_2 p) {
  Interval x = to_interval(p.x), y = to_interval(p.y);
  return {std::move(p), x, y};
}

/// A convex polygon of positive area, counter-clockwise; collinear vertices allowed.
using Piece = std::vector<Vertex>;

/// The polygon as a counter-clockwise piece without repeated consecutive points; nullopt if its
/// area is zero.
std::optional<Piece> make_piece(const std::vector<Point_2>& poly) {
  std::vector<Point_2> pts;
  for (const Point_2& p : poly)
    if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
  while (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
  if (pts.size() < 3) return std::nullopt;
  int s = static_cast<int>(area_sign(pts));
  if (s == 0) return std::nullopt;
  if (s < 0) std::reverse(pts.begin(), pts.end());
  Piece piece;
  piece.reserve(pts.size());
  for (Point_2& p : pts) piece.push_back(make_vertex(std::move(p)));
  return piece;
}

/// The directed line through a and b: f(x) = (b - a) × (x - a), positive on its left.
struct Line {
  const Vertex& a;
  const Vertex& b;
  Rational value(const Point_2& q) const { return (b.p.x - a.p.x) * (q.y - a.p.y) - (b.p.y - a.p.y) * (q.x - a.p.x); }
  Interval approx(const Vertex& v) const { return (b.x - a.x) * (v.y - a.y) - (b.y - a.y) * (v.x - a.x); }
  int sign(const Vertex& v) const {
    int s = certain_sign(approx(v));
    return s != uncertain ? s : sgn(value(v.p));
  }
};

struct Box {
  double lo_x, lo_y, hi_x, hi_y;
};

Box box_of(const Piece& piece) {
  Box b{piece[0].x.lo, piece[0].y.lo, piece[0].x.hi, piece[0].y.hi};
  for (const Vertex& v : piece) {
    b.lo_x = std::min(b.lo_x, v.x.lo);
    b.lo_y = std::min(b.lo_y, v.y.lo);
    b.hi_x = std::max(b.hi_x, v.x.hi);
    b.hi_y = std::max(b.hi_y, v.y.hi);
  }
  return b;
}

/// Whether the interiors are certainly disjoint: boxes at most touching, or an edge of `piece`
/// with every point of `other` certainly on or right of its line. False says nothing.
bool certainly_apart(const Piece& piece, const Box& pb, const Piece& other, const Box& ob) {
  if (pb.hi_x <= ob.lo_x || ob.hi_x <= pb.lo_x || pb.hi_y <= ob.lo_y || ob.hi_y <= pb.lo_y) return true;
  for (std::size_t i = 0; i < piece.size(); ++i) {
    Line l{piece[i], piece[(i + 1) % piece.size()]};
    if (std::all_of(other.begin(), other.end(), [&](const Vertex& v) { return l.approx(v).hi <= 0; })) return true;
  }
  return false;
}

/// The piece cut by line l: the part on its closed left (`inside`) and on its closed right
/// (`outside`), each only if it has area.
struct Split {
  std::optional<Piece> inside, outside;
};

Split split(Piece piece, const Line& l) {
  std::vector<int> s(piece.size());
  bool any_left = false, any_right = false;
  for (std::size_t i = 0; i < piece.size(); ++i) {
    s[i] = l.sign(piece[i]);
    any_left |= s[i] > 0;
    any_right |= s[i] < 0;
  }
  if (!any_right) return {std::move(piece), std::nullopt};
  if (!any_left) return {std::nullopt, std::move(piece)};
  // The crossings of the edges (i, i+1) whose ends lie strictly on either side, at
  // t = f_i / (f_i - f_j), before any vertex is moved into a part
  const std::size_t n = piece.size();
  std::vector<std::optional<Vertex>> crossing(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t j = (i + 1) % n;
    if (s[i] * s[j] >= 0) continue;
    const Point_2 &p = piece[i].p, &q = piece[j].p;
    Rational fi = l.value(p), fj = l.value(q);
    Rational t = fi / (fi - fj);
    crossing[i] = make_vertex({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
  }
  Piece in, out;
  in.reserve(n + 1);
  out.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] > 0) in.push_back(std::move(piece[i]));
    else if (s[i] < 0) out.push_back(std::move(piece[i]));
    else {
      in.push_back(piece[i]);
      out.push_back(std::move(piece[i]));
    }
    if (crossing[i]) {
      in.push_back(*crossing[i]);
      out.push_back(std::move(*crossing[i]));
    }
  }
  return {std::move(in), std::move(out)};
}

/// Append to `out` the closed pieces of `piece` outside the convex cutter.
void subtract(Piece piece, const Piece& cutter, const Box& cutter_box, std::vector<Piece>& out) {
  const Box piece_box = box_of(piece);
  if (certainly_apart(piece, piece_box, cutter, cutter_box) || certainly_apart(cutter, cutter_box, piece, piece_box)) {
    out.push_back(std::move(piece));
    return;
  }
  for (std::size_t i = 0; i < cutter.size(); ++i) {
    Split parts = split(std::move(piece), Line{cutter[i], cutter[(i + 1) % cutter.size()]});
    if (parts.outside) out.push_back(std::move(*parts.outside));
    if (!parts.inside) return; // the rest lay outside this edge's line: kept whole
    piece = std::move(*parts.inside);
  }
  // What is left lies inside the cutter: removed
}

/// One directed edge's contribution to its line's winding: the line's key (vertical, slope,
/// offset), the parameter along it (x, or y for vertical lines) and the change of winding there.
struct ChainEntry {
  bool vertical = false;
  Rational slope, offset, param;
  int delta = 0;
};

bool same_line(const ChainEntry& a, const ChainEntry& b) {
  return a.vertical == b.vertical && a.slope == b.slope && a.offset == b.offset;
}

bool entry_less(const ChainEntry& a, const ChainEntry& b) {
  if (a.vertical != b.vertical) return a.vertical < b.vertical;
  if (int c = cmp(a.slope, b.slope); c != 0) return c < 0;
  if (int c = cmp(a.offset, b.offset); c != 0) return c < 0;
  return a.param < b.param;
}

void add_edge(const Point_2& p, const Point_2& q, std::vector<ChainEntry>& entries) {
  Rational dx = q.x - p.x;
  ChainEntry lo, hi;
  int orient = 0;
  if (sgn(dx) != 0) {
    lo.slope = (q.y - p.y) / dx;
    lo.offset = p.y - lo.slope * p.x;
    orient = sgn(dx);
    lo.param = orient > 0 ? p.x : q.x;
    hi.param = orient > 0 ? q.x : p.x;
  } else {
    if (p.y == q.y) return;
    lo.vertical = true;
    lo.offset = p.x;
    orient = sgn(q.y - p.y);
    lo.param = orient > 0 ? p.y : q.y;
    hi.param = orient > 0 ? q.y : p.y;
  }
  hi.vertical = lo.vertical;
  hi.slope = lo.slope;
  hi.offset = lo.offset;
  lo.delta = orient;
  hi.delta = -orient;
  entries.push_back(std::move(lo));
  entries.push_back(std::move(hi));
}

using Segment = std::pair<Point_2, Point_2>;

/// The pieces' boundary as a 1-chain: edges met both ways cancel, collinear ones merge.
std::vector<Segment> boundary_chain(const std::vector<Piece>& pieces) {
  std::vector<ChainEntry> entries;
  std::size_t edges = 0;
  for (const Piece& piece : pieces) edges += piece.size();
  entries.reserve(2 * edges); // Rational's moves may throw: growth would copy every entry
  for (const Piece& piece : pieces)
    for (std::size_t i = 0; i < piece.size(); ++i) add_edge(piece[i].p, piece[(i + 1) % piece.size()].p, entries);
  std::sort(entries.begin(), entries.end(), entry_less);
  std::vector<Segment> out;
  for (std::size_t first = 0; first < entries.size();) {
    std::size_t last = first;
    while (last < entries.size() && same_line(entries[first], entries[last])) ++last;
    const ChainEntry& key = entries[first];
    auto at = [&key](const Rational& param) {
      return key.vertical ? Point_2{key.offset, param} : Point_2{param, key.slope * param + key.offset};
    };
    int w = 0, start_w = 0;
    const Rational* start = nullptr;
    for (std::size_t i = first; i < last;) {
      int next = w;
      std::size_t j = i;
      for (; j < last && entries[j].param == entries[i].param; ++j) next += entries[j].delta;
      if (next != w) {
        if (start && start_w != 0)
          for (int c = 0; c < std::abs(start_w); ++c)
            out.push_back(start_w > 0 ? Segment{at(*start), at(entries[i].param)}
                                      : Segment{at(entries[i].param), at(*start)});
        start = &entries[i].param;
        start_w = next;
      }
      w = next;
      i = j;
    }
    first = last;
  }
  return out;
}

/// The chain's segments cut at every input vertex lying strictly inside one: where the boundary
/// runs straight on from one cutter's edge to another's, the vertex between them stays (what a
/// Boolean operation on the same input keeps, and what tells a region edge's generator).
std::vector<Segment> split_at_vertices(std::vector<Segment> segments, const std::vector<const Piece*>& inputs) {
  std::vector<Segment> out;
  out.reserve(segments.size());
  std::vector<std::pair<Rational, const Point_2*>> inside;
  for (Segment& seg : segments) {
    Vertex a = make_vertex(std::move(seg.first)), b = make_vertex(std::move(seg.second));
    const Line l{a, b};
    const Box box{std::min(a.x.lo, b.x.lo), std::min(a.y.lo, b.y.lo), std::max(a.x.hi, b.x.hi), std::max(a.y.hi, b.y.hi)};
    inside.clear();
    for (const Piece* input : inputs)
      for (const Vertex& v : *input) {
        if (v.x.hi < box.lo_x || box.hi_x < v.x.lo || v.y.hi < box.lo_y || box.hi_y < v.y.lo) continue;
        if (l.sign(v) != 0 || v.p == a.p || v.p == b.p) continue;
        // On the line: strictly between a and b along it
        Rational t = (v.p.x - a.p.x) * (b.p.x - a.p.x) + (v.p.y - a.p.y) * (b.p.y - a.p.y);
        Rational len = (b.p.x - a.p.x) * (b.p.x - a.p.x) + (b.p.y - a.p.y) * (b.p.y - a.p.y);
        if (sgn(t) > 0 && t < len) inside.emplace_back(std::move(t), &v.p);
      }
    if (inside.empty()) {
      out.push_back({std::move(a.p), std::move(b.p)});
      continue;
    }
    std::sort(inside.begin(), inside.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    inside.erase(
        std::unique(inside.begin(), inside.end(), [](const auto& x, const auto& y) { return x.first == y.first; }),
        inside.end());
    const Point_2* from = &a.p;
    for (const auto& [t, p] : inside) {
      out.push_back({*from, *p});
      from = p;
    }
    out.push_back({*from, std::move(b.p)});
  }
  return out;
}

/// Class of direction d seen clockwise from r: 0 strictly within (0°, 180°), 1 at 180°, 2 within
/// (180°, 360°), 3 along r.
int clockwise_class(const Rational& rx, const Rational& ry, const Rational& dx, const Rational& dy) {
  int c = sgn(rx * dy - ry * dx);
  if (c < 0) return 0;
  if (c > 0) return 2;
  return sgn(rx * dx + ry * dy) < 0 ? 1 : 3;
}

/// Whether direction a comes strictly before direction b turning clockwise from r.
bool clockwise_before(const Point_2& r, const Point_2& a, const Point_2& b) {
  int ca = clockwise_class(r.x, r.y, a.x, a.y), cb = clockwise_class(r.x, r.y, b.x, b.y);
  if (ca != cb) return ca < cb;
  return sgn(a.x * b.y - a.y * b.x) < 0; // b clockwise of a
}

/// Link the chain's segments into loops; where several leave a vertex, the walk turns to the first
/// counter-clockwise from the way back along the arriving segment: a hole touching the outer
/// boundary, or another hole, at a point stays a loop of its own, and two parts of the region
/// touching at a point are one loop (as CGAL's Boolean operations give them).
std::vector<std::vector<Point_2>> walk_loops(const std::vector<Segment>& segments) {
  std::vector<std::size_t> by_start(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) by_start[i] = i;
  auto start_less = [&](std::size_t a, std::size_t b) { return compare_xy(segments[a].first, segments[b].first) < 0; };
  std::sort(by_start.begin(), by_start.end(), start_less);
  std::vector<bool> used(segments.size(), false);
  std::vector<std::vector<Point_2>> loops;
  for (std::size_t seed : by_start) {
    if (used[seed]) continue;
    std::vector<Point_2> loop;
    std::size_t at = seed;
    while (!used[at]) {
      used[at] = true;
      const Point_2 &a = segments[at].first, &b = segments[at].second;
      loop.push_back(a);
      // The segments leaving b: take the first counter-clockwise from the way back, across the
      // outside (around a vertex of a regularized boundary, arriving and leaving edges alternate)
      auto lo = std::partition_point(by_start.begin(), by_start.end(),
                                     [&](std::size_t i) { return compare_xy(segments[i].first, b) < 0; });
      std::optional<std::size_t> next;
      const Point_2 back{a.x - b.x, a.y - b.y};
      for (auto it = lo; it != by_start.end() && segments[*it].first == b; ++it) {
        if (next) {
          const Point_2 &c = segments[*it].second, &d = segments[*next].second;
          if (!clockwise_before(back, {d.x - b.x, d.y - b.y}, {c.x - b.x, c.y - b.y})) continue;
        }
        next = *it;
      }
      if (!next) break; // cannot happen in a closed chain
      at = *next;       // a used one is the seed: the loop is closed
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

} // namespace

std::vector<std::vector<Point_2>> subtract_convex(const std::vector<std::vector<Point_2>>& source_pieces,
                                                  const std::vector<std::vector<Point_2>>& cutters) {
  std::vector<Piece> pieces, next, sources, kept;
  for (const std::vector<Point_2>& s : source_pieces)
    if (std::optional<Piece> p = make_piece(s)) sources.push_back(std::move(*p));
  pieces = sources;
  kept.reserve(cutters.size());
  for (const std::vector<Point_2>& c : cutters) {
    if (pieces.empty()) break;
    std::optional<Piece> cutter = make_piece(c);
    if (!cutter) continue;
    kept.push_back(std::move(*cutter));
    const Piece& k = kept.back();
    const Box cutter_box = box_of(k);
    next.clear();
    for (Piece& p : pieces) subtract(std::move(p), k, cutter_box, next);
    std::swap(pieces, next);
  }
  if (pieces.empty()) return {};
  // Every input vertex, where the boundary may run straight through one
  std::vector<const Piece*> inputs;
  for (const std::vector<Piece>* list : {&sources, &kept})
    for (const Piece& p : *list) inputs.push_back(&p);
  return walk_loops(split_at_vertices(boundary_chain(pieces), inputs));
}

} // namespace penumbra::internal
