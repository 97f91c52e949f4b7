#pragma once
// Options shared by the benchmarks of `penumbra bench`, and one entry point per benchmark.

#include "penumbra/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace penumbra::cli {

struct BenchOptions {
  std::string name;
  std::string out = "bench-out";
  std::string scene; ///< empty: the embedded Cornell box
  std::string copies = "1,2,4"; ///< bench skeleton: how many furnished rooms, comma-separated
  int points = 200;
  std::uint64_t seed = 1;
  bool json = false;
  bool quiet = false; ///< no progress on stderr
};

/// The scenes a bench runs on: the Cornell box and the furnished room, or the one --scene names.
std::vector<std::pair<std::string, Scene>> bench_scenes(const BenchOptions& options);

/// The skeleton's sign tests on a scene's own queries (orientation, Plücker side, tangency, signs
/// in Q(√r)): ns per call exact, filtered and in double, the share the filter left to the exact
/// test, and how often double is wrong. Returns an exit code.
int bench_predicates(const BenchOptions& options);

/// Fig. 10 of the paper on this machine: exact form factors (view + contour, and from a stored
/// view) against jittered shadow rays, and double against MPFR. Returns an exit code.
int bench_ff(const BenchOptions& options);

/// The solver's view updates (paper sec. 5.3): the view from a complete blocker list against the
/// Boolean reference, the skeleton point view and shadow rays; the stored form factor. Returns an exit code.
int bench_views(const BenchOptions& options);

/// The hsa91 solve of the scene (default: the Cornell box) with and without exact shaft culling:
/// time, links, elements, rays, peak memory. Returns an exit code.
int bench_solve(const BenchOptions& options);

/// Insertion throughput (points/s, segments/s) and memory per leaf triangle of the hierarchical
/// triangulation (paper sec. 3.1). Returns an exit code.
int bench_mesh(const BenchOptions& options);

/// The Visibility Skeleton (nodes, vertex links, checker) over the furnished room replicated
/// `options.copies` times: time, memory, violations. Returns an exit code.
int bench_skeleton(const BenchOptions& options);

/// Bytes of heap in use (glibc's mallinfo2, or the sanitizer's count under ASan).
std::size_t heap_in_use();

/// Runs build() and returns how much the heap grew meanwhile (negative if it shrank).
template <class Build>
long heap_growth(Build&& build) {
  const std::size_t before = heap_in_use();
  build();
  return static_cast<long>(heap_in_use()) - static_cast<long>(before);
}

} // namespace penumbra::cli
