#pragma once
// The web viewer of a solution (`penumbra view`, DESIGN.md sec. 5): a static page (three.js,
// bundled at build time from npm and compiled into the program) that shows solution.glb with orbit
// and walk controls, the mesh by hierarchy level and the report's figures, and a small HTTP server
// for it on the loopback interface.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra {

/// Whether the page's script was bundled into this build (the build needs npm; see
/// PENUMBRA_WEB_VIEWER in the top-level CMakeLists.txt).
bool web_viewer_built();

/// The files of a viewer page, by name: index.html, penumbra-viewer.js (three.js and the viewer),
/// solution.js (the solution itself: report.json and solution.glb as base64, so that the page
/// also works opened from the file system), and copies of solution.glb, report.json and
/// render.png (when the solution has it).
struct ViewerFile {
  std::string name;
  std::string content_type;
  std::string bytes;
};

/// The page for solution directory `solution` (written by `penumbra solve`). Throws InputError
/// naming the file when the directory, solution.glb or report.json is missing, report.json is not
/// a JSON object, or solution.glb is not a binary glTF 2.0 file of the length its header states.
std::vector<ViewerFile> viewer_page(const std::filesystem::path& solution);

/// Write the files into `out` (created if missing). Throws std::runtime_error naming a file that
/// cannot be written.
void write_viewer_page(const std::vector<ViewerFile>& files, const std::filesystem::path& out);

/// Serve `files` over HTTP/1.1 on 127.0.0.1:port (0: a free port chosen by the system), GET and
/// HEAD only, "/" being index.html; any other path is 404. Calls on_listening(port) once the socket
/// listens, then serves until the process ends (a connection a thread). Throws InputError when the
/// port cannot be bound (in use, or privileged).
[[noreturn]] void serve_viewer_page(std::vector<ViewerFile> files, std::uint16_t port,
                                    const std::function<void(std::uint16_t)>& on_listening);

namespace internal {
/// RFC 4648 base64 with padding.
std::string base64(std::string_view bytes);
/// The page's embedded files, index.html and the bundled script (empty when not built).
std::string_view viewer_index_html();
std::string_view viewer_script();
} // namespace internal

} // namespace penumbra
