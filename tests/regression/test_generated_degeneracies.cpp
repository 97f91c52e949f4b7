// Configurations that are degenerate on purpose, from the shared generators (support/generators.hpp):
// boxes touching along a face, an edge or a corner; triangles sharing an edge, coplanar or not;
// coplanar triangles; a vertex inside an edge (aligned vertices). Each property states what an
// independent method says the library must find: interval arithmetic on axis-aligned boxes,
// orientation signs, a separating-axis test, the closed form of a split edge. DESIGN.md sec. 4, 7.
#include "penumbra/exact/predicates.hpp"
#include "penumbra/formfactor/contour.hpp"
#include "penumbra/scene/contacts.hpp"
#include "penumbra/view/visible_region.hpp"

#include "support/generators.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <map>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

namespace {

/// OBJ text for polygons given as point lists, one object each (so no pair is a mesh neighbour),
/// with the standard materials and a far light.
std::string objects_text(const std::vector<std::vector<Point_3>>& polygons) {
  std::ostringstream os;
  os << "mtllib std.mtl\nusemtl white\n";
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    os << "o p" << i << '\n';
    for (const Point_3& v : polygons[i]) os << "v " << to_string(v.x) << ' ' << to_string(v.y) << ' ' << to_string(v.z) << '\n';
    os << 'f';
    for (std::size_t k = 0; k < polygons[i].size(); ++k) os << " -" << polygons[i].size() - k;
    os << '\n';
  }
  os << far_light();
  return os.str();
}

/// The six faces of a box as closed axis-aligned rectangles [lo, hi] (lo == hi on the fixed axis),
/// in corners counter-clockwise seen from outside.
struct Face {
  std::array<int, 3> lo, hi;
  std::vector<Point_3> corners;
};

std::vector<Face> faces_of(const LatticeBox& b, const ExactTransform& t) {
  std::vector<Face> out;
  for (std::size_t k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      Face f{b.lo, b.hi, {}};
      int c = side ? b.hi[k] : b.lo[k];
      f.lo[k] = f.hi[k] = c;
      std::size_t u = (k + 1) % 3, v = (k + 2) % 3; // (u, v, k) is a right-handed frame
      auto corner = [&](int cu, int cv) {
        std::array<Rational, 3> x;
        x[k] = c;
        x[u] = cu;
        x[v] = cv;
        return Point_3{x[0], x[1], x[2]};
      };
      std::vector<Point_3> q = {corner(b.lo[u], b.lo[v]), corner(b.hi[u], b.lo[v]), corner(b.hi[u], b.hi[v]),
                                corner(b.lo[u], b.hi[v])}; // counter-clockwise about +k
      if (!side) std::reverse(q.begin(), q.end());       // the lower face looks along -k
      if (t.is_mirror()) std::reverse(q.begin(), q.end());
      for (Point_3& p : q) p = t(p);
      f.corners = q;
      out.push_back(f);
    }
  return out;
}

/// Dimension of the intersection of two closed axis-aligned rectangles, or -1 if they miss.
int meet_dimension(const Face& a, const Face& b) {
  int dim = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    int lo = std::max(a.lo[k], b.lo[k]), hi = std::min(a.hi[k], b.hi[k]);
    if (lo > hi) return -1;
    dim += lo < hi;
  }
  return dim;
}

/// Contacts as (polygon number a, polygon number b) -> kind.
std::map<std::pair<int, int>, std::string> contact_kinds(const Scene& s) {
  std::map<std::pair<int, int>, std::string> m;
  for (const Contact& c : find_contacts(s))
    m[{s.polygons[static_cast<std::size_t>(c.a)].number, s.polygons[static_cast<std::size_t>(c.b)].number}] =
        to_string(c.kind);
  return m;
}

/// Separating-axis test for two triangles in one plane (2D, any orientation): -1 if the closed
/// triangles are disjoint, 0 if they meet but their interiors do not, 1 if the interiors overlap.
int sat(const std::array<Point_2, 3>& a, const std::array<Point_2, 3>& b) {
  auto pass = [](const std::array<Point_2, 3>& p, const std::array<Point_2, 3>& q, bool strict) {
    Sign own = orientation(p[0], p[1], p[2]);
    for (std::size_t i = 0; i < 3; ++i) {
      const Point_2 &e0 = p[i], &e1 = p[(i + 1) % 3];
      bool all_out = true;
      for (const Point_2& x : q) {
        Sign s = orientation(e0, e1, x);
        // outside is the side opposite to the triangle's own vertices
        bool out = strict ? s == static_cast<Sign>(-static_cast<int>(own)) : s != own;
        all_out = all_out && out;
      }
      if (all_out) return true;
    }
    return false;
  };
  if (pass(a, b, true) || pass(b, a, true)) return -1;
  if (pass(a, b, false) || pass(b, a, false)) return 0;
  return 1;
}

} // namespace

TEST_CASE("touching boxes: contacts are the meeting faces, by interval arithmetic", "[regression][generators][prop]") {
  rc::prop("face, edge or corner contact, under exact motions", [] {
    TouchingBoxes tb = *touching_boxes();
    ExactTransform t = *exact_transform();
    std::vector<Face> fa = faces_of(tb.a, t), fb = faces_of(tb.b, t);
    std::vector<std::vector<Point_3>> polys;
    for (const Face& f : fa) polys.push_back(f.corners);
    for (const Face& f : fb) polys.push_back(f.corners);
    Scene s = load_ok(objects_text(polys));
    // Expected from the untransformed boxes: faces of A meet faces of B in a point, a segment or
    // a rectangle; faces of one box are skipped only when they share a vertex (neighbours) and
    // are therefore compared across boxes only.
    std::map<std::pair<int, int>, std::string> expected;
    const char* kinds[] = {"point", "segment", "overlap"};
    int max_dim = -1;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        int d = meet_dimension(fa[static_cast<std::size_t>(i)], fb[static_cast<std::size_t>(j)]);
        if (d >= 0) expected[{i, 6 + j}] = kinds[d];
        max_dim = std::max(max_dim, d);
      }
    // Faces of one box meet only their neighbours, but as separate objects they count: add them
    for (int box = 0; box < 2; ++box) {
      const std::vector<Face>& f = box ? fb : fa;
      for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) {
          int d = meet_dimension(f[static_cast<std::size_t>(i)], f[static_cast<std::size_t>(j)]);
          if (d >= 0) expected[{6 * box + i, 6 * box + j}] = kinds[d];
        }
    }
    RC_ASSERT(max_dim == tb.touch);
    RC_ASSERT(contact_kinds(s) == expected);
  });
}

TEST_CASE("triangles sharing an edge: a segment, or an overlap when coplanar on one side", "[regression][generators][prop]") {
  rc::prop("the kind follows from two orientation signs", [] {
    SharedEdge e = *shared_edge();
    Scene s = load_ok(objects_text({{e.a, e.b, e.c}, {e.b, e.a, e.d}}));
    std::string expected = "segment";
    if (orientation(e.a, e.b, e.c, e.d) == Sign::zero) {
      int axis = dominant_axis(cross(e.b - e.a, e.c - e.a));
      Sign sc = orientation(project(e.a, axis, false), project(e.b, axis, false), project(e.c, axis, false));
      Sign sd = orientation(project(e.a, axis, false), project(e.b, axis, false), project(e.d, axis, false));
      if (sc == sd) expected = "overlap";
    }
    auto got = contact_kinds(s);
    RC_ASSERT(got.size() == 1u);
    RC_ASSERT(got.begin()->second == expected);
  });
}

TEST_CASE("coplanar triangles: never a crossing, overlap exactly when a separating-axis test says so", "[regression][generators][prop]") {
  rc::prop("two triangles from one lattice plane", [] {
    std::vector<Point_3> p = *rc::gen::suchThat(coplanar_points(6), [](const std::vector<Point_3>& q) {
      return !collinear(q[0], q[1], q[2]) && !collinear(q[3], q[4], q[5]);
    });
    for (std::size_t i = 0; i < 6; ++i)
      for (std::size_t j = i + 1; j < 6; ++j)
        for (std::size_t k = j + 1; k < 6; ++k)
          for (std::size_t l = k + 1; l < 6; ++l) RC_ASSERT(orientation(p[i], p[j], p[k], p[l]) == Sign::zero);
    int axis = dominant_axis(cross(p[1] - p[0], p[2] - p[0]));
    std::array<Point_2, 3> a = {project(p[0], axis, false), project(p[1], axis, false), project(p[2], axis, false)};
    std::array<Point_2, 3> b = {project(p[3], axis, false), project(p[4], axis, false), project(p[5], axis, false)};
    int expected = sat(a, b);
    Scene s = load_ok(objects_text({{p[0], p[1], p[2]}, {p[3], p[4], p[5]}}));
    std::vector<Contact> cs = find_contacts(s);
    if (expected < 0) {
      RC_ASSERT(cs.empty());
    } else {
      RC_ASSERT(cs.size() == 1u);
      RC_ASSERT(cs[0].coplanar);
      RC_ASSERT((cs[0].kind == ContactKind::overlap) == (expected == 1));
      RC_ASSERT(cs[0].kind != ContactKind::crossing);
    }
  });
}

TEST_CASE("a vertex inside an edge changes neither the polygon nor its form factor", "[regression][generators][prop]") {
  rc::prop("aligned vertices a, m, b on a triangle's edge", [] {
    std::vector<Point_3> line = *aligned_points(3); // a, m, b in order: m strictly between
    Point_3 c = *rc::gen::suchThat(lattice_point(3), [&](const Point_3& x) { return !collinear(line[0], line[2], x); });
    Scene s = load_ok(objects_text({{line[0], line[1], line[2], c}, {line[0], line[2], c}}));
    RC_ASSERT(s.polygons.size() == 3u); // the two and the light
    const Polygon& with_m = s.polygons[0];
    const Polygon& plain = s.polygons[1];
    RC_ASSERT(with_m.vertices.size() == 4u);
    RC_ASSERT(with_m.normal == plain.normal); // exact Newell normals: the same plane, the same area
    // From a lattice point in front: exactly the same region, and the same form factor up to rounding
    Point_3 p = *rc::gen::suchThat(lattice_point(4), [&](const Point_3& x) {
      return sgn(dot(with_m.normal, x - line[0])) > 0;
    });
    Vector_3 n = *lattice_vector();
    std::vector<std::vector<Point_3>> loop_m = {s.points_of(with_m)}, loop_p = {s.points_of(plain)};
    auto fm = contour_form_factor(line[0], with_m.normal, loop_m, p, n);
    auto fp = contour_form_factor(line[0], plain.normal, loop_p, p, n);
    RC_ASSERT(fm.position == fp.position);
    RC_ASSERT(std::abs(fm.value - fp.value) <= 1e-15);
    RC_ASSERT(fm.clipped == fp.clipped);
  });
}
