#pragma once
// Work spread over threads, the one way penumbra runs in parallel (node finding, views, gathering,
// rendering, path tracing). Results are the same whatever the thread count when work(i, ...)
// writes only what belongs to item i, and what it adds to its worker's accumulator combines in
// any order (integer counts, maxima).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace penumbra {

/// The thread count an option asks for: 0 is one per core, anything else itself.
inline unsigned resolve_threads(unsigned requested) {
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

/// Call work(i, worker) once for every i in [0, n), on min(threads, n) workers (the calling thread
/// is worker 0; at least one worker), each taking the next index in turn. `worker` lies in
/// [0, threads), so work may add to a per-worker accumulator. When a worker finishes, done(worker)
/// runs on its thread (for per-thread caches, MPFR's constants say). The first exception thrown is
/// rethrown here after every worker has stopped; the others stop at their next index.
template <class Work, class Done>
void parallel_for(std::size_t n, unsigned threads, Work&& work, Done&& done) {
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(std::max(1u, threads), n));
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto run = [&](unsigned worker) {
    try {
      for (std::size_t i; (i = next.fetch_add(1)) < n;) work(i, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n;
    }
    done(worker);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run, static_cast<unsigned>(w));
  run(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// The same with nothing to do when a worker finishes.
template <class Work>
void parallel_for(std::size_t n, unsigned threads, Work&& work) {
  parallel_for(n, threads, std::forward<Work>(work), [](unsigned) {});
}

} // namespace penumbra
