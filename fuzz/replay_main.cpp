// Replay driver: feeds corpus files to a fuzz target's LLVMFuzzerTestOneInput without libFuzzer, so
// that any compiler's build runs every corpus as an ordinary test (STYLE.md "Tests"). Linked with
// each target's object file as replay_<target>.
//
//   replay_<target> [--max-input-seconds S] [--export DIR] PATH...
//
// PATH is a file or a folder (every regular file below it, in sorted order). A target that defines
// penumbra_fuzz_input_from_file() turns each file into its input format; --export writes those
// inputs to DIR instead of running them (run_campaign.sh seeds libFuzzer with them). The run fails
// when a target traps (the process dies), when a path does not exist, or when one input takes longer
// than S seconds (a hang, in miniature).
#include "fuzz_support.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);
__attribute__((weak)) std::string penumbra_fuzz_input_from_file(const std::filesystem::path& path,
                                                                const std::string& bytes);

namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int usage() {
  std::cerr << "usage: replay [--max-input-seconds S] [--export DIR] PATH...\n";
  return 2;
}

} // namespace

int main(int argc, char** argv) {
  double max_input_seconds = 0;
  std::optional<fs::path> export_dir;
  std::vector<fs::path> roots;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--max-input-seconds" && i + 1 < argc)
      max_input_seconds = std::atof(argv[++i]);
    else if (a == "--export" && i + 1 < argc)
      export_dir = argv[++i];
    else if (a.starts_with("--"))
      return usage();
    else
      roots.emplace_back(a);
  }
  if (roots.empty()) return usage();

  // Collect the files, sorted within each root so runs are reproducible
  std::vector<fs::path> files;
  for (const fs::path& root : roots) {
    std::error_code ec;
    if (fs::is_regular_file(root, ec)) {
      files.push_back(root);
      continue;
    }
    if (!fs::is_directory(root, ec)) {
      std::cerr << "replay: no such file or folder: " << root << '\n';
      return 2;
    }
    std::vector<fs::path> found;
    for (const auto& entry : fs::recursive_directory_iterator(root))
      if (entry.is_regular_file()) found.push_back(entry.path());
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }

  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  if (export_dir) fs::create_directories(*export_dir);

  // Run (or export) every input, timing each
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  double slowest = 0;
  fs::path slowest_file;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path& f = files[i];
    std::string bytes = read_bytes(f);
    std::string input = penumbra_fuzz_input_from_file ? penumbra_fuzz_input_from_file(f, bytes) : bytes;
    if (export_dir) {
      std::ofstream(*export_dir / ("seed-" + std::to_string(i) + "-" + f.filename().string()), std::ios::binary)
          << input;
      continue;
    }
    std::cerr << "replay: " << f.string() << '\n'; // the last line names the culprit if the target dies
    auto t0 = Clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
    double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s > slowest) {
      slowest = s;
      slowest_file = f;
    }
  }
  double total = std::chrono::duration<double>(Clock::now() - start).count();
  if (export_dir) {
    std::cout << "replay: exported " << files.size() << " inputs to " << export_dir->string() << '\n';
    return 0;
  }
  std::cout << "replay: " << files.size() << " inputs in " << total << " s; slowest " << slowest << " s ("
            << slowest_file.string() << ")\n";
  if (max_input_seconds > 0 && slowest > max_input_seconds) {
    std::cout << "replay: FAILED: an input took more than " << max_input_seconds << " s\n";
    return 1;
  }
  return 0;
}
