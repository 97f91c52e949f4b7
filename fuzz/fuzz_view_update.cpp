// Fuzz target: the solver's view updates (paper sec. 5.3) against the Boolean reference. The bytes
// are the `view` target's (view_input.hpp): lattice blockers between the receiver plane z = 0 and
// the source, the square [-1, 1]² at z = 4 facing down. The source element is the whole square or
// one triangle of its two-level subdivision (by the seed byte); the receiver element is the
// viewpoint alone, or a lattice triangle of z = 0 with the viewpoint as a vertex. Checked:
//   - the blocker list is complete: no polygon outside it crosses an open segment between exact
//     dyadic points of the two elements (exact segment-triangle orientation tests);
//   - the view from the list alone equals the reference view over the whole scene (BVH): the same
//     canonical loops, kinds, vector area and blocker polygons;
//   - the stored contour's form factor equals the exact contour formula's within 1e-12.
#include "view_input.hpp"

#include "../tests/view/sampling.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/view/shaft.hpp"

#include <cmath>
#include <random>
#include <string>

using namespace penumbra;
using namespace penumbra::view_checks;
using fuzz::Bytes;

namespace {

/// Exact dyadic point of a triangle or quad (fan), from the generator.
Point_3 dyadic_point(const std::vector<Point_3>& pts, std::mt19937& rng) {
  std::uniform_int_distribution<int> unit(1, 63);
  int a = unit(rng), b = unit(rng);
  if (a + b >= 64) a = 64 - a, b = 64 - b;
  Rational u(a, 64), v(b, 64);
  u.canonicalize();
  v.canonicalize();
  std::size_t k = pts.size() == 4 && rng() % 2 ? 2 : 1;
  return pts[0] + u * (pts[k] - pts[0]) + v * (pts[k + 1] - pts[0]);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  fuzz::ViewInput input = fuzz::read_view_input(in);
  FUZZ_CHECK_MSG(input.loaded.scene.has_value(), "the generated scene does not load:\n" + input.obj);
  const Scene& s = *input.loaded.scene;
  const Point_3& p = input.viewpoint;
  Element source = fuzz::source_element(s, input.seed);
  Element receiver = input.seed & 16 ? Element::point(p)
                                     : Element{-1, {p, p + Vector_3{Rational(1, 2), 0, 0}, p + Vector_3{0, Rational(1, 2), 0}}};
  ShaftCuller shafts(s);
  std::vector<int> list = shafts.blocker_list(source, receiver);

  // Completeness on sampled open segments
  std::mt19937 rng(input.seed);
  for (int k = 0; k < 16; ++k) {
    Point_3 x = dyadic_point(source.points, rng), y = receiver.points.size() == 1 ? p : dyadic_point(receiver.points, rng);
    for (std::size_t c = 1; c < s.polygons.size(); ++c) {
      if (std::binary_search(list.begin(), list.end(), static_cast<int>(c))) continue;
      std::vector<Point_3> t = s.points_of(s.polygons[c]);
      std::optional<bool> hit = segment_hits_triangle(x, y, {t[0], t[1], t[2]});
      FUZZ_CHECK_MSG(hit != std::optional<bool>(true), "polygon " + std::to_string(c) + " is not listed but crosses " +
                                                           to_string(x) + " - " + to_string(y) + "\n" + input.obj);
    }
  }

  // The view from the list is the reference view; the stored form factor is the exact one
  ExactViewer viewer(s);
  VisibleRegion fast = viewer.visible_region(source, p, list), ref = viewer.visible_region(source, p);
  FUZZ_CHECK_MSG(same_region(fast, ref), "update:\n" + describe(fast) + "reference:\n" + describe(ref) + input.obj);
  const Polygon& src = s.polygons[0];
  Vector_3 up{0, 0, 1};
  ContourResult<Real> exact = contour_form_factor(source.points[0], src.normal, ref.point_loops(), p, up);
  double stored = store_contour(fast).form_factor({0, 0, 1});
  FUZZ_CHECK_MSG(std::abs(stored - exact.value) <= 1e-12, "stored " + std::to_string(stored) + " exact " +
                                                              std::to_string(exact.value) + "\n" + input.obj);
  return 0;
}
