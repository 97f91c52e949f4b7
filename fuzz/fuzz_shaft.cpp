// Fuzz target: the exact shaft test of complete blocker lists (view/shaft.hpp, paper sec. 5.3):
// whether a convex polygon meets the interior of the convex hull of two elements. The bytes choose
// a lattice unit (1/2, whose coordinates are short doubles, or 1/10 and 1/3, which are not), then
// two elements and one to three blockers, each the convex hull of three to five points of [0, 4]²
// placed in an axis-aligned or a slanted plane, so that coplanar elements, shared edges, blockers
// touching the shaft's boundary and parallel edges are common. Checked against an independent
// reference (tests/view/shaft_reference.hpp: every separating axis of all point triples and pairs,
// in rationals, no filter), and for symmetry: the same answer with the elements swapped and with
// the blocker's vertices reversed.
#include "fuzz_support.hpp"

#include "penumbra/exact/polygon_2.hpp"
#include "penumbra/view/shaft.hpp"

#include "../tests/view/shaft_reference.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

using namespace penumbra;
using fuzz::Bytes;

namespace {

std::vector<Point_3> polygon(Bytes& in, long scale) {
  const int plane = in.u8() % 4;
  const long offset = in.u8() % 5;
  std::vector<Point_2> pts;
  const int n = 3 + in.u8() % 3;
  for (int i = 0; i < n; ++i)
    pts.push_back({Rational(in.u8() % 5), Rational(in.u8() % 5)}); // braces: evaluated in order
  return shaft_checks::lattice_polygon(pts, scale, plane, offset);
}

std::string describe(const std::vector<Point_3>& pts) {
  std::ostringstream os;
  for (const Point_3& p : pts) os << "(" << p.x << ", " << p.y << ", " << p.z << ") ";
  return os.str();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t mode = in.u8();
  const long scale = mode % 3 == 0 ? 2 : mode % 3 == 1 ? 10 : 3;
  std::vector<Point_3> a = polygon(in, scale), b = polygon(in, scale);
  const int blockers = 1 + (mode >> 2) % 3;
  for (int k = 0; k < blockers; ++k) {
    std::vector<Point_3> blocker = polygon(in, scale);
    const bool want = shaft_checks::meets_hull_interior_reference(a, b, blocker);
    const bool got = meets_hull_interior(a, b, blocker);
    FUZZ_CHECK_MSG(got == want, "a: " + describe(a) + "\nb: " + describe(b) + "\nblocker: " + describe(blocker) +
                                    "\nreference: " + (want ? "meets" : "does not meet"));
    FUZZ_CHECK(meets_hull_interior(b, a, blocker) == got);
    std::reverse(blocker.begin(), blocker.end());
    FUZZ_CHECK(meets_hull_interior(a, b, blocker) == got);
  }
  return 0;
}
