#pragma once
// The input layout of the `view` and `point_view` targets (one corpus serves both): a viewpoint on
// a quarter-unit lattice in z = 0, a seed byte, then up to six blocker triangles on that lattice at
// heights 0 to 4 between the viewpoint and the source, the square [-1, 1]² at z = 4 facing down.

#include "fuzz_support.hpp"

#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/obj_loader.hpp"
#include "penumbra/view/element.hpp"

#include <array>
#include <optional>
#include <string>

namespace penumbra::fuzz {

/// A lattice coordinate k/4 for k in [-8, 7], in lowest terms.
inline Rational quarter(std::uint8_t b) {
  Rational q(static_cast<int>(b & 15) - 8, 4);
  q.canonicalize();
  return q;
}

struct ViewInput {
  Point_3 viewpoint;
  unsigned seed = 0;
  int blockers = 0;
  std::string obj; ///< the scene; polygon 0 is the source
  LoadResult loaded;
};

inline ViewInput read_view_input(Bytes& in) {
  auto coords = [](const Point_3& p) { return to_string(p.x) + " " + to_string(p.y) + " " + to_string(p.z); };
  ViewInput v;
  v.viewpoint = {quarter(in.u8()), quarter(in.u8()), 0};
  v.seed = in.u8();
  v.obj = "mtllib m.mtl\no light\nusemtl light\nv -1 -1 4\nv 1 -1 4\nv 1 1 4\nv -1 1 4\nf -1 -2 -3 -4\n";
  while (!in.empty() && v.blockers < 6) {
    std::array<Point_3, 3> t;
    for (Point_3& p : t) {
      std::uint8_t x = in.u8(), y = in.u8(), z = in.u8();
      p = {quarter(x), quarter(y), Rational(z % 5)}; // heights 0 (receiver plane) to 4 (source plane)
    }
    if (collinear(t[0], t[1], t[2])) continue;
    v.obj += "o t" + std::to_string(v.blockers) + "\nusemtl white\nv " + coords(t[0]) + "\nv " + coords(t[1]) +
             "\nv " + coords(t[2]) + "\nf -3 -2 -1\n";
    ++v.blockers;
  }
  v.loaded = load_obj_text(v.obj, "view.obj", [](const std::string& name) -> std::optional<std::string> {
    if (name == "m.mtl") return std::string("newmtl light\nKe 1 1 1\nnewmtl white\nKd 0.5 0.5 0.5\n");
    return std::nullopt;
  });
  return v;
}

/// The source element the seed byte picks: the square (polygon 0), or one triangle of its fan
/// split at the edges' midpoints.
inline Element source_element(const Scene& s, unsigned seed) {
  std::vector<Point_3> sq = s.points_of(s.polygons[0]);
  if (seed % 9 == 8) return Element::whole(s, 0);
  const Point_3 &a = sq[0], &b = sq[1 + (seed / 9) % 2], &c = sq[2 + (seed / 9) % 2];
  Rational h(1, 2);
  Point_3 ab = a + h * (b - a), bc = b + h * (c - b), ca = c + h * (a - c);
  std::vector<std::vector<Point_3>> four{{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
  return Element{0, four[seed % 4]};
}

} // namespace penumbra::fuzz
