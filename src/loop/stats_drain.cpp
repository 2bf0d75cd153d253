#include "loop/stats_drain.hpp"

#include <thread>

namespace jointd {

StatsDrain::StatsDrain(const std::vector<double>& theta_max_rad, std::size_t max_per_tick)
    : max_per_tick_(max_per_tick) {
  stats_.tracking.resize(theta_max_rad.size());
  stats_.theta_max_rad = theta_max_rad;
}

StatsDrain::Hold::Hold(const StatsDrain& drain) : drain_(drain) {
  while (drain_.busy_.exchange(true, std::memory_order_acquire)) std::this_thread::yield();
  drain_.ring_.drain([this](const LoopTickRecord& r) noexcept { drain_.apply(r); });
}

StatsDrain::Hold::~Hold() { drain_.busy_.store(false, std::memory_order_release); }

void StatsDrain::apply(const LoopTickRecord& r) const noexcept {
  LoopStats& st = stats_;
  st.ticks_unrecorded += r.unrecorded;
  st.telemetry_dropped += r.telemetry_dropped;
  st.events_dropped += r.events_dropped;
  st.minor_faults_in_loop += r.minor_faults;
  if (!r.tick) return;
  ++st.cycles;
  if (r.overran) ++st.overruns;
  st.missed_periods += static_cast<std::uint64_t>(r.missed_periods);
  if (r.io_problem) ++st.io_problem_ticks;
  st.saturated_ticks += r.saturated;
  st.wake_latency.add(std::chrono::nanoseconds(r.wake_latency_ns));
  st.compute.add(std::chrono::nanoseconds(r.compute_ns));
  for (std::size_t j = 0; j < st.tracking.size(); ++j)
    if (r.tracked & (1u << j)) st.tracking[j].add(r.error_rad[j]);
}

std::size_t StatsDrain::account(LoopTickRecord& record) noexcept {
  record.unrecorded = unrecorded_;
  if (ring_.try_push(record))
    unrecorded_ = 0;
  else if (record.tick)
    ++unrecorded_;
  record = LoopTickRecord{};
  if (busy_.exchange(true, std::memory_order_acquire)) return 0;  // a reader has them: it drains
  std::size_t applied = 0;
  while (applied < max_per_tick_) {
    const std::optional<LoopTickRecord> r = ring_.try_pop();
    if (!r) break;
    apply(*r);
    ++applied;
  }
  busy_.store(false, std::memory_order_release);
  return applied;
}

}  // namespace jointd
