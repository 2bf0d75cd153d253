#include "hal/can/sync_keeper.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>

#include "hal/can/sync.hpp"

namespace jointd::can {

SyncKeeper::SyncKeeper(CanSocket socket, std::chrono::nanoseconds period, std::uint8_t counter_overflow,
                       std::atomic<std::uint64_t>& syncs_sent)
    : socket_(std::move(socket)), period_(period), counter_overflow_(counter_overflow), syncs_sent_(syncs_sent) {}

SyncKeeper::~SyncKeeper() { stop(); }

SyncKeeper::State SyncKeeper::change(State to) noexcept {
  State s = state_.load(std::memory_order_acquire);
  while (true) {
    if (s == sending)
      s = state_.load(std::memory_order_acquire);  // one send: wait it out
    else if (state_.compare_exchange_weak(s, to, std::memory_order_acq_rel))
      return s;
  }
}

void SyncKeeper::keep(hal::Clock::time_point first, std::uint8_t counter) {
  stop();
  kept_.store(0, std::memory_order_relaxed);
  counter_.store(counter, std::memory_order_relaxed);
  last_sent_ns_.store((first - period_).time_since_epoch().count(), std::memory_order_relaxed);
  claimed_ns_.store(0, std::memory_order_relaxed);
  state_.store(keeping, std::memory_order_release);
  thread_ = std::jthread([this, first](std::stop_token st) { run(st, first); });
}

SyncKeeper::Kept SyncKeeper::take() noexcept {
  const State s = state_.load(std::memory_order_acquire);
  const bool running = s != off && s != released;
  if (running) change(filling);
  Kept k;
  k.syncs = kept_.exchange(0, std::memory_order_acq_rel);
  k.counter = counter_.load(std::memory_order_relaxed);
  k.last_sent = hal::Clock::time_point{hal::Clock::duration{last_sent_ns_.load(std::memory_order_relaxed)}};
  // The caller's cycle has begun: no hole to fill for a period from now, its SYNC comes first.
  if (running) claimed_ns_.store(hal::Clock::now().time_since_epoch().count(), std::memory_order_release);
  return k;
}

void SyncKeeper::note_sync(hal::Clock::time_point at, std::uint8_t counter) noexcept {
  const State s = state_.load(std::memory_order_relaxed);
  if (s == off || s == released) return;  // the loop's own schedule: nothing to watch
  counter_.store(counter, std::memory_order_relaxed);
  record_gap(at);
  last_sent_ns_.store(at.time_since_epoch().count(), std::memory_order_release);
}

void SyncKeeper::record_gap(hal::Clock::time_point sent_at) noexcept {
  const hal::Clock::rep gap = sent_at.time_since_epoch().count() - last_sent_ns_.load(std::memory_order_relaxed);
  if (gap > largest_gap_ns_.load(std::memory_order_relaxed)) largest_gap_ns_.store(gap, std::memory_order_relaxed);
}

void SyncKeeper::release() noexcept {
  const State s = state_.load(std::memory_order_acquire);
  if (s != off && s != released) change(released);
}

void SyncKeeper::refill(hal::Clock::time_point last_sync) noexcept {
  if (state_.load(std::memory_order_acquire) != released) return;
  last_sent_ns_.store(last_sync.time_since_epoch().count(), std::memory_order_release);
  claimed_ns_.store(0, std::memory_order_release);
  change(filling);
}

void SyncKeeper::stop() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
  state_.store(off, std::memory_order_release);
}

void SyncKeeper::run(std::stop_token stop, hal::Clock::time_point first) {
  std::mutex m;
  std::condition_variable_any wake;
  std::unique_lock lock(m);
  auto next = first;
  while (!stop.stop_requested()) {
    wake.wait_for(lock, stop, next - hal::Clock::now(), [] { return false; });
    if (stop.stop_requested()) return;
    State s = state_.load(std::memory_order_acquire);
    if (s == off) return;
    if (s == released) {  // the loop sends SYNC; refill() may hand it back after a halt
      next = hal::Clock::now() + period_;
      continue;
    }
    // Filling: a SYNC only where the master's own schedule left a hole of a period.
    const hal::Clock::time_point due =
        hal::Clock::time_point{hal::Clock::duration{
            std::max(last_sent_ns_.load(std::memory_order_acquire), claimed_ns_.load(std::memory_order_acquire))}} +
        period_;
    const hal::Clock::time_point now = hal::Clock::now();
    if (now < due) {
      next = due;
      continue;
    }
    if (s == sending || !state_.compare_exchange_strong(s, sending, std::memory_order_acq_rel)) continue;
    std::uint8_t counter = counter_.load(std::memory_order_relaxed);
    // Counted before it goes out: the master that collects it never takes its answer first.
    kept_.fetch_add(1, std::memory_order_acq_rel);
    if (counter_overflow_ > 0) {
      counter = counter >= counter_overflow_ ? 1 : static_cast<std::uint8_t>(counter + 1);
      socket_.send(encode_sync(counter));
    } else {
      socket_.send(encode_sync());
    }
    const hal::Clock::time_point sent_at = hal::Clock::now();
    record_gap(sent_at);
    counter_.store(counter, std::memory_order_relaxed);
    last_sent_ns_.store(sent_at.time_since_epoch().count(), std::memory_order_relaxed);
    syncs_sent_.fetch_add(1, std::memory_order_relaxed);
    state_.store(s, std::memory_order_release);  // nobody changes a sending state
    // The schedule is absolute (no drift), but a late wake-up does not bunch SYNCs up.
    next = std::max(due + period_, sent_at + period_ / 2);
  }
}

}  // namespace jointd::can
