#pragma once
// render.png: 8-bit sRGB images (libpng).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace penumbra {

struct Image8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb; ///< row-major, top row first, 3 bytes a pixel
  Image8() = default;
  Image8(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 0) {}
  std::uint8_t* pixel(int x, int y) {
    return rgb.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
  }
};

/// Write an 8-bit RGB PNG tagged sRGB. Throws std::runtime_error naming the path on failure or
/// when the image is empty or its buffer has the wrong size.
void write_png(const std::filesystem::path& path, const Image8& image);

/// Read an 8-bit RGB PNG (any PNG libpng can convert to RGB8). Throws std::runtime_error.
Image8 read_png(const std::filesystem::path& path);

/// Linear [0,1] to sRGB-encoded 8 bit (IEC 61966-2-1 transfer function), clamped.
std::uint8_t encode_srgb(double linear);

/// sRGB-encoded 8 bit to linear [0,1] (IEC 61966-2-1), the inverse of encode_srgb on its values:
/// encode_srgb(decode_srgb(c)) == c for every c.
double decode_srgb(std::uint8_t encoded);

} // namespace penumbra
