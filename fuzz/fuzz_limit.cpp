// Fuzz target: one-sided limits at boundary vertices (view/visible_region.hpp limit_region,
// formfactor/contour.hpp limit_form_factor, store_limit_contour) against the closed-scene identity:
// in a closed room the form factors from any receiver point to all other polygons sum to 1, so the
// limits at every boundary point do too. The bytes build the room [0, 4]³ (six inward faces) and
// up to two blocks standing on its floor on a half-unit lattice: the first possibly rotated by
// 3-4-5 about its foot's centre, the second axis-aligned, touching the first at most along a
// vertical edge (corner to corner) so no receiver point is hidden. The next bytes pick gathering
// points (vertices and edge midpoints of any polygon, u toward its centroid). Checked at each:
//   - every limit view is_valid;
//   - Σ over the other polygons of the limit form factor is 1 within 1e-9, exact and stored alike.
#include "fuzz_support.hpp"

#include "../tests/support/box_scenes.hpp"
#include "../tests/view/limit_checks.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <cmath>
#include <sstream>
#include <string>

using namespace penumbra;
using namespace penumbra::limit_checks;
using fuzz::Bytes;

namespace {

/// n/20 as exact decimal text (n >= 0).
std::string over20(int n) {
  std::ostringstream os;
  os << n / 20 << '.' << (n % 20) * 5 / 10 << (n % 20) * 5 % 10;
  return os.str();
}

std::string half(int k) {
  std::ostringstream os;
  os << k / 2 << (k % 2 ? ".5" : "");
  return os.str();
}

/// A block's footprint [x0, x1] × [y0, y1] and height, in half units, inside the room's interior.
struct Footprint {
  int x0, x1, y0, y1, h;
};

Footprint read_footprint(Bytes& in) {
  Footprint f{};
  f.x0 = 1 + in.u8() % 6;
  f.x1 = f.x0 + 1 + in.u8() % (7 - f.x0);
  f.y0 = 1 + in.u8() % 6;
  f.y1 = f.y0 + 1 + in.u8() % (7 - f.y0);
  f.h = 1 + in.u8() % 7;
  return f;
}

/// Whether two footprints share more than a corner (interiors or edge segments meet).
bool share_more_than_a_corner(const Footprint& a, const Footprint& b) {
  int ox = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), oy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  return ox >= 0 && oy >= 0 && (ox > 0 || oy > 0);
}

std::array<std::string, 8> corners(const Footprint& f, bool rotated) {
  std::array<std::string, 8> c;
  for (int k = 0; k < 8; ++k) {
    int x = (k & 1) ? f.x1 : f.x0, y = (k & 2) ? f.y1 : f.y0, z = (k & 4) ? f.h : 0;
    std::ostringstream os;
    if (rotated) {                            // 3-4-5 about the footprint's centre (cx, cy), in tenths of a half unit
      int cx = f.x0 + f.x1, cy = f.y0 + f.y1; // twice the centre
      int dx = 2 * x - cx, dy = 2 * y - cy;   // twice the offset
      int rx = 4 * dx - 3 * dy, ry = 3 * dx + 4 * dy; // 5 × twice the rotated offset
      os << over20(5 * cx + rx) << ' ' << over20(5 * cy + ry) << ' ' << half(z);
    } else {
      os << half(x) << ' ' << half(y) << ' ' << half(z);
    }
    c[static_cast<std::size_t>(k)] = os.str();
  }
  return c;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  Footprint a = read_footprint(in);
  bool rotated = flags & 1, second = flags & 2;
  Footprint b = read_footprint(in);
  if (rotated) {
    // The rotated footprint must stay strictly inside the room: its corners at most √2·half-diagonal
    // from the centre
    int w = a.x1 - a.x0, d = a.y1 - a.y0, cx = a.x0 + a.x1, cy = a.y0 + a.y1;
    int r2 = w * w + d * d; // (2 × radius)² in half units
    for (int c : {cx, cy})
      if ((c) * (c) <= r2 || (16 - c) * (16 - c) <= r2) return 0;
    second = false;
  }
  if (second && share_more_than_a_corner(a, b)) return 0;

  // The scene: the room and the blocks
  std::string obj = "mtllib f.mtl\n" + penumbra::test::box("room", penumbra::test::axis_box(0, 4), true, "grey");
  obj += penumbra::test::standing_box("a", corners(a, rotated));
  if (second) obj += penumbra::test::standing_box("b", corners(b, false));
  LoadResult loaded = load_obj_text(obj, "limit.obj", [](const std::string& n) -> std::optional<std::string> {
    if (n != "f.mtl") return std::nullopt;
    return std::string("newmtl grey\nKd 0.5 0.5 0.5\nKe 1 1 1\n");
  });
  FUZZ_CHECK_MSG(loaded.scene.has_value(), "the generated scene does not load:\n" + obj);
  const Scene& s = *loaded.scene;
  ExactViewer viewer(s);

  // Gathering points picked by the remaining bytes
  for (int k = 0; k < 6 && !in.empty(); ++k) {
    int r = in.u8() % static_cast<int>(s.polygons.size());
    std::vector<GatherPoint> points = gather_points(s, r);
    const GatherPoint& g = points[in.u8() % points.size()];
    LimitSum sum{};
    for (std::size_t src = 0; src < s.polygons.size(); ++src) {
      if (static_cast<int>(src) == r) continue;
      LimitValue f = limit_ff(viewer, static_cast<int>(src), g);
      std::ostringstream why;
      FUZZ_CHECK_MSG(f.view.region.is_valid(&why), why.str() + obj);
      sum.exact += f.exact;
      sum.stored += f.stored;
    }
    std::string where = "receiver " + std::to_string(r) + " at " + to_string(g.v) + "\n" + obj;
    FUZZ_CHECK_MSG(std::abs(sum.exact - 1) < 1e-9, "limit sum " + fuzz::describe(sum.exact) + ", " + where);
    FUZZ_CHECK_MSG(std::abs(sum.stored - 1) < 1e-9, "stored limit sum " + fuzz::describe(sum.stored) + ", " + where);
  }
  return 0;
}
