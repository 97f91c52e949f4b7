#pragma once
// The white furnace: a closed box whose faces point inward, every polygon Kd 0.5 and Ke 1, so the
// radiance is Ke/(1-ρ) = 2 everywhere, whatever blocks inside (here, optionally, a rotated box).

#include "penumbra/scene/obj_loader.hpp"
#include "support/box_scenes.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <sstream>
#include <string>

namespace penumbra::test {

inline Scene furnace(bool blocker) {
  std::string obj = "mtllib f.mtl\n" + box("room", axis_box(0, 1), true);
  if (blocker) obj += box("block", rotated_box(), false);
  MtlResolver mtl = [](const std::string& n) -> std::optional<std::string> {
    if (n != "f.mtl") return std::nullopt;
    return std::string("newmtl grey\nKd 0.5 0.5 0.5\nKe 1 1 1\n");
  };
  LoadResult r = load_obj_text(obj, "furnace.obj", mtl);
  for (const Diagnostic& d : r.diagnostics) UNSCOPED_INFO(format(d));
  REQUIRE(r.scene);
  return std::move(*r.scene);
}

} // namespace penumbra::test
