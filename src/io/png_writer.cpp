#include "penumbra/io/png_writer.hpp"

#include <png.h>

#include <cmath>
#include <stdexcept>

namespace penumbra {

void write_png(const std::filesystem::path& path, const Image8& image) {
  if (image.width <= 0 || image.height <= 0)
    throw std::runtime_error("cannot write an empty image to " + path.string());
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw std::runtime_error("image buffer size does not match its dimensions");
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png.flags = 0; // 8-bit data is sRGB-encoded: libpng writes the sRGB chunk
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  }
}

Image8 read_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error("cannot read " + path.string() + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image8 img(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) {
    std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot decode " + path.string() + ": " + why);
  }
  return img;
}

std::uint8_t encode_srgb(double linear) {
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 255;
  double s = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}

double decode_srgb(std::uint8_t encoded) {
  const double s = encoded / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

} // namespace penumbra
