#pragma once
// jointd's own heartbeat as an NMT master (CiA 301): [0x05] (operational) on 0x700 + the master's
// node-ID, every period, from a thread of its own, so that each drive's consumer entry (0x1016)
// notices when jointd dies — SIGKILL included: the thread dies with the process, the heartbeat
// stops, and after the consumer time the drive does what 0x6007 says (docs/drives.md).
//
// The heartbeat follows the loop: once told to follow() a tick counter (the master's SYNCs sent,
// which the real-time loop advances every tick and the lifecycle code while it enables and
// stops), a heartbeat is withheld once the counter stood still for kStillPeriods periods in a row.
// A loop that stalls stops it: its last heartbeat goes out at most kStillPeriods periods after the
// last tick, and each drive reacts (0x6007) one consumer time after that; a loop late by less (a
// loaded host: the UML guest's ticks come up to 100 ms late) keeps it. Not following
// (configure(), after a halt, the stop), it is sent every period.
//
// Not real-time: an ordinary std::jthread at the default priority; a late heartbeat by a few ms
// is well inside the consumer time (by default 3 periods). It sends on a socket of its own (the
// master's is used by the loop thread only). Construction starts it, destruction stops it.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "hal/can/can_socket.hpp"
#include "hal/can/cob_id.hpp"

namespace jointd::can {

class HeartbeatProducer {
 public:
  /// Periods the followed counter may stand still before the heartbeat is withheld.
  static constexpr int kStillPeriods = 2;

  /// Starts sending at once, then every `period` (> 0), not following any counter.
  HeartbeatProducer(CanSocket socket, NodeId master, std::chrono::milliseconds period);
  HeartbeatProducer(const HeartbeatProducer&) = delete;
  HeartbeatProducer& operator=(const HeartbeatProducer&) = delete;
  ~HeartbeatProducer();

  /// From now on a heartbeat is withheld while `*ticks` stood still for kStillPeriods periods
  /// (counted from this call); nullptr: every period again. `ticks` outlives the
  /// following. Real-time safe (one atomic store).
  void follow(const std::atomic<std::uint64_t>* ticks) noexcept;

  /// Heartbeats sent, and sends that failed (a full queue: the bus is off or overloaded).
  std::uint64_t sent() const noexcept { return sent_.load(std::memory_order_relaxed); }
  std::uint64_t failed() const noexcept { return failed_.load(std::memory_order_relaxed); }
  /// Periods without a heartbeat because the followed counter had not advanced.
  std::uint64_t withheld() const noexcept { return withheld_.load(std::memory_order_relaxed); }

 private:
  void run(std::stop_token stop);

  CanSocket socket_;
  NodeId master_;
  std::chrono::milliseconds period_;
  std::atomic<const std::atomic<std::uint64_t>*> ticks_{nullptr};
  std::atomic<bool> rebase_{false};  ///< follow() was called: the next heartbeat goes out, its count is the base
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> failed_{0};
  std::atomic<std::uint64_t> withheld_{0};
  std::jthread thread_;  // last: starts after the members it uses, stops before they go
};

}  // namespace jointd::can
