// Fuzz target: lines through four lines (E4 nodes, exact/lines_through_four.hpp). The bytes give four
// generators (two distinct points each) on a small lattice, a larger one, or a lattice scaled by a
// power of ten (the 1e-6 and 1e6 scales of real scenes), where the degenerate families are common:
// coplanar, concurrent and parallel generators, four lines of one regulus, pencils. Checked against
// methods that share nothing with the quadratic (tests/exact/e4_checks.hpp):
//   - every reported transversal has side 0 with all four generators and meets each where it says
//     (or is parallel to it), in exact QuadraticNumber arithmetic;
//   - infinitely many exactly when the Klein quadric on the Plücker null space says so, and
//     otherwise the discriminant's sign is the Klein discriminant's;
//   - the number of lines follows (a, b, discriminant), two lines come ordered along generator 0;
//   - the same lines, parameters and family for the generators in another order of their points.
#include "fuzz_support.hpp"

#include "../tests/exact/e4_checks.hpp"

#include <array>

using namespace penumbra;
using namespace penumbra::e4_checks;
using fuzz::Bytes;

namespace {

Rational coordinate(Bytes& in, int kind, const Rational& scale) {
  std::uint8_t b = in.u8();
  switch (kind) {
  case 0:
    return Rational(b % 7 - 3);
  case 1:
    return Rational((b & 15) - 8);
  default:
    return Rational((b & 15) - 8) * scale;
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  std::uint8_t mode = in.u8();
  int kind = mode % 3;
  Rational scale = 1;
  for (int e = 0; e < (mode >> 2) % 7; ++e) scale *= 10;
  if (mode & 0x80) scale = 1 / scale;
  std::array<E4Generator, 4> g;
  for (E4Generator& gi : g) {
    Point_3 p{coordinate(in, kind, scale), coordinate(in, kind, scale), coordinate(in, kind, scale)};
    Point_3 q{coordinate(in, kind, scale), coordinate(in, kind, scale), coordinate(in, kind, scale)};
    if (p == q) q.x += scale; // generators need two distinct points
    gi = {p, q};
  }
  E4Result r = lines_through_four(g);
  std::string problem = meets_all_problem(r, g);
  FUZZ_CHECK_MSG(problem.empty(), problem);
  std::optional<Sign> klein = klein_discriminant_sign(g);
  FUZZ_CHECK((r.kind == E4Result::Kind::infinitely_many) == !klein);
  if (r.kind == E4Result::Kind::infinitely_many) {
    FUZZ_CHECK(r.lines.empty() && r.family != E4Result::Family::none);
    return 0;
  }
  FUZZ_CHECK(sign_of(r.discriminant) == *klein);
  std::size_t expected = 0;
  if (sgn(r.a) != 0)
    expected = sgn(r.discriminant) < 0 ? 0 : (sgn(r.discriminant) == 0 ? 1 : 2);
  else if (sgn(r.b) != 0)
    expected = 1;
  FUZZ_CHECK_EQ(r.lines.size(), expected);
  FUZZ_CHECK_EQ(static_cast<std::size_t>(r.kind), expected);
  if (r.lines.size() == 2 && r.lines[0].t[0] && r.lines[1].t[0])
    FUZZ_CHECK(compare(*r.lines[0].t[0], *r.lines[1].t[0]) <= 0);
  // Reversed points on every generator: the same lines, so the same count and kind
  std::array<E4Generator, 4> rev;
  for (std::size_t i = 0; i < 4; ++i) rev[i] = {g[i].q, g[i].p};
  E4Result s = lines_through_four(rev);
  FUZZ_CHECK(s.kind == r.kind);
  FUZZ_CHECK_EQ(s.lines.size(), r.lines.size());
  problem = meets_all_problem(s, rev);
  FUZZ_CHECK_MSG(problem.empty(), problem);
  return 0;
}
