#include "hal/can/heartbeat_producer.hpp"

#include <condition_variable>
#include <mutex>

#include "hal/can/nmt.hpp"

namespace jointd::can {

HeartbeatProducer::HeartbeatProducer(CanSocket socket, NodeId master, std::chrono::milliseconds period)
    : socket_(std::move(socket)),
      master_(master),
      period_(period),
      thread_([this](std::stop_token stop) { run(stop); }) {}

HeartbeatProducer::~HeartbeatProducer() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

void HeartbeatProducer::follow(const std::atomic<std::uint64_t>* ticks) noexcept {
  ticks_.store(ticks, std::memory_order_release);
  rebase_.store(true, std::memory_order_release);
}

void HeartbeatProducer::run(std::stop_token stop) {
  std::mutex m;
  std::condition_variable_any wake;
  const Frame heartbeat = encode_heartbeat(master_, NmtState::operational);
  std::uint64_t last_ticks = 0;
  int still = 0;  // periods in a row the followed counter stood still
  // Absolute times: the period does not drift with the time a send takes.
  auto next = std::chrono::steady_clock::now();
  std::unique_lock lock(m);
  while (!stop.stop_requested()) {
    bool due = true;
    if (const std::atomic<std::uint64_t>* ticks = ticks_.load(std::memory_order_acquire)) {
      const std::uint64_t now_ticks = ticks->load(std::memory_order_relaxed);
      still = rebase_.exchange(false, std::memory_order_acq_rel) || now_ticks != last_ticks ? 0 : still + 1;
      due = still < kStillPeriods;
      last_ticks = now_ticks;
    }
    if (!due)
      withheld_.fetch_add(1, std::memory_order_relaxed);
    else if (socket_.send(heartbeat) == TxStatus::sent)
      sent_.fetch_add(1, std::memory_order_relaxed);
    else
      failed_.fetch_add(1, std::memory_order_relaxed);
    next += period_;
    wake.wait_until(lock, stop, next, [] { return false; });
  }
}

}  // namespace jointd::can
