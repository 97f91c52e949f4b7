// Fuzz target: the exact visible region of a source from a point (penumbra/view, paper sec. 4.2.1).
// The bytes choose a viewpoint and up to six blocker triangles on a quarter-unit lattice between the
// receiver plane z = 0 and the source, the square [-1, 1]² at z = 4 facing down. Lattice
// coordinates make the degenerate cases common: blocker vertices aligned with the viewpoint and a
// source vertex, blocker edges collinear in projection, blockers touching the pyramid, lying in the
// source's plane (z = 4) or containing the viewpoint (z = 0). Checked:
//   - VisibleRegion::is_valid (every vertex on the source plane, generators, loop sizes);
//   - the region's exact vector area points along the source's normal and is at most the source's;
//   - unoccluded means exactly the source; no blocker means unoccluded;
//   - exact point sampling (tests/view/sampling.hpp): each decided dyadic sample of the source is
//     visible (no segment-triangle hit, exact orientations) iff the region contains it;
//   - the clip-first construction (ViewConstruction::clip_then_project) gives the same region, and
//     every vertex the same generators and tags.
#include "view_input.hpp"

#include "../tests/view/sampling.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <optional>
#include <string>

using namespace penumbra;
using namespace penumbra::view_checks;
using fuzz::Bytes;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  fuzz::ViewInput input = fuzz::read_view_input(in);
  const Point_3& p = input.viewpoint;
  const unsigned seed = input.seed;
  const int blockers = input.blockers;
  const std::string& scene = input.obj;
  const LoadResult& lr = input.loaded;
  FUZZ_CHECK_MSG(lr.scene.has_value(), "the generated scene does not load:\n" + scene);
  const Scene& s = *lr.scene;
  const Polygon& src = s.polygons[0];
  VisibleRegion r = ExactViewer(s).visible_region(0, p);
  std::ostringstream why;
  FUZZ_CHECK_MSG(r.is_valid(&why), why.str() + "\n" + scene);
  Vector_3 va = r.vector_area_2x();
  FUZZ_CHECK(cross(va, src.normal) == (Vector_3{0, 0, 0}));
  Rational along = dot(va, src.normal), full = dot(src.normal, src.normal);
  FUZZ_CHECK_MSG(sgn(along) >= 0 && along <= full, describe(r) + scene);
  if (r.unoccluded) FUZZ_CHECK_MSG(va == src.normal, describe(r) + scene);
  if (blockers == 0) FUZZ_CHECK(r.unoccluded);
  SamplingCheck c = check_by_sampling(s, r, 24, seed);
  FUZZ_CHECK_MSG(c.mismatches == 0, c.first_mismatch + scene);
  // The clip-first construction: the same loops, and each vertex the same generators and tags
  VisibleRegion clipped = ExactViewer(s, ViewConstruction::clip_then_project).visible_region(0, p);
  FUZZ_CHECK_MSG(same_region(r, clipped), "projected whole:\n" + describe(r) + "clipped first:\n" + describe(clipped) + scene);
  FUZZ_CHECK_MSG(vertex_generators(r) == vertex_generators(clipped),
                 "projected whole:\n" + describe(r) + "clipped first:\n" + describe(clipped) + scene);
  return 0;
}
