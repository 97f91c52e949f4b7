#pragma once
// The subcommands of `penumbra`. Each registers its options on the app and returns nothing; its
// callback stores the exit code in the shared Outcome. No algorithm lives in src/cli/.

#include <CLI/CLI.hpp>

namespace penumbra::cli {

/// Exit codes (DESIGN.md sec. 5).
enum ExitCode : int { ok = 0, internal_error = 1, bad_input = 2, check_failed = 3, over_tolerance = 4 };

struct Outcome {
  int code = ok;
};

void register_check(CLI::App& app, Outcome& outcome);
void register_solve(CLI::App& app, Outcome& outcome);
void register_ff(CLI::App& app, Outcome& outcome);
void register_skeleton(CLI::App& app, Outcome& outcome);
void register_events(CLI::App& app, Outcome& outcome);
void register_bench(CLI::App& app, Outcome& outcome);
void register_export_reference(CLI::App& app, Outcome& outcome);
void register_compare(CLI::App& app, Outcome& outcome);
void register_reference(CLI::App& app, Outcome& outcome);
void register_view(CLI::App& app, Outcome& outcome);

/// A usage problem with an option's value, printed like a file diagnostic naming "penumbra
/// <command>": throws InputError (exit 2).
[[noreturn]] void bad_option(const std::string& command, const std::string& option, const std::string& message);

/// Create the --out folder (and its parents) before any work; one that cannot be made (a file is
/// in the way, no permission) is a usage problem of "penumbra <command>" (exit 2).
void make_output_folder(const std::string& command, const std::string& folder);

/// Help of the --two-sided flag every command that takes a scene accepts (scene/load.hpp).
inline constexpr const char* two_sided_help =
    "Add each two-sided polygon's reverse as a polygon of its own (MGF 'sides 2', the default; every OBJ face)";

/// Print "penumbra <what>: not built yet (<why>)" and return bad_input.
int not_built(const char* what, const char* issue);

} // namespace penumbra::cli
