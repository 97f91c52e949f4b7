// Fuzz target: the exact view's last step, a convex source minus the union of convex cutters
// (view/internal/convex_difference.hpp, paper sec. 4.2.1). The bytes choose a source and one to
// five cutters, each the convex hull of lattice points of [0, 4]^2 in half units, so shared edges,
// collinear edges, vertices on edges, touching points and zero-area hulls are common; the source
// is sometimes given as its fan triangles (the pieces of a non-convex source). Checked against an
// independent reference, CGAL's general Boolean difference (exact/polygon_2.hpp):
//   - the same loops, vertex for vertex (whatever their order and starting points):
//     the same vertices on straight stretches and the same loops where the boundary touches itself;
//   - every loop has three or more vertices and no repeated consecutive one; outer loops are
//     counter-clockwise and holes clockwise, so the signed areas sum to the region's area, which
//     is the source's when no cutter has area.
#include "fuzz_support.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/view/internal/convex_difference.hpp"

#include "../tests/view/loop_checks.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

using namespace penumbra;
using fuzz::Bytes;

namespace {

using Loop = view_checks::Loop_2;
using view_checks::canonical_loops;
using view_checks::describe_loops;

Rational half(int n) {
  Rational q(n, 2);
  q.canonicalize();
  return q;
}

Point_2 lattice(Bytes& in) {
  int x = in.u8() % 9, y = in.u8() % 9;
  return {half(x), half(y)};
}

/// The convex hull of 3 to 6 lattice points (fewer than 3 distinct hull points: none).
Loop hull(Bytes& in) {
  std::vector<Point_2> pts;
  int n = 3 + in.u8() % 4;
  for (int i = 0; i < n; ++i) pts.push_back(lattice(in));
  return convex_hull(pts);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t mode = in.u8();
  Loop source = hull(in);
  if (source.size() < 3) return 0;
  std::vector<Loop> cutters;
  const int n = 1 + (mode >> 1) % 5;
  for (int i = 0; i < n; ++i) {
    Loop c = hull(in);
    if (c.size() >= 3) cutters.push_back(std::move(c));
  }
  if ((mode & 0x40) && !cutters.empty()) std::reverse(cutters.front().begin(), cutters.front().end());

  std::vector<Loop> pieces;
  if ((mode & 1) && source.size() >= 4) {
    for (std::size_t i = 1; i + 1 < source.size(); ++i) pieces.push_back({source[0], source[i], source[i + 1]});
  } else {
    pieces.push_back(source);
  }
  std::vector<Loop> got = internal::subtract_convex(pieces, cutters);

  std::vector<Loop> want;
  for (PolygonWithHoles_2& p : difference(source, cutters)) {
    want.push_back(std::move(p.outer));
    for (Loop& h : p.holes) want.push_back(std::move(h));
  }
  FUZZ_CHECK_MSG(canonical_loops(got) == canonical_loops(want),
                 "subtract_convex:\n" + describe_loops(got) + "CGAL difference:\n" + describe_loops(want));

  Rational area = 0;
  for (const Loop& l : got) {
    FUZZ_CHECK(l.size() >= 3);
    for (std::size_t i = 0; i < l.size(); ++i) FUZZ_CHECK(!(l[i] == l[(i + 1) % l.size()]));
    area += signed_area_2x(l);
  }
  if (cutters.empty()) FUZZ_CHECK(area == signed_area_2x(source));
  return 0;
}
