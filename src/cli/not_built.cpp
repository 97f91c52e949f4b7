// Subcommands whose modules have not landed yet: their options are declared as DESIGN.md sec. 5
// fixes them, so --help is already true, and running them says what is missing (exit 2).
#include "commands.hpp"

#include <iostream>

namespace penumbra::cli {

int not_built(const char* what, const char* issue) {
  std::cerr << "penumbra " << what << ": not built yet (" << issue << ")\n";
  return bad_input;
}

} // namespace penumbra::cli
