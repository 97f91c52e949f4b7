// The viewer page's files, compiled into the program so that `penumbra view` needs nothing beside
// it: index.html from the sources, and the bundle esbuild makes of three.js and src/viewer/main.js
// at build time (PENUMBRA_VIEWER_SCRIPT, its path; absent when the build has no npm).
#include "penumbra/io/web_viewer.hpp"

#if defined(PENUMBRA_VIEWER_INDEX) && defined(PENUMBRA_VIEWER_SCRIPT)
// .incbin keeps the files out of the compiler's front end (a 640 kB array initialiser is slow)
__asm__(".section .rodata\n"
        ".balign 16\n"
        "penumbra_viewer_index_begin:\n"
        ".incbin \"" PENUMBRA_VIEWER_INDEX "\"\n"
        "penumbra_viewer_index_end:\n"
        ".balign 16\n"
        "penumbra_viewer_script_begin:\n"
        ".incbin \"" PENUMBRA_VIEWER_SCRIPT "\"\n"
        "penumbra_viewer_script_end:\n"
        ".previous\n");
extern "C" const char penumbra_viewer_index_begin[], penumbra_viewer_index_end[];
extern "C" const char penumbra_viewer_script_begin[], penumbra_viewer_script_end[];

namespace penumbra::internal {
std::string_view viewer_index_html() {
  return {penumbra_viewer_index_begin,
          static_cast<std::size_t>(penumbra_viewer_index_end - penumbra_viewer_index_begin)};
}
std::string_view viewer_script() {
  return {penumbra_viewer_script_begin,
          static_cast<std::size_t>(penumbra_viewer_script_end - penumbra_viewer_script_begin)};
}
} // namespace penumbra::internal
#else
namespace penumbra::internal {
std::string_view viewer_index_html() { return {}; }
std::string_view viewer_script() { return {}; }
} // namespace penumbra::internal
#endif
