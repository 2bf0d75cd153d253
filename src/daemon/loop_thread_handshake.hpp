#pragma once
// The loop thread's waits, and the daemon's main thread's answers to them: the thread waits to
// start (the drives being enabled), then after each run for a resume (a fault reset or an
// automatic retry) or its end. The main thread reads a run's outcome once run_done() is true.

#include <atomic>
#include <latch>
#include <semaphore>
#include <utility>

namespace jointd {

class LoopThreadHandshake {
 public:
  // Loop thread.
  /// Until start() or end(); false: ended before it started, the loop must not run.
  bool wait_start() {
    gate_.wait();
    return !abandoned_.load(std::memory_order_acquire);
  }
  void run_ended() { done_.store(true, std::memory_order_release); }
  /// Until resume() or end(); true: run again.
  bool wait_next() {
    next_.acquire();
    return again_.load(std::memory_order_acquire);
  }

  // Main thread.
  void start() {
    started_ = true;
    gate_.count_down();
  }
  bool run_done() const { return done_.load(std::memory_order_acquire); }
  void resume() {
    done_.store(false, std::memory_order_release);
    again_.store(true, std::memory_order_release);
    next_.release();
  }
  /// Before start(): the loop thread ends without running; after: it ends after its run. Once.
  void end() {
    if (std::exchange(ended_, true)) return;
    if (!started_) {
      abandoned_.store(true, std::memory_order_release);
      gate_.count_down();
      return;
    }
    again_.store(false, std::memory_order_release);
    next_.release();
  }

 private:
  std::latch gate_{1};
  std::atomic<bool> abandoned_{false};
  std::atomic<bool> done_{false};
  // Counting: end() may follow a resume() that the thread has not taken yet.
  std::counting_semaphore<2> next_{0};
  std::atomic<bool> again_{false};
  bool started_ = false;  // main thread only, like ended_
  bool ended_ = false;
};

}  // namespace jointd
