#pragma once
// The hand-over of plans from one non-RT thread (the offerer: the service handler) to the RT
// loop (the taker), with every free on the offerer's side. Plans queue: the offerer may offer up
// to `queue_capacity` plans ahead, which the taker takes one at a time, each when it chooses (the
// loop: when the plan before it has ended, so that queued moves follow without a gap).
//
// Ownership holds by construction: a plan is, at any time, in exactly one of five places — the
// offerer's unique_ptr, the ring of offered plans, the taker's next plan (popped, not yet active),
// the taker's active plan, or the ring of retired plans — and each move between them is done by
// the one thread that owns both ends:
//   offerer  unique_ptr → offered ring   (publish(): only if the ring has room)
//   taker    offered ring → next → active, old active → retired ring   (take(): only if the
//            retired ring has room); offered → retired   (drop_offered_while())
//   offerer  retired ring → freed        (reclaim())
// Nothing is ever overwritten: a full retired ring makes take() wait for a later tick instead. It
// never fills when the offerer frees the ring before each publish (offer() does): between two
// reclaims the taker retires at most the plans offered, next and active when the first began
// (queue_capacity + 2) and the one published after it, so queue_capacity + 3 always suffice (see
// plan_handoff_test.cpp), and drop_offered_while() never has to leave a plan behind.
//
// Memory ordering: both rings (loop/spsc_ring.hpp) release what they store and acquire what they
// hand out. take() and drop_offered_while() are real-time safe (no allocation, no free, no lock);
// offer(), reclaim() and reset() free and are not.

#include <cstddef>
#include <memory>
#include <utility>

#include "loop/spsc_ring.hpp"

namespace jointd {

template <typename Plan>
class PlanHandoff {
 public:
  /// Room for `queue_capacity` (≥ 1) offered plans not yet taken and `retired_capacity` retired
  /// ones (≥ queue_capacity + 3, see above; smaller only in tests); allocates (start-up).
  explicit PlanHandoff(std::size_t queue_capacity = 1, std::size_t retired_capacity = 0)
      : offered_(queue_capacity), retired_(retired_capacity ? retired_capacity : queue_capacity + 3) {}
  ~PlanHandoff() { reset(); }
  PlanHandoff(const PlanHandoff&) = delete;
  PlanHandoff& operator=(const PlanHandoff&) = delete;

  /// Offerer: frees the retired plans, then queues `plan` (moved from) unless `queue_capacity`
  /// plans are offered and not taken yet (false: `plan` stays the caller's).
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
    if (!offered_.try_push(plan.get())) return false;
    plan.release();
    return true;
  }

  /// Taker (RT): makes the oldest offered plan active and retires the one it replaces. False when
  /// nothing is offered, or the ring of retired plans is full (the plan stays offered).
  bool take() noexcept {
    if (!pop_next()) return false;
    if (active_ && !retired_.try_push(active_)) return false;
    active_ = std::exchange(next_, nullptr);
    return true;
  }
  /// Taker (RT): retires the offered plans not taken yet, oldest first, as long as drop(const
  /// Plan&) holds for them (the loop: the moves queued before a stop).
  template <typename Predicate>
  void drop_offered_while(Predicate&& drop) noexcept {
    while (pop_next() && drop(std::as_const(*next_)) && retired_.try_push(next_)) next_ = nullptr;
  }
  /// Taker: the active plan, null before the first take().
  Plan* active() const noexcept { return active_; }

  /// Neither side running: frees every plan (offered, next, active, retired).
  void reset() noexcept {
    reclaim();
    offered_.drain([](Plan* const& p) noexcept { delete p; });
    delete std::exchange(next_, nullptr);
    delete std::exchange(active_, nullptr);
  }

 private:
  /// Taker: next_ is the oldest offered plan, if there is one.
  bool pop_next() noexcept {
    if (!next_) next_ = offered_.try_pop().value_or(nullptr);
    return next_ != nullptr;
  }

  SpscRing<Plan*> offered_;
  Plan* next_ = nullptr;
  Plan* active_ = nullptr;
  SpscRing<Plan*> retired_;
};

}  // namespace jointd
