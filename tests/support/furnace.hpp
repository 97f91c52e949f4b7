#pragma once
// The white furnace: a closed box whose faces point inward, every polygon Kd 0.5 and Ke 1, so the
// radiance is Ke/(1-ρ) = 2 everywhere, whatever blocks inside (here, optionally, a rotated box).

#include "penumbra/scene/obj_loader.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <sstream>
#include <string>

namespace penumbra::test {

/// OBJ text of the box [lo, hi]³ (coordinates as decimal text), faces inward or outward.
inline std::string box(const std::string& name, const std::array<std::string, 8>& corners, bool inward) {
  // corners in the order (x,y,z) bits 000, 100, 010, 110, 001, 101, 011, 111, each "x y z"
  std::ostringstream os;
  os << "o " << name << "\nusemtl grey\n";
  for (const std::string& c : corners) os << "v " << c << "\n";
  // outward faces as -8..-1 relative indices
  const char* faces[] = {"-8 -6 -5 -7", "-4 -3 -1 -2", "-8 -4 -2 -6", "-7 -5 -1 -3", "-6 -2 -1 -5", "-8 -7 -3 -4"};
  for (const char* f : faces) {
    std::string face = f;
    if (inward) {
      std::istringstream in(face);
      std::string a, b, c, d;
      in >> a >> b >> c >> d;
      face = d + " " + c + " " + b + " " + a;
    }
    os << "f " << face << "\n";
  }
  return os.str();
}

inline std::array<std::string, 8> axis_box(double lo, double hi) {
  std::array<std::string, 8> c;
  for (int k = 0; k < 8; ++k) {
    std::ostringstream os;
    os << ((k & 1) ? hi : lo) << ' ' << ((k & 2) ? hi : lo) << ' ' << ((k & 4) ? hi : lo);
    c[static_cast<std::size_t>(k)] = os.str();
  }
  return c;
}

/// A unit cube rotated by 3-4-5 about y (exact rationals), centred at (1/2, 3/10, 1/2), side 3/10.
inline std::array<std::string, 8> rotated_box() {
  std::array<std::string, 8> c;
  for (int k = 0; k < 8; ++k) {
    double x = ((k & 1) ? 0.15 : -0.15), y = ((k & 2) ? 0.45 : 0.15), z = ((k & 4) ? 0.15 : -0.15);
    double rx = 0.8 * x - 0.6 * z, rz = 0.6 * x + 0.8 * z; // 3-4-5 rotation
    std::ostringstream os;
    os << 0.5 + rx << ' ' << y << ' ' << 0.5 + rz;
    c[static_cast<std::size_t>(k)] = os.str();
  }
  return c;
}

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
