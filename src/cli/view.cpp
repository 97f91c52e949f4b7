// penumbra view SOLUTION_DIR --out DIR [--serve PORT]: the static web viewer of a solution
// (DESIGN.md sec. 5; io/web_viewer.hpp), served on the loopback interface with --serve.
#include "commands.hpp"

#include "penumbra/io/web_viewer.hpp"

#include <iostream>
#include <optional>

namespace penumbra::cli {

namespace {

struct ViewCliOptions {
  std::string solution, out;
  std::optional<long> serve; ///< the port; 0 lets the system choose
};

int run_view(const ViewCliOptions& o) {
  if (o.serve && !(*o.serve >= 0 && *o.serve <= 65535))
    bad_option("view", "--serve", "the port must lie in [0, 65535] (0: any free port)");
  if (!web_viewer_built())
    return not_built("view", "this build has no web viewer: configure with -DPENUMBRA_WEB_VIEWER=ON, which needs npm");
  std::vector<ViewerFile> files = viewer_page(o.solution);
  make_output_folder("view", o.out);
  write_viewer_page(files, o.out);
  std::cout << "wrote " << o.out << "/index.html (open it, or serve it with --serve PORT)\n" << std::flush;
  if (!o.serve) return ok;
  serve_viewer_page(std::move(files), static_cast<std::uint16_t>(*o.serve), [&](std::uint16_t port) {
    std::cout << "serving " << o.out << " at http://127.0.0.1:" << port << "/ (Ctrl-C stops)\n" << std::flush;
  });
}

} // namespace

void register_view(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand(
      "view", "Write a web page showing a solution (three.js, no network needed); --serve serves it");
  static ViewCliOptions options;
  auto* opts = &options;
  cmd->add_option("SOLUTION_DIR", opts->solution, "The folder `penumbra solve --out` wrote")->required();
  cmd->add_option("--out", opts->out, "Folder for index.html and its files")->required();
  cmd->add_option("--serve", opts->serve,
                  "Serve the page on http://127.0.0.1:PORT/ until interrupted (0: any free port)");
  cmd->callback([&outcome, opts] { outcome.code = run_view(*opts); });
}

} // namespace penumbra::cli
