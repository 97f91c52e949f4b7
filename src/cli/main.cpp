// penumbra: the command-line program (DESIGN.md sec. 5).
#include "commands.hpp"

#include "penumbra/scene/diagnostic.hpp"

#include <exception>
#include <filesystem>
#include <iostream>

#ifndef PENUMBRA_VERSION
#define PENUMBRA_VERSION "unknown"
#endif

namespace penumbra::cli {
void bad_option(const std::string& command, const std::string& option, const std::string& message) {
  throw InputError(FileLoc{"penumbra " + command, 0, 0}, "bad_option", option + ": " + message);
}

void make_output_folder(const std::string& command, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder, ec))
    bad_option(command, "--out", "cannot create the folder '" + folder + "'" + (ec ? ": " + ec.message() : std::string()));
}
} // namespace penumbra::cli

int main(int argc, char** argv) {
  using namespace penumbra::cli;
  CLI::App app{"penumbra: reference-quality hierarchical radiosity with exact global visibility\n"
               "(Durand, Drettakis, Puech: Fast and Accurate Hierarchical Radiosity Using Global Visibility)",
               "penumbra"};
  app.set_version_flag("--version", std::string("penumbra ") + PENUMBRA_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 internal error, 2 bad input or usage, 3 a --check found an inconsistency, 4 "
             "compare --tolerance exceeded.");
  Outcome outcome;
  register_check(app, outcome);
  register_solve(app, outcome);
  register_ff(app, outcome);
  register_skeleton(app, outcome);
  register_events(app, outcome);
  register_bench(app, outcome);
  register_export_reference(app, outcome);
  register_compare(app, outcome);
  register_reference(app, outcome);
  register_view(app, outcome);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return bad_input;
  } catch (const penumbra::InputError& e) {
    for (const penumbra::Diagnostic& d : e.diagnostics()) std::cerr << penumbra::format(d) << '\n';
    return bad_input;
  } catch (const std::exception& e) {
    std::cerr << "penumbra: internal error: " << e.what() << '\n';
    return internal_error;
  }
  return outcome.code;
}
