#pragma once
// SYNC while no cycle of the master sends it: between the enabling cycles and the real-time
// loop's first tick, and in deactivate()'s SDO phase, so that a drive that watches SYNC (CiA 301
// 0x1006 with a SYNC consumer timeout, e.g. CANopenNode's at 1.5 × 0x1006) never sees a hole.
//
// keep() starts a thread that sends SYNC on a socket of its own (the master's is used by one
// thread at a time) every period from the given time, continuing the SYNC counter when the bus
// has one. It touches none of the master's state: what it sent is handed back by take().
//
// The hand-over to the master's cycle (Cia402Bus::begin_cycle) is take(): from then on the
// keeper only fills holes, sending a SYNC when none went out for a period since the master's last
// (note_sync()), so that a cycle from the lifecycle side (the daemon's read() of where the joints
// are after enabling) is one cycle of an unbroken schedule. release() (every write(): the loop
// commands the drives) idles it: the real-time loop alone sends SYNC, and a stalled loop sends
// none. refill() (the master's halt(): the loop's ticks may end with it) makes it fill holes again
// from the loop's last SYNC on, until the next write() or deactivate(), so that a drive's SYNC
// watch sees no hole between the halt and the stopping cycles. stop() ends the thread (not
// real-time).
//
// take(), note_sync(), release() and refill() are real-time: noexcept, allocation-free, lock-free; take()
// and release() wait out a SYNC the keeper is sending at that moment (one send: microseconds).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <thread>

#include "hal/can/can_socket.hpp"
#include "hal/joint_bus.hpp"

namespace jointd::can {

class SyncKeeper {
 public:
  /// What the keeper sent since the last take().
  struct Kept {
    std::uint64_t syncs = 0;             ///< SYNCs sent
    std::uint8_t counter = 0;            ///< the last SYNC counter sent (with a counter overflow)
    hal::Clock::time_point last_sent{};  ///< when the last of them went (valid when syncs > 0)
  };

  /// `counter_overflow` 0: SYNC without data; else the counter runs 1..overflow (CiA 301).
  /// `syncs_sent` is advanced by every SYNC sent (the master heartbeat follows it).
  SyncKeeper(CanSocket socket, std::chrono::nanoseconds period, std::uint8_t counter_overflow,
             std::atomic<std::uint64_t>& syncs_sent);
  SyncKeeper(const SyncKeeper&) = delete;
  SyncKeeper& operator=(const SyncKeeper&) = delete;
  ~SyncKeeper();

  /// Starts keeping (ends a keeper still running first): the first SYNC at `first`, then every
  /// period; `counter` is the last SYNC counter the master sent. Not real-time.
  void keep(hal::Clock::time_point first, std::uint8_t counter);
  /// The master's cycle takes the SYNC over; what the keeper sent since the last take().
  Kept take() noexcept;
  /// The SYNCs sent since the last take() or collect(), without taking over (the keeper goes on).
  std::uint64_t collect() noexcept { return kept_.exchange(0, std::memory_order_acq_rel); }
  /// The master sent a SYNC at `at` with `counter`: the keeper's next one, if any, is a period later.
  void note_sync(hal::Clock::time_point at, std::uint8_t counter) noexcept;
  /// The loop commands the drives: the keeper sends no more SYNC until the next keep().
  void release() noexcept;
  /// After a halt: fill holes again, the first a period after `last_sync` (the loop's last).
  void refill(hal::Clock::time_point last_sync) noexcept;
  /// Ends the thread; what it sent since the last take() stays for the next take(). Not real-time.
  void stop();
  /// It may send SYNC now (kept, filling holes, or sending): a SYNC from another socket of ours
  /// is then the keeper's, not another producer's. Real-time.
  bool active() const noexcept {
    const State s = state_.load(std::memory_order_acquire);
    return s == keeping || s == filling || s == sending;
  }
  /// The largest time between two SYNCs while it was running (its own and the master's it was
  /// told of), since construction: the holes it did not fill, e.g. its own wake-up latency.
  std::chrono::nanoseconds largest_gap() const noexcept {
    return std::chrono::nanoseconds{largest_gap_ns_.load(std::memory_order_relaxed)};
  }

 private:
  enum State : std::uint8_t { off, keeping, filling, sending, released };
  /// Moves from any state but `sending` to `to`; returns the state it left.
  State change(State to) noexcept;
  void record_gap(hal::Clock::time_point sent_at) noexcept;
  void run(std::stop_token stop, hal::Clock::time_point first);

  CanSocket socket_;
  const std::chrono::nanoseconds period_;
  const std::uint8_t counter_overflow_;
  std::atomic<std::uint64_t>& syncs_sent_;
  std::atomic<State> state_{off};
  std::atomic<std::uint64_t> kept_{0};            ///< SYNCs sent since the last take()
  std::atomic<std::uint8_t> counter_{0};          ///< the last counter sent, by anyone
  std::atomic<hal::Clock::rep> last_sent_ns_{0};  ///< the last SYNC sent, by anyone
  std::atomic<hal::Clock::rep> claimed_ns_{0};    ///< when take() last claimed the SYNC for the caller
  std::atomic<hal::Clock::rep> largest_gap_ns_{0};
  std::jthread thread_;
};

}  // namespace jointd::can
