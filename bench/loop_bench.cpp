// Per-tick costs of the loop's building blocks: a telemetry record through the SPSC ring, one
// latency sample into the histogram, and the loop's snapshot into its seqlock.

#include <benchmark/benchmark.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <thread>

#include "loop/arm_tick.hpp"
#include "loop/latency_stats.hpp"
#include "loop/seqlock.hpp"
#include "loop/spsc_ring.hpp"

namespace jointd {
namespace {

// About the size of a per-tick telemetry sample of a few joints.
struct Record {
  std::uint64_t tick;
  std::array<double, 24> values;
};

// Push then pop on one thread: the ring's own cost, with its indices in this core's cache.
void BM_SpscRingPushPop(benchmark::State& state) {
  SpscRing<Record> ring(1024);
  Record record{};
  for (auto _ : state) {
    ++record.tick;
    benchmark::DoNotOptimize(ring.try_push(record));
    auto popped = ring.try_pop();
    benchmark::DoNotOptimize(popped);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SpscRingPushPop);

// The producer's side with a consumer draining on another thread: what try_push costs the RT
// loop when the cache lines move between cores. Counts the pushes refused because the ring was full.
void BM_SpscRingPushAcrossThreads(benchmark::State& state) {
  SpscRing<Record> ring(1024);
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    while (!done.load(std::memory_order_relaxed)) ring.drain([](const Record& r) { benchmark::DoNotOptimize(r); });
  });
  Record record{};
  std::int64_t full = 0;
  for (auto _ : state) {
    ++record.tick;
    if (!ring.try_push(record)) ++full;
  }
  done = true;
  consumer.join();
  state.counters["full"] = static_cast<double>(full);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SpscRingPushAcrossThreads);

void BM_LatencyStatsAdd(benchmark::State& state) {
  LatencyStats stats(std::chrono::microseconds{1}, 1000);
  std::int64_t latency_ns = 0;
  for (auto _ : state) {
    // Spread over the bins and into the overflow bin, as real latencies are.
    latency_ns = (latency_ns + 7919) % 1'200'000;
    stats.add(std::chrono::nanoseconds{latency_ns});
  }
  benchmark::DoNotOptimize(stats.count());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LatencyStatsAdd);

// The snapshot the loop publishes every tick (ControlLoop::publish_snapshot: Seqlock::publish of
// a LoopSnapshot), with its drives' states (kMaxJoints hal::DriveState) and without them: the
// same bytes up to its `drives` array. Each tick's value differs (its first word), as the loop's.
struct SnapshotWithoutDrives {
  std::array<std::byte, offsetof(LoopSnapshot, drives)> bytes{};
};

template <typename Snapshot>
void BM_PublishSnapshot(benchmark::State& state) {
  Seqlock<Snapshot> published;
  Snapshot s{};
  std::uint64_t tick = 0;
  for (auto _ : state) {
    ++tick;
    std::memcpy(static_cast<void*>(&s), &tick, sizeof tick);
    published.publish(s);
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(sizeof(Snapshot));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(BM_PublishSnapshot, LoopSnapshot)->Name("BM_PublishSnapshot/with_drives");
BENCHMARK_TEMPLATE(BM_PublishSnapshot, SnapshotWithoutDrives)->Name("BM_PublishSnapshot/without_drives");

}  // namespace
}  // namespace jointd
