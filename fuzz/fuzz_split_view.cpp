// Fuzz target: source refinement (paper sec. 5.3, Fig. 17), split_view against the exact viewer.
// The bytes are the `view` target's (view_input.hpp): lattice blockers between the receiver plane
// z = 0 and the source, the square [-1, 1]² at z = 4 facing down. The parent is the source element
// the seed picks (the square or a triangle of its subdivision); its children are the square's two
// fan triangles, or the triangle's four quarters cut at its edges' midpoints. Checked, from the
// viewpoint:
//   - every piece is a valid region, and the pieces' vector areas add up to the parent view's
//     exactly;
//   - each piece has the vector area of the child's own view from the exact viewer (computed from
//     scratch over the whole scene) exactly, and its form factor within 1e-12.
#include "view_input.hpp"

#include "../tests/view/sampling.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/view/split_view.hpp"

#include <cmath>
#include <sstream>
#include <string>

using namespace penumbra;
using namespace penumbra::view_checks;
using fuzz::Bytes;

namespace {

/// The children that tile a parent element: a quad's fan triangles, a triangle's quarters.
std::vector<Element> children_of(const Element& parent) {
  const std::vector<Point_3>& q = parent.points;
  if (q.size() == 4) return {Element{parent.polygon, {q[0], q[1], q[2]}}, Element{parent.polygon, {q[0], q[2], q[3]}}};
  Rational h(1, 2);
  const Point_3 &a = q[0], &b = q[1], &c = q[2];
  Point_3 ab = a + h * (b - a), bc = b + h * (c - b), ca = c + h * (a - c);
  std::vector<Element> out;
  for (std::vector<Point_3> t : {std::vector<Point_3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}})
    out.push_back(Element{parent.polygon, std::move(t)});
  return out;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  fuzz::ViewInput input = fuzz::read_view_input(in);
  FUZZ_CHECK_MSG(input.loaded.scene.has_value(), "the generated scene does not load:\n" + input.obj);
  const Scene& s = *input.loaded.scene;
  const Point_3& p = input.viewpoint;
  const Element parent = fuzz::source_element(s, input.seed);
  const std::vector<Element> children = children_of(parent);
  ExactViewer viewer(s);
  const VisibleRegion whole = viewer.visible_region(parent, p);
  const std::vector<VisibleRegion> pieces = split_view(s, whole, children);
  FUZZ_CHECK_MSG(pieces.size() == children.size(), "one piece per child\n" + input.obj);

  const Polygon& src = s.polygons[0];
  const Vector_3 up{0, 0, 1};
  Vector_3 sum{0, 0, 0};
  for (std::size_t c = 0; c < children.size(); ++c) {
    const VisibleRegion own = viewer.visible_region(children[c], p);
    std::ostringstream why;
    FUZZ_CHECK_MSG(pieces[c].is_valid(&why),
                   "child " + std::to_string(c) + ": " + why.str() + "\n" + describe(pieces[c]) + input.obj);
    FUZZ_CHECK_MSG(pieces[c].vector_area_2x() == own.vector_area_2x(), "child " + std::to_string(c) + " split:\n" +
                                                                           describe(pieces[c]) + "own view:\n" +
                                                                           describe(own) + input.obj);
    const double split_ff = contour_form_factor(parent.points[0], src.normal, pieces[c].point_loops(), p, up).value,
                 own_ff = contour_form_factor(parent.points[0], src.normal, own.point_loops(), p, up).value;
    FUZZ_CHECK_MSG(std::abs(split_ff - own_ff) <= 1e-12, "child " + std::to_string(c) + ": split form factor " +
                                                             std::to_string(split_ff) + ", own " +
                                                             std::to_string(own_ff) + "\n" + input.obj);
    sum = sum + pieces[c].vector_area_2x();
  }
  FUZZ_CHECK_MSG(sum == whole.vector_area_2x(), "the pieces do not add up to the parent's view\n" + input.obj);
  return 0;
}
