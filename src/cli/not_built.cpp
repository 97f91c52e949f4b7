// Subcommands whose modules have not landed yet: their options are declared as DESIGN.md sec. 5
// fixes them, so --help is already true, and running them says what is missing (exit 2).
#include "commands.hpp"

#include <iostream>

namespace penumbra::cli {

int not_built(const char* what, const char* issue) {
  std::cerr << "penumbra " << what << ": not built yet (" << issue << ")\n";
  return bad_input;
}

void register_skeleton(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("skeleton", "Build the Visibility Skeleton; counts nodes, arcs, degeneracies");
  static struct {
    std::string scene;
    bool json = false, check = false;
  } options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "OBJ scene file")->required();
  cmd->add_flag("--json", opts->json, "Machine-readable output");
  cmd->add_flag("--check", opts->check, "Run the consistency checker (exit 3 on a violation)");
  cmd->callback([&outcome] { outcome.code = not_built("skeleton", "issue 6: the exact Visibility Skeleton"); });
}

} // namespace penumbra::cli
