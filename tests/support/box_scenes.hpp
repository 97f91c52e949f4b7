#pragma once
// OBJ text of boxes for closed test scenes: a room of six inward faces, blocks of six outward
// ones, axis-aligned or rotated by an exact 3-4-5 rotation.

#include <array>
#include <sstream>
#include <string>

namespace penumbra::test {

/// OBJ text of the box with these corners, faces inward or outward, in `material`.
/// Corners in the order (x,y,z) bits 000, 100, 010, 110, 001, 101, 011, 111, each "x y z".
/// Faces: -z, +z, -y, +y, +x, -x (outward order), six polygons.
inline std::string box(const std::string& name, const std::array<std::string, 8>& corners, bool inward,
                       const std::string& material = "grey") {
  std::ostringstream os;
  os << "o " << name << "\nusemtl " << material << "\n";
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

/// A box's OBJ text without its bottom face (-z): a block standing on a floor, five polygons
/// (+z, -y, +y, +x, -x).
inline std::string standing_box(const std::string& name, const std::array<std::string, 8>& corners,
                                const std::string& material = "grey") {
  std::string text = box(name, corners, false, material);
  std::size_t f = text.find("\nf ");
  std::size_t end = text.find('\n', f + 1);
  return text.erase(f, end - f);
}

/// The corners of the axis box [lo, hi] (per axis, as decimal text).
inline std::array<std::string, 8> axis_box(const std::array<std::string, 3>& lo, const std::array<std::string, 3>& hi) {
  std::array<std::string, 8> c;
  for (int k = 0; k < 8; ++k)
    c[static_cast<std::size_t>(k)] =
        ((k & 1) ? hi[0] : lo[0]) + ' ' + ((k & 2) ? hi[1] : lo[1]) + ' ' + ((k & 4) ? hi[2] : lo[2]);
  return c;
}

/// The corners of the cube [lo, hi]³.
inline std::array<std::string, 8> axis_box(double lo, double hi) {
  std::ostringstream l, h;
  l << lo;
  h << hi;
  return axis_box({l.str(), l.str(), l.str()}, {h.str(), h.str(), h.str()});
}

/// A box of half-widths (0.15, 0.15, 0.15) rotated by 3-4-5 about y (exact rationals), centred at
/// (1/2, 3/10, 1/2): inside the unit cube, touching nothing.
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

} // namespace penumbra::test
