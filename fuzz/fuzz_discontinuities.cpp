// Fuzz target: the pieces of a visibility event inside a receiver triangle that vdhr inserts as
// constrained segments (radiosity/internal/event_oracle.hpp, paper sec. 6.2). The bytes choose a
// triangle and a path of up to five points on a half-unit lattice of [0, 4]^2, where a path
// through a corner, along an edge, touching an edge at one point, or degenerate to a point is
// common. Checked against an independent reference, the barycentric coordinates of the path's
// points (linear along each segment): a segment's part in the closed triangle is where all three
// are >= 0, and it reaches the open triangle where all three can be > 0 at once;
//   - pieces_inside returns, per segment, exactly that part (both ends, in order) when it reaches
//     the interior, and nothing else; meets_interior says whether any piece exists;
//   - every piece, inserted into the triangle's own hierarchy at its root, is accepted (the mesh
//     refuses a segment that leaves the node), and the leaves then have no edge crossing it.
#include "fuzz_support.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/mesh/hierarchical_triangulation.hpp"
#include "penumbra/radiosity/internal/event_oracle.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <vector>

using namespace penumbra;
using fuzz::Bytes;

namespace {

Point_2 lattice(Bytes& in) { return {Rational(in.u8() % 9, 2), Rational(in.u8() % 9, 2)}; }

Rational area_2x(const Point_2& a, const Point_2& b, const Point_2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// Barycentric coordinates of p in the triangle (they sum to 1).
std::array<Rational, 3> barycentric(const std::array<Point_2, 3>& t, const Point_2& p) {
  const Rational whole = area_2x(t[0], t[1], t[2]);
  return {area_2x(p, t[1], t[2]) / whole, area_2x(t[0], p, t[2]) / whole, area_2x(t[0], t[1], p) / whole};
}

/// The reference: the parameters [lo, hi] of segment ab in the closed triangle, if the segment
/// reaches the open triangle (else nullopt), from the barycentric coordinates at a and b.
std::optional<std::pair<Rational, Rational>> reference_piece(const std::array<Point_2, 3>& t, const Point_2& a,
                                                             const Point_2& b) {
  const std::array<Rational, 3> la = barycentric(t, a), lb = barycentric(t, b);
  // λ(s) = la + s (lb - la) >= 0 on [0, 1]: s >= -la / d where d > 0, s <= -la / d where d < 0
  Rational lo = 0, hi = 1;
  bool open_empty = false; // some λ is <= 0 on the whole segment's line where it is constant
  for (std::size_t k = 0; k < 3; ++k) {
    const Rational d = lb[k] - la[k];
    if (sgn(d) == 0) {
      if (sgn(la[k]) < 0) return std::nullopt;
      open_empty = open_empty || sgn(la[k]) == 0; // the segment runs along that edge's line
      continue;
    }
    const Rational s = -la[k] / d;
    if (sgn(d) > 0)
      lo = std::max(lo, s);
    else
      hi = std::min(hi, s);
  }
  // The open part is (lo, hi) when every λ varies or is positive: non-empty iff lo < hi
  if (open_empty || !(lo < hi)) return std::nullopt;
  return std::make_pair(lo, hi);
}

Point_2 at(const Point_2& a, const Point_2& b, const Rational& s) {
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)};
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  std::array<Point_2, 3> tri{lattice(in), lattice(in), lattice(in)};
  if (sgn(area_2x(tri[0], tri[1], tri[2])) == 0) return 0; // not a triangle
  if (sgn(area_2x(tri[0], tri[1], tri[2])) < 0) std::swap(tri[1], tri[2]);
  internal::OracleEvent e;
  const int points = 1 + in.u8() % 5;
  for (int k = 0; k < points; ++k) e.path.push_back(lattice(in));

  // The reference pieces, segment by segment
  std::vector<std::array<Point_2, 2>> expected;
  for (std::size_t k = 0; k + 1 < e.path.size(); ++k) {
    const Point_2 &a = e.path[k], &b = e.path[k + 1];
    if (a == b) continue;
    if (std::optional<std::pair<Rational, Rational>> s = reference_piece(tri, a, b))
      expected.push_back({at(a, b, s->first), at(a, b, s->second)});
  }
  const std::vector<std::array<Point_2, 2>> pieces = internal::pieces_inside(e, tri);
  FUZZ_CHECK_EQ(pieces.size(), expected.size());
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    FUZZ_CHECK(pieces[k][0] == expected[k][0]);
    FUZZ_CHECK(pieces[k][1] == expected[k][1]);
  }
  FUZZ_CHECK_EQ(internal::meets_interior(e, tri), !pieces.empty());

  // Every piece goes into the triangle's hierarchy at its root, and no leaf edge crosses it
  HierarchicalTriangulation h(std::vector<Point_2>(tri.begin(), tri.end()));
  for (const std::array<Point_2, 2>& p : pieces) {
    try {
      h.insert_segment(p[0], p[1], Provenance{ProvenanceKind::event, {}});
    } catch (const std::invalid_argument& error) {
      fuzz::fail(__FILE__, __LINE__, "the mesh refused a piece inside the triangle", error.what());
    }
  }
  for (NodeId leaf : h.leaves()) {
    const auto& c = h.corners(leaf);
    for (std::size_t k = 0; k < 3; ++k) {
      const Point_2 &u = h.vertex(c[k]).position, &v = h.vertex(c[(k + 1) % 3]).position;
      for (const std::array<Point_2, 2>& p : pieces) {
        // A proper crossing: each segment's ends strictly on the two sides of the other's line
        const int su = static_cast<int>(orientation(p[0], p[1], u)), sv = static_cast<int>(orientation(p[0], p[1], v));
        const int sa = static_cast<int>(orientation(u, v, p[0])), sb = static_cast<int>(orientation(u, v, p[1]));
        FUZZ_CHECK(!(su * sv < 0 && sa * sb < 0));
      }
    }
  }
  return 0;
}
