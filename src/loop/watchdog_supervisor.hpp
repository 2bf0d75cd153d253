#pragma once
// systemd's watchdog, fed only while the RT loop is alive. The loop bumps a Heartbeat every tick
// (real-time safe: one relaxed atomic increment). A WatchdogSupervisor thread (ordinary
// scheduling, not real-time) wakes every check_period and sends WATCHDOG=1 only if the heartbeat
// advanced since its previous check. A stalled loop therefore stops the pings, and systemd
// (WatchdogSec=) kills the service — and does not restart it (Restart=no in
// systemd/jointd.service: a restart would enable the arm unasked); the drives' own
// communication-loss reaction stops the joints. The supervisor reports the stall meanwhile.
// Pings resume as soon as the heartbeat advances again.
//
// Choose check_period as half the notifier's watchdog_interval(), and start the supervisor
// after the loop is running: until the first tick the heartbeat does not advance.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stop_token>
#include <thread>

#include "loop/sd_notify.hpp"

namespace jointd {

class Heartbeat {
 public:
  /// The RT loop, once per tick. Real-time safe, lock-free.
  void beat() noexcept { count_.fetch_add(1, std::memory_order_relaxed); }
  /// Beats so far. Any thread.
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }

 private:
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  std::atomic<std::uint64_t> count_{0};
};

class WatchdogSupervisor {
 public:
  /// Called on the supervisor's thread when a check finds that the heartbeat stopped (once per
  /// stall, not at every check). Must not throw.
  using StallHandler = std::function<void()>;

  /// Starts the supervisor's thread. notifier and heartbeat must outlive the supervisor.
  /// Throws std::invalid_argument unless check_period > 0; std::system_error.
  WatchdogSupervisor(const SystemdNotifier& notifier, const Heartbeat& heartbeat, std::chrono::nanoseconds check_period,
                     StallHandler on_stall = {});
  /// Stops and joins the thread (promptly, without waiting for the next check).
  ~WatchdogSupervisor() = default;
  WatchdogSupervisor(const WatchdogSupervisor&) = delete;
  WatchdogSupervisor& operator=(const WatchdogSupervisor&) = delete;

  /// Whether the last check found the heartbeat where the check before had left it.
  bool stalled() const noexcept { return stalled_.load(std::memory_order_acquire); }

 private:
  void run(std::stop_token stop);

  const SystemdNotifier& notifier_;
  const Heartbeat& heartbeat_;
  std::chrono::nanoseconds check_period_;
  StallHandler on_stall_;
  std::atomic<bool> stalled_{false};
  std::mutex mutex_;                  // only for sleeping on wake_
  std::condition_variable_any wake_;  // signalled by a stop request
  std::jthread thread_;               // last: starts once everything above is initialised
};

}  // namespace jointd
