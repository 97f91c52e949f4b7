#include "penumbra/io/web_viewer.hpp"

#include "penumbra/io/internal/csv_text.hpp"
#include "penumbra/scene/diagnostic.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <stdexcept>

namespace penumbra {

namespace internal {

std::string base64(std::string_view bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]),
               c = static_cast<unsigned char>(bytes[i + 2]);
    out += alphabet[a >> 2];
    out += alphabet[((a & 3) << 4) | (b >> 4)];
    out += alphabet[((b & 15) << 2) | (c >> 6)];
    out += alphabet[c & 63];
  }
  if (i + 1 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]);
    out += alphabet[a >> 2];
    out += alphabet[(a & 3) << 4];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    out += alphabet[a >> 2];
    out += alphabet[((a & 3) << 4) | (b >> 4)];
    out += alphabet[(b & 15) << 2];
    out += '=';
  }
  return out;
}

} // namespace internal

namespace {

std::uint32_t little_endian_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
  return v;
}

/// The header of a binary glTF (glTF 2.0 spec, sec. 4.4.2): magic "glTF", version 2, and the
/// total length, which must be the file's.
void check_glb(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 12 || bytes.compare(0, 4, "glTF") != 0)
    throw InputError(FileLoc{path, 0, 0}, "bad_glb", "is not a binary glTF file (no 'glTF' magic)");
  if (little_endian_u32(bytes, 4) != 2)
    throw InputError(FileLoc{path, 0, 0}, "bad_glb",
                     "is glTF version " + std::to_string(little_endian_u32(bytes, 4)) + ", not 2");
  if (little_endian_u32(bytes, 8) != bytes.size())
    throw InputError(FileLoc{path, 0, 0}, "bad_glb",
                     "states a length of " + std::to_string(little_endian_u32(bytes, 8)) + " bytes but has " +
                         std::to_string(bytes.size()));
}

} // namespace

bool web_viewer_built() { return !internal::viewer_script().empty(); }

std::vector<ViewerFile> viewer_page(const std::filesystem::path& solution) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(solution, ec))
    throw InputError(FileLoc{solution.string(), 0, 0}, "not_a_solution",
                     fs::exists(solution, ec) ? "is not a directory (give the directory `penumbra solve --out` wrote)"
                                              : "no such directory");
  const std::string glb_path = (solution / "solution.glb").string(), report_path = (solution / "report.json").string();
  if (!fs::exists(glb_path, ec))
    throw InputError(FileLoc{glb_path, 0, 0}, "unreadable_file", "no such file: the viewer shows solution.glb");
  std::string glb = csv::read_file(glb_path, "glTF solution (solution.glb)");
  check_glb(glb, glb_path);
  const std::string report_text = csv::read_file(report_path, "report (report.json)");
  const nlohmann::json report = nlohmann::json::parse(report_text, nullptr, false);
  if (report.is_discarded() || !report.is_object())
    throw InputError(FileLoc{report_path, 0, 0}, "bad_report", "is not a JSON object");

  std::vector<ViewerFile> files;
  files.push_back({"index.html", "text/html; charset=utf-8", std::string(internal::viewer_index_html())});
  files.push_back({"penumbra-viewer.js", "text/javascript; charset=utf-8", std::string(internal::viewer_script())});
  // The solution as a script, not fetched: a page opened from file:// may not fetch files
  const nlohmann::json data = {{"format", 1}, {"report", report}, {"glb_base64", internal::base64(glb)}};
  files.push_back(
      {"solution.js", "text/javascript; charset=utf-8",
       "window.PENUMBRA_SOLUTION = " + data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + ";\n"});
  files.push_back({"solution.glb", "model/gltf-binary", std::move(glb)});
  files.push_back({"report.json", "application/json", report_text});
  const fs::path png = solution / "render.png";
  if (fs::is_regular_file(png, ec)) files.push_back({"render.png", "image/png", csv::read_file(png.string(), "image")});
  return files;
}

void write_viewer_page(const std::vector<ViewerFile>& files, const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());
  for (const ViewerFile& f : files) {
    const std::filesystem::path path = out / f.name;
    std::ofstream o(path, std::ios::binary);
    o.write(f.bytes.data(), static_cast<std::streamsize>(f.bytes.size()));
    if (!o) throw std::runtime_error("cannot write " + path.string());
  }
}

} // namespace penumbra
