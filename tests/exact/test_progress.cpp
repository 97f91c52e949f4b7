#include "penumbra/parallel.hpp"
#include "penumbra/progress.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <mutex>
#include <thread>

using namespace penumbra;

TEST_CASE("progress lines: done of total, elapsed and the estimate from the rate so far", "[progress]") {
  // 412 of 809 after 12.3 s: 397 left at 12.3 / 412 s each is 11.85 s
  CHECK(PhaseProgress::line("nodes e4", 412, 809, "edges", 12.3) == "nodes e4: 412 / 809 edges, 12 s, about 12 s left");
  CHECK(PhaseProgress::line("arcs", 1, 4, "supports", 2.0) == "arcs: 1 / 4 supports, 2.0 s, about 6.0 s left");
  // Nothing done yet, or all done: no estimate
  CHECK(PhaseProgress::line("arcs", 0, 4, "supports", 1.5) == "arcs: 0 / 4 supports, 1.5 s");
  CHECK(PhaseProgress::line("arcs", 4, 4, "supports", 700) == "arcs: 4 / 4 supports, 12 min");
  // Items of unequal cost: 1 of 4 items done, but 6 of 10 units of work, in 3 s: 2 s left
  CHECK(PhaseProgress::line("nodes e4", 1, 4, "edges", 3.0, 6, 10) == "nodes e4: 1 / 4 edges, 3.0 s, about 2.0 s left");
}

TEST_CASE("progress: a phase under a second says nothing, a longer one says when it ends", "[progress]") {
  std::mutex m;
  std::vector<std::string> lines;
  ProgressSink sink = [&](const std::string& l) {
    std::lock_guard<std::mutex> lock(m);
    lines.push_back(l);
  };
  {
    PhaseProgress quick(&sink, "quick", 1000, "items");
    parallel_for(1000, 2, [&](std::size_t, unsigned) { quick.advance(); });
  }
  CHECK(lines.empty());
  {
    PhaseProgress slow(&sink, "slow", 3, "items");
    slow.advance();
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    slow.advance(); // more than a second in: one line
    slow.advance(); // less than a second after that line: none
  }
  REQUIRE(lines.size() == 2);
  CHECK(lines[0].rfind("slow: 2 / 3 items, 1.", 0) == 0);
  CHECK(lines[0].find("left") != std::string::npos);
  CHECK(lines[1].rfind("slow: 3 / 3 items, done in 1.", 0) == 0);
  // No sink, or an empty one: silent
  ProgressSink none;
  PhaseProgress a(nullptr, "a", 1, "x"), b(&none, "b", 1, "x");
  a.advance();
  b.advance();
}
