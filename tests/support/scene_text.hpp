#pragma once
// Loading scenes written inline in tests, with one standard material library.

#include "penumbra/scene/check.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

namespace penumbra::test {

/// "white" (Kd 0.5) and "light" (Ke 1 1 1) as `mtllib std.mtl`.
inline const MtlResolver& standard_mtl() {
  static const MtlResolver r = [](const std::string& name) -> std::optional<std::string> {
    if (name != "std.mtl") return std::nullopt;
    return std::string("newmtl white\nKd 0.5 0.5 0.5\nnewmtl light\nKd 0.5 0.5 0.5\nKe 1 1 1\n");
  };
  return r;
}

inline LoadResult load_text(const std::string& obj) { return load_obj_text(obj, "test.obj", standard_mtl()); }

inline Scene load_ok(const std::string& obj) {
  LoadResult r = load_text(obj);
  for (const Diagnostic& d : r.diagnostics) UNSCOPED_INFO(format(d));
  REQUIRE(r.scene.has_value());
  return std::move(*r.scene);
}

inline bool has_code(const std::vector<Diagnostic>& ds, const std::string& code) {
  return std::any_of(ds.begin(), ds.end(), [&](const Diagnostic& d) { return d.code == code; });
}

/// A lit emitter far from everything, so test scenes are valid without touching it.
/// The light [-1,1]^2 at z = 2 facing down, as OBJ lines using std.mtl (relative indices).
inline std::string light_square() { return "usemtl light\nv -1 -1 2\nv -1 1 2\nv 1 1 2\nv 1 -1 2\nf -4 -3 -2 -1\n"; }

/// That light (polygon 0) over a white blocker [-1/4,1/4]^2 at z = 1 (polygon 1).
inline std::string light_over_blocker() {
  return "mtllib std.mtl\no light\n" + light_square() +
         "o blocker\nusemtl white\nv -0.25 -0.25 1\nv 0.25 -0.25 1\nv 0.25 0.25 1\nv -0.25 0.25 1\nf -4 -3 -2 -1\n";
}

/// Floor [0,4]^2 at z = 0 facing up (polygon 0), a light over the same square at z = 3 facing down
/// (polygon 1), and between them a closed slab [-100,104]^2 x [1,2] (polygons 2-7: bottom, top,
/// sides): every segment from floor to light has x and y in [0,4], so it crosses the slab.
inline std::string floor_under_slab() {
  return "mtllib std.mtl\no floor\nusemtl white\nv 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf -4 -3 -2 -1\n"
         "o ceiling\nusemtl light\nv 0 0 3\nv 0 4 3\nv 4 4 3\nv 4 0 3\nf -4 -3 -2 -1\n"
         "o slab\nusemtl white\n"
         "v -100 -100 1\nv 104 -100 1\nv 104 104 1\nv -100 104 1\n"
         "v -100 -100 2\nv 104 -100 2\nv 104 104 2\nv -100 104 2\n"
         "f -8 -5 -6 -7\nf -4 -3 -2 -1\nf -8 -7 -3 -4\nf -7 -6 -2 -3\nf -6 -5 -1 -2\nf -5 -8 -4 -1\n";
}

inline std::string far_light() {
  return "o far_light\nusemtl light\nv 1000 1000 1000\nv 1001 1000 1000\nv 1001 1001 1000\nf -3 -2 -1\n";
}

} // namespace penumbra::test
