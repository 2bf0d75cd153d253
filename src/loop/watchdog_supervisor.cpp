#include "loop/watchdog_supervisor.hpp"

#include <stdexcept>
#include <utility>

namespace jointd {

namespace {
std::chrono::nanoseconds positive(std::chrono::nanoseconds check_period) {
  if (check_period <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("watchdog check period must be positive");
  return check_period;
}
}  // namespace

WatchdogSupervisor::WatchdogSupervisor(const SystemdNotifier& notifier, const Heartbeat& heartbeat,
                                       std::chrono::nanoseconds check_period, StallHandler on_stall)
    : notifier_(notifier),
      heartbeat_(heartbeat),
      check_period_(positive(check_period)),
      on_stall_(std::move(on_stall)),
      thread_([this](std::stop_token stop) { run(std::move(stop)); }) {}

void WatchdogSupervisor::run(std::stop_token stop) {
  std::uint64_t last_count = heartbeat_.count();
  auto next_check = std::chrono::steady_clock::now() + check_period_;
  std::unique_lock lock(mutex_);
  for (;;) {
    // Sleeps until next_check; a stop request ends the wait at once.
    wake_.wait_until(lock, stop, next_check, [] { return false; });
    if (stop.stop_requested()) return;
    next_check += check_period_;
    const std::uint64_t count = heartbeat_.count();
    if (count != last_count) {
      stalled_.store(false, std::memory_order_release);
      notifier_.watchdog();
    } else if (!stalled_.exchange(true, std::memory_order_acq_rel) && on_stall_) {
      on_stall_();
    }
    last_count = count;
  }
}

}  // namespace jointd
