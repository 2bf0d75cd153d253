// Not Google Benchmark: the worst tick's statistics work after a reader held the statistics
// (loop/stats_drain.hpp). A reader thread holds them while the ring fills (4096 ticks of six
// joints), lets go, and each following account() — what the RT thread does once per tick — is
// timed until the backlog is applied: applying it all in one tick, as without a cap, against the
// cap per tick. Prints the ticks the backlog took, the worst and the median account() among them
// (the worst includes any preemption of this thread), and an ordinary tick's (median).
// Run: build/bench/bench_stats_drain (docs/performance.md, "The statistics drain").

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "loop/stats_drain.hpp"
#include "util/monotonic_clock.hpp"

namespace {

using jointd::LoopTickRecord;
using jointd::MonotonicClock;
using jointd::StatsDrain;

LoopTickRecord record(std::size_t k) {
  LoopTickRecord r;
  r.tick = true;
  r.wake_latency_ns = static_cast<std::int64_t>(20'000 + k % 7'000);
  r.compute_ns = static_cast<std::int64_t>(40'000 + k % 13'000);
  r.tracked = 0x3f;
  for (std::size_t j = 0; j < 6; ++j) r.error_rad[j] = 1e-4 * static_cast<double>((k + j) % 100);
  return r;
}

struct Figures {
  double worst_us = 0;
  double median_us = 0;  // of the ticks that applied the backlog
  double ordinary_us = 0;
  std::size_t drain_ticks = 0;
};

Figures measure(std::size_t max_per_tick) {
  StatsDrain drain(std::vector<double>(6, 1.0), max_per_tick);
  std::size_t k = 0;
  for (; k < 1000; ++k) {  // warm: every bin touched once
    LoopTickRecord r = record(k);
    drain.account(r);
  }
  Figures f;
  std::vector<double> ordinary_us;
  for (int i = 0; i < 1000; ++i, ++k) {
    LoopTickRecord r = record(k);
    const auto t0 = MonotonicClock::now();
    drain.account(r);
    ordinary_us.push_back(std::chrono::duration<double, std::micro>(MonotonicClock::now() - t0).count());
  }
  std::nth_element(ordinary_us.begin(), ordinary_us.begin() + 500, ordinary_us.end());
  f.ordinary_us = ordinary_us[500];
  std::atomic<bool> holding{false}, release{false};
  std::thread reader([&] {
    drain.read([&](const jointd::LoopStats&) {
      holding = true;
      while (!release) std::this_thread::yield();
    });
  });
  while (!holding) std::this_thread::yield();
  for (std::size_t i = 0; i + 1 < StatsDrain::kRingRecords; ++i, ++k) {
    LoopTickRecord r = record(k);
    drain.account(r);
  }
  release = true;
  reader.join();
  std::size_t pending = StatsDrain::kRingRecords - 1;
  std::vector<double> drain_us;
  while (pending > 0) {
    LoopTickRecord r = record(k++);
    const auto t0 = MonotonicClock::now();
    const std::size_t applied = drain.account(r);
    const double us = std::chrono::duration<double, std::micro>(MonotonicClock::now() - t0).count();
    f.worst_us = std::max(f.worst_us, us);
    drain_us.push_back(us);
    pending = pending + 1 - std::min(pending + 1, applied);
    ++f.drain_ticks;
  }
  std::sort(drain_us.begin(), drain_us.end());
  f.median_us = drain_us[drain_us.size() / 2];
  return f;
}

void report(const char* what, std::size_t max_per_tick) {
  constexpr int kRepeats = 20;
  Figures worst;
  std::vector<double> ordinary, median;
  for (int i = 0; i < kRepeats; ++i) {
    const Figures f = measure(max_per_tick);
    worst.worst_us = std::max(worst.worst_us, f.worst_us);
    worst.drain_ticks = std::max(worst.drain_ticks, f.drain_ticks);
    ordinary.push_back(f.ordinary_us);
    median.push_back(f.median_us);
  }
  std::sort(ordinary.begin(), ordinary.end());
  std::sort(median.begin(), median.end());
  std::printf(
      "%-34s backlog applied in %4zu ticks: worst account() %6.1f us, median %6.2f us; ordinary tick %5.2f us\n", what,
      worst.drain_ticks, worst.worst_us, median[median.size() / 2], ordinary[ordinary.size() / 2]);
}

}  // namespace

int main() {
  std::printf("after a reader held the statistics for %zu ticks (6 joints), worst of 20 runs:\n",
              StatsDrain::kRingRecords - 1);
  report("the whole backlog in one tick", StatsDrain::kRingRecords);
  report("capped (kMaxAppliedPerTick = 64)", StatsDrain::kMaxAppliedPerTick);
  return 0;
}
