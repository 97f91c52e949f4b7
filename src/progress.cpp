#include "penumbra/progress.hpp"

#include <cmath>
#include <cstdio>

namespace penumbra {

namespace {

constexpr std::int64_t second_ns = 1'000'000'000;

std::string seconds_text(double s) {
  char buf[32];
  if (s < 10)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 600)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  return buf;
}

} // namespace

PhaseProgress::PhaseProgress(const ProgressSink* sink, std::string phase, std::size_t total, std::string what,
                             double total_work)
    : m_sink(sink && *sink ? sink : nullptr), m_phase(std::move(phase)), m_what(std::move(what)), m_total(total),
      m_total_work(total_work > 0 ? total_work : static_cast<double>(total)), m_start(Clock::now()),
      m_next_ns(second_ns) {}

PhaseProgress::~PhaseProgress() {
  if (!m_sink || !m_printed) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
  (*m_sink)(m_phase + ": " + std::to_string(m_done.load()) + " / " + std::to_string(m_total) + " " + m_what +
            ", done in " + seconds_text(elapsed));
}

void PhaseProgress::advance(std::size_t n, double work) {
  if (!m_sink) return;
  const std::size_t done = m_done.fetch_add(n) + n;
  const double work_done =
      m_work_done.fetch_add(work < 0 ? static_cast<double>(n) : work) + (work < 0 ? static_cast<double>(n) : work);
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - m_start).count();
  std::int64_t due = m_next_ns.load();
  if (now < due || !m_next_ns.compare_exchange_strong(due, now + second_ns)) return;
  std::lock_guard<std::mutex> lock(m_print);
  m_printed = true;
  (*m_sink)(line(m_phase, done, m_total, m_what, static_cast<double>(now) / second_ns, work_done, m_total_work));
}

std::string PhaseProgress::line(const std::string& phase, std::size_t done, std::size_t total, const std::string& what,
                                double elapsed, double work_done, double total_work) {
  std::string out =
      phase + ": " + std::to_string(done) + " / " + std::to_string(total) + " " + what + ", " + seconds_text(elapsed);
  if (work_done < 0) work_done = static_cast<double>(done);
  if (total_work < 0) total_work = static_cast<double>(total);
  if (done > 0 && done < total && work_done > 0 && work_done < total_work)
    out += ", about " + seconds_text(elapsed * (total_work - work_done) / work_done) + " left";
  return out;
}

} // namespace penumbra
