#pragma once
// Progress of long phases, one line at a time on a sink (stderr in the CLI): the phase, the items
// done of its total, the seconds elapsed and an estimate of what remains. A phase shorter than a
// second says nothing; a longer one says at most one line a second, and a closing line. Thread-safe:
// workers advance the count, whichever holds the clock's turn prints.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace penumbra {

/// Where progress lines go; empty: nowhere.
using ProgressSink = std::function<void(const std::string&)>;

class PhaseProgress {
public:
  /// `what` names the items ("edges", "vertices"). A null or empty sink makes every call a no-op.
  /// `total_work`: the items' summed cost in any unit, when they differ (0: one unit each), from
  /// which the estimate is made.
  PhaseProgress(const ProgressSink* sink, std::string phase, std::size_t total, std::string what,
                double total_work = 0);
  ~PhaseProgress();
  PhaseProgress(const PhaseProgress&) = delete;
  PhaseProgress& operator=(const PhaseProgress&) = delete;

  /// n more items done, of cost `work` (-1: n units); prints when a second has passed since the
  /// phase began or the last line.
  void advance(std::size_t n = 1, double work = -1);

  /// The line for `done` items after `elapsed` seconds: "nodes e4: 412 / 809 edges, 12.3 s,
  /// about 11 s left". The estimate assumes the work left goes at the rate so far: `work_done` of
  /// `total_work` (by default, the items).
  static std::string line(const std::string& phase, std::size_t done, std::size_t total, const std::string& what,
                          double elapsed, double work_done = -1, double total_work = -1);

private:
  using Clock = std::chrono::steady_clock;
  const ProgressSink* m_sink;
  std::string m_phase, m_what;
  std::size_t m_total;
  double m_total_work;
  Clock::time_point m_start;
  std::atomic<std::size_t> m_done{0};
  std::atomic<double> m_work_done{0};
  std::atomic<std::int64_t> m_next_ns{0}; ///< when the next line is due, in ns after m_start
  std::mutex m_print;
  bool m_printed = false;
};

} // namespace penumbra
