#pragma once
// Real-time set-up of the process and of the loop's thread: memory locking, a SCHED_FIFO thread
// (priority, CPU affinity, name, prefaulted stack) and the CPU wake-up latency request.
//
// Start-up only; nothing here is real-time safe and nothing here logs. Whatever could not be
// obtained is returned as text for the caller to log once. RealtimePolicy decides what a missing
// real-time guarantee means:
// - enforce: a thread that cannot get SCHED_FIFO, a memory lock that fails, or CPUs that are not
//   available throw RealtimeError, whose message says what to grant (LimitRTPRIO, LimitMEMLOCK,
//   CAP_SYS_NICE, CAP_IPC_LOCK);
// - ignore: the same failures fall back (an ordinary SCHED_OTHER thread, unlocked memory, no
//   affinity) and are reported as shortfalls. For development machines and CI.
// The CPU latency request is always best effort (see CpuDmaLatencyRequest).

#include <pthread.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

namespace jointd {

/// none: no real-time request at all — an ordinary thread, memory not locked — for a loop whose
/// timing does not matter (lock-step simulations, the one-CPU vcan guest, where a SCHED_FIFO loop
/// waiting in poll starves a SCHED_OTHER peer; docs/design.md).
enum class RealtimePolicy { enforce, ignore, none };

/// A real-time guarantee could not be obtained under RealtimePolicy::enforce. The message names
/// what failed, the current limit and how to grant it.
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// mlockall(MCL_CURRENT | MCL_FUTURE): no page of the process (including thread stacks and heap
/// allocated later) is paged out or faulted in lazily. Call once, early, before the threads start.
/// Returns nullopt when locked; otherwise (ignore only) what failed. Throws RealtimeError (enforce).
[[nodiscard]] std::optional<std::string> lock_memory(RealtimePolicy policy);

/// Holds /dev/cpu_dma_latency open with a maximum wake-up latency (0: keep the CPUs out of deep
/// idle states) for the object's lifetime; the kernel drops the request when the file is closed.
/// Best effort whatever the RealtimePolicy: the device is root-only (0600) unless a udev rule
/// grants it (systemd/60-jointd-cpu-dma-latency.rules), and the loop works without it, only
/// with longer wake-ups from idle.
class CpuDmaLatencyRequest {
 public:
  static constexpr const char* kDevicePath = "/dev/cpu_dma_latency";

  /// Opens device_path and writes max_latency as the kernel's binary 32-bit value in µs.
  explicit CpuDmaLatencyRequest(std::chrono::microseconds max_latency = std::chrono::microseconds{0},
                                const std::string& device_path = kDevicePath);
  ~CpuDmaLatencyRequest();
  CpuDmaLatencyRequest(const CpuDmaLatencyRequest&) = delete;
  CpuDmaLatencyRequest& operator=(const CpuDmaLatencyRequest&) = delete;

  bool active() const noexcept { return fd_ >= 0; }
  /// Why the request is not active; nullopt when it is.
  const std::optional<std::string>& shortfall() const noexcept { return shortfall_; }

 private:
  int fd_ = -1;
  std::optional<std::string> shortfall_;
};

struct RealtimeThreadConfig {
  std::string name = "jointd-rt";  ///< thread name (pthread_setname_np), at most 15 characters
  int priority = 80;               ///< SCHED_FIFO priority, sched_get_priority_min..max (1..99)
  std::vector<int> cpus;           ///< CPUs the thread may run on; empty: those of the process
  /// With the memory locked every stack page is resident, so this is RAM actually used.
  std::size_t stack_bytes = std::size_t{1} << 20;
  /// Stack touched in the new thread before the body runs, at most stack_bytes / 2.
  std::size_t prefault_stack_bytes = std::size_t{64} << 10;
  RealtimePolicy policy = RealtimePolicy::enforce;
};

/// What the thread actually got, read in the thread itself (pthread_getschedparam).
struct RealtimeThreadReport {
  std::string sched_policy;             ///< "SCHED_FIFO", "SCHED_OTHER", ...
  int priority = 0;                     ///< sched_priority (0 for SCHED_OTHER)
  std::vector<std::string> shortfalls;  ///< what was asked for and not obtained (ignore only)
};

/// A thread set up per RealtimeThreadConfig, running body(stop_token). The constructor returns
/// once the thread has named itself, prefaulted its stack and read back its scheduling, so
/// report() is complete; the body is running or about to. The body must not throw (an escaping
/// exception terminates the process) and should return soon after its stop_token is signalled.
class RealtimeThread {
 public:
  using Body = std::function<void(std::stop_token)>;

  /// Throws RealtimeError (enforce: no SCHED_FIFO, or a CPU not available), std::invalid_argument
  /// for an empty body or a bad name, stack size or CPU number, std::system_error if no thread can
  /// be created.
  RealtimeThread(const RealtimeThreadConfig& config, Body body);
  /// Requests stop and joins.
  ~RealtimeThread();
  RealtimeThread(const RealtimeThread&) = delete;
  RealtimeThread& operator=(const RealtimeThread&) = delete;

  const RealtimeThreadReport& report() const noexcept { return report_; }

  /// Signals the body's stop_token. Thread-safe, noexcept.
  void request_stop() noexcept;
  /// Waits for the body to return. Idempotent.
  void join() noexcept;

 private:
  struct Launch;

  std::unique_ptr<Launch> launch_;  // shared with the thread until it is joined
  pthread_t thread_{};
  bool joined_ = false;
  RealtimeThreadReport report_;
};

}  // namespace jointd
