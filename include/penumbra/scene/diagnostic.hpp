#pragma once
// Bad input is the user's (STYLE.md, channel 1): every problem found in a scene file becomes a
// Diagnostic naming file, line and column. Loading collects them all, so that `penumbra check`
// can list every problem at once; InputError carries them out of the library to the CLI.

#include <stdexcept>
#include <string>
#include <vector>

namespace penumbra {

struct FileLoc {
  std::string file;
  int line = 0;   ///< 1-based; 0 when the problem concerns the whole file
  int column = 0; ///< 1-based; 0 when unknown
};

enum class Severity { warning, error };

struct Diagnostic {
  Severity severity = Severity::error;
  std::string code; ///< stable identifier, e.g. "index_out_of_range" (docs/user-guide.md lists them)
  FileLoc loc;
  std::string message;
};

/// "file:line:column: error: message [code]", the form compilers use, so editors can jump to it.
std::string format(const Diagnostic& d);

/// Thrown by the library for bad input; caught once in the CLI, printed, exit code 2.
class InputError : public std::runtime_error {
public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  InputError(FileLoc loc, std::string code, std::string message);
  const std::vector<Diagnostic>& diagnostics() const { return m_diagnostics; }

private:
  std::vector<Diagnostic> m_diagnostics;
};

} // namespace penumbra
