#pragma once
// The Cornell box solved by hsa91 with coarse elements and tiny images (about a second), for the
// tests of what `solve` writes and of the commands that read a solution folder.

#include "support/run.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

namespace penumbra::test {

/// Solve into a fresh folder of the temporary directory named after `name` and this process.
inline std::filesystem::path solve_cornell_coarse(const std::string& name) {
  namespace fs = std::filesystem;
  fs::path out = fs::temp_directory_path() / ("penumbra-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunResult r = run_cli("solve " + shell_quote(source_path("scenes/cornell_box.obj")) + " --out " +
                        shell_quote(out.string()) + " --method hsa91 --min-area 0.003 --size 16x16 --quiet");
  INFO(r.err);
  REQUIRE(r.status == 0);
  return out;
}

} // namespace penumbra::test
