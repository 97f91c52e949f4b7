#pragma once
// A small binary glTF 2.0 reader for tests, written from the specification (sec. 4.4) and
// independent of penumbra's writer: header, JSON chunk, BIN chunk, and the elements of float VEC3
// and unsigned int SCALAR accessors.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace penumbra::test {

struct Glb {
  std::uint32_t version = 0, length = 0;
  std::uint32_t json_chunk_length = 0, bin_chunk_length = 0; ///< chunk lengths as the file states them
  nlohmann::json json;
  std::string json_text, bin;

  /// Byte offset of accessor a's first element in the BIN chunk, and its view's stride.
  std::size_t element_offset(std::size_t a, std::size_t element_size, std::size_t* stride) const {
    const nlohmann::json& acc = json.at("accessors").at(a);
    const nlohmann::json& view = json.at("bufferViews").at(acc.at("bufferView").get<std::size_t>());
    *stride = view.value("byteStride", element_size);
    return view.value("byteOffset", std::size_t{0}) + acc.value("byteOffset", std::size_t{0});
  }

  /// The elements of a float (5126) VEC3 accessor.
  std::vector<std::array<float, 3>> vec3(std::size_t a) const {
    const nlohmann::json& acc = json.at("accessors").at(a);
    if (acc.at("componentType") != 5126 || acc.at("type") != "VEC3") throw std::runtime_error("not a float VEC3");
    std::size_t stride = 0, offset = element_offset(a, 12, &stride);
    std::vector<std::array<float, 3>> out(acc.at("count").get<std::size_t>());
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (offset + i * stride + 12 > bin.size()) throw std::runtime_error("accessor past the BIN chunk");
      std::memcpy(out[i].data(), bin.data() + offset + i * stride, 12);
    }
    return out;
  }

  /// The elements of an unsigned int (5125) SCALAR accessor.
  std::vector<std::uint32_t> uints(std::size_t a) const {
    const nlohmann::json& acc = json.at("accessors").at(a);
    if (acc.at("componentType") != 5125 || acc.at("type") != "SCALAR") throw std::runtime_error("not a uint SCALAR");
    std::size_t stride = 0, offset = element_offset(a, 4, &stride);
    std::vector<std::uint32_t> out(acc.at("count").get<std::size_t>());
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (offset + i * stride + 4 > bin.size()) throw std::runtime_error("accessor past the BIN chunk");
      std::memcpy(&out[i], bin.data() + offset + i * stride, 4);
    }
    return out;
  }
};

inline std::uint32_t glb_u32(const std::string& bytes, std::size_t at) {
  if (at + 4 > bytes.size()) throw std::runtime_error("GLB truncated at byte " + std::to_string(at));
  auto b = [&](std::size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])); };
  return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}

/// Parse a GLB: magic "glTF", the length, a JSON chunk, then an optional BIN chunk. Throws
/// std::runtime_error on anything else (the tests check alignment and padding themselves).
inline Glb parse_glb(const std::string& bytes) {
  Glb g;
  if (glb_u32(bytes, 0) != 0x46546C67) throw std::runtime_error("no glTF magic");
  g.version = glb_u32(bytes, 4);
  g.length = glb_u32(bytes, 8);
  if (g.length != bytes.size()) throw std::runtime_error("header length differs from the file's");
  g.json_chunk_length = glb_u32(bytes, 12);
  if (glb_u32(bytes, 16) != 0x4E4F534A) throw std::runtime_error("first chunk is not JSON");
  if (20 + std::size_t{g.json_chunk_length} > bytes.size()) throw std::runtime_error("JSON chunk truncated");
  g.json_text = bytes.substr(20, g.json_chunk_length);
  g.json = nlohmann::json::parse(g.json_text);
  const std::size_t bin_at = 20 + std::size_t{g.json_chunk_length};
  if (bin_at < bytes.size()) {
    g.bin_chunk_length = glb_u32(bytes, bin_at);
    if (glb_u32(bytes, bin_at + 4) != 0x004E4942) throw std::runtime_error("second chunk is not BIN");
    if (bin_at + 8 + g.bin_chunk_length != bytes.size()) throw std::runtime_error("BIN chunk does not end the file");
    g.bin = bytes.substr(bin_at + 8, g.bin_chunk_length);
  }
  return g;
}

} // namespace penumbra::test
