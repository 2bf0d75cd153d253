#pragma once
// The hand-over of plans from one non-RT thread (the offerer: the service handler) to the RT
// loop (the taker), with every free on the offerer's side.
//
// Ownership holds by construction: a plan is, at any time, in exactly one of four places — the
// offerer's unique_ptr, the offered slot (at most one plan), the taker's active plan, or the ring
// of retired plans — and each move between them is done by the one thread that owns both ends:
//   offerer  unique_ptr → offered slot   (publish(): only if the slot is empty)
//   taker    offered slot → active, old active → retired ring   (take(): only if the ring has room)
//   offerer  retired ring → freed        (reclaim())
// Nothing is ever overwritten: a full ring makes take() wait for a later tick instead (the
// offerer frees the ring before each publish, so it holds at most the two plans retired while
// one offer() runs; see plan_handoff_test.cpp). Only the offerer turns the slot from empty to
// full and only the taker from full to empty, so a load and a store suffice on the taker's side.
//
// Memory ordering: publish() releases the plan it stores, take() acquires it; the retired ring
// (loop/spsc_ring.hpp) orders the retired plans the same way back. take() is real-time safe
// (no allocation, no free, no lock); offer(), reclaim() and reset() free and are not.

#include <atomic>
#include <cstddef>
#include <memory>

#include "loop/spsc_ring.hpp"

namespace jointd {

template <typename Plan>
class PlanHandoff {
 public:
  /// Room for `retired_capacity` (≥ 2, see above) retired plans; allocates (start-up).
  explicit PlanHandoff(std::size_t retired_capacity = 4) : retired_(retired_capacity) {}
  ~PlanHandoff() { reset(); }
  PlanHandoff(const PlanHandoff&) = delete;
  PlanHandoff& operator=(const PlanHandoff&) = delete;

  /// Offerer: frees the retired plans, then publishes `plan` (moved from) unless one is still
  /// offered (false: `plan` stays the caller's).
  bool offer(std::unique_ptr<Plan>& plan) {
    reclaim();
    return publish(plan);
  }
  /// Offerer, offer()'s first step: frees the plans the taker has retired; returns how many.
  std::size_t reclaim() noexcept {
    return retired_.drain([](Plan* const& p) noexcept { delete p; });
  }
  /// Offerer, offer()'s second step.
  bool publish(std::unique_ptr<Plan>& plan) noexcept {
    Plan* expected = nullptr;
    if (!offered_.compare_exchange_strong(expected, plan.get(), std::memory_order_release, std::memory_order_relaxed))
      return false;
    plan.release();
    return true;
  }

  /// Taker (RT): makes the offered plan active and retires the one it replaces. False when
  /// nothing is offered, or the ring of retired plans is full (the plan stays offered).
  bool take() noexcept {
    Plan* next = offered_.load(std::memory_order_acquire);
    if (!next) return false;
    if (active_ && !retired_.try_push(active_)) return false;
    active_ = next;
    offered_.store(nullptr, std::memory_order_release);
    return true;
  }
  /// Taker: the active plan, null before the first take().
  Plan* active() const noexcept { return active_; }

  /// Neither side running: frees every plan (offered, active, retired).
  void reset() noexcept {
    reclaim();
    delete offered_.exchange(nullptr, std::memory_order_acq_rel);
    delete active_;
    active_ = nullptr;
  }

 private:
  std::atomic<Plan*> offered_{nullptr};
  Plan* active_ = nullptr;
  SpscRing<Plan*> retired_;
};

}  // namespace jointd
