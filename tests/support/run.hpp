#pragma once
// Running the penumbra CLI from tests: exit status, stdout and stderr.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "build_kind.hpp"

namespace penumbra::test {

struct RunResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `s` quoted for /bin/sh, whatever bytes it holds.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Run the shell command `cmd` (quoted by the caller) and capture everything. A run that takes more
/// than a minute (three under the sanitizers, which run the optimised code 20-40 times slower and
/// share the cores with parallel ctest) is killed (status 124), so a hang fails the test instead of
/// the suite.
inline RunResult run_shell(const std::string& cmd) {
  static int counter = 0;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("penumbra-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string tag = std::to_string(counter++);
  std::filesystem::path out = dir / ("out" + tag), err = dir / ("err" + tag);
  const char* limit = sanitized_build ? "timeout 180 " : "timeout 60 ";
  std::string line = limit + cmd + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  int raw = std::system(line.c_str());
  RunResult r;
  r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// Run `penumbra ARGS` (ARGS already shell-quoted by the caller), as run_shell does.
inline RunResult run_cli(const std::string& args) { return run_shell(shell_quote(PENUMBRA_BINARY) + " " + args); }

inline std::string source_path(const std::string& rel) { return std::string(PENUMBRA_SOURCE_DIR) + "/" + rel; }

} // namespace penumbra::test
