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
inline std::string far_light() {
  return "o far_light\nusemtl light\nv 1000 1000 1000\nv 1001 1000 1000\nv 1001 1001 1000\nf -3 -2 -1\n";
}

} // namespace penumbra::test
