#include "loop/realtime.hpp"

#include <alloca.h>
#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <semaphore>
#include <string_view>
#include <system_error>
#include <utility>

namespace jointd {

namespace {

std::string error_text(int error) { return std::generic_category().message(error); }

std::string limit_text(int resource) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0) return "unknown";
  return limit.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(limit.rlim_cur);
}

std::string_view sched_policy_name(int policy) noexcept {
  switch (policy) {
    case SCHED_FIFO: return "SCHED_FIFO";
    case SCHED_RR: return "SCHED_RR";
    case SCHED_OTHER: return "SCHED_OTHER";
    case SCHED_BATCH: return "SCHED_BATCH";
    case SCHED_IDLE: return "SCHED_IDLE";
  }
  return "unknown";
}

constexpr std::string_view kEnforceHint = "; or disable real-time enforcement for development";

// Touches every page of `bytes` of stack below the caller, so that the loop's first deep call
// does not page-fault. Not inlined: the frame must lie below the caller's, and stay separate.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) noexcept {
  auto* stack = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page_bytes = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t offset = 0; offset < bytes; offset += page_bytes) stack[offset] = 0;
}

class ThreadAttributes {
 public:
  ThreadAttributes() { check(pthread_attr_init(&attr_), "pthread_attr_init"); }
  ~ThreadAttributes() { pthread_attr_destroy(&attr_); }
  ThreadAttributes(const ThreadAttributes&) = delete;
  ThreadAttributes& operator=(const ThreadAttributes&) = delete;

  pthread_attr_t* get() noexcept { return &attr_; }

  static void check(int error, const char* what) {
    if (error != 0) throw std::system_error(error, std::generic_category(), what);
  }

 private:
  pthread_attr_t attr_{};
};

// The requested CPUs as a set, checked against the CPUs this process may use.
// Returns the shortfall text if one is not available.
std::optional<std::string> build_cpu_set(const std::vector<int>& cpus, cpu_set_t& set) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0)
    throw std::system_error(errno, std::generic_category(), "sched_getaffinity");
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE)
      throw std::invalid_argument("CPU " + std::to_string(cpu) + " is not a CPU number (0.." +
                                  std::to_string(CPU_SETSIZE - 1) + ")");
    const auto index = static_cast<std::size_t>(cpu);
    if (!CPU_ISSET(index, &allowed))
      return "CPU " + std::to_string(cpu) +
             " is not available to this process (offline, or outside its "
             "cpuset or affinity: see taskset -p and the unit's CPUAffinity=/AllowedCPUs=)";
    CPU_SET(index, &set);
  }
  return std::nullopt;
}

std::string fifo_shortfall(const RealtimeThreadConfig& config, int error) {
  const std::string what =
      "thread '" + config.name + "' cannot run with SCHED_FIFO priority " + std::to_string(config.priority) + ": ";
  if (error == EINVAL)
    return what + "out of range " + std::to_string(sched_get_priority_min(SCHED_FIFO)) + ".." +
           std::to_string(sched_get_priority_max(SCHED_FIFO));
  return what + error_text(error) + " (RLIMIT_RTPRIO is " + limit_text(RLIMIT_RTPRIO) +
         "). Allow it with LimitRTPRIO=" + std::to_string(config.priority) +
         " or higher in the systemd unit (rtprio in "
         "/etc/security/limits.conf for a login shell) or grant CAP_SYS_NICE; in a container also "
         "--ulimit rtprio=" +
         std::to_string(config.priority) + " or --cap-add=SYS_NICE";
}

}  // namespace

std::optional<std::string> lock_memory(RealtimePolicy policy) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return std::nullopt;
  const std::string why = "cannot lock the process's memory (mlockall: " + error_text(errno) +
                          ", RLIMIT_MEMLOCK in bytes is " + limit_text(RLIMIT_MEMLOCK) +
                          "), so page faults can stall the loop. Allow it with LimitMEMLOCK=infinity in the "
                          "systemd unit (ulimit -l unlimited in a shell) or grant CAP_IPC_LOCK";
  if (policy == RealtimePolicy::enforce) throw RealtimeError(why + std::string(kEnforceHint));
  return why;
}

CpuDmaLatencyRequest::CpuDmaLatencyRequest(std::chrono::microseconds max_latency, const std::string& device_path) {
  const auto value = static_cast<std::int32_t>(max_latency.count());
  const int fd = open(device_path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    shortfall_ = "cannot open " + device_path + " (" + error_text(errno) +
                 "), so idle CPUs may wake up late. It is root-only unless a udev rule grants the "
                 "service's group write access (systemd/60-jointd-cpu-dma-latency.rules)";
    return;
  }
  if (write(fd, &value, sizeof value) != static_cast<ssize_t>(sizeof value)) {
    shortfall_ = "cannot write the latency request to " + device_path + " (" + error_text(errno) + ")";
    close(fd);
    return;
  }
  fd_ = fd;
}

CpuDmaLatencyRequest::~CpuDmaLatencyRequest() {
  if (fd_ >= 0) close(fd_);
}

// Owned by RealtimeThread, read by the thread until it is joined.
struct RealtimeThread::Launch {
  // A constructor, not aggregate initialization from make_unique's parentheses (C++20's P0960,
  // which clang 14, the one clang-tidy builds on, does not have).
  Launch(Body body_in, std::string name_in, std::size_t stack_bytes)
      : body(std::move(body_in)), name(std::move(name_in)), prefault_stack_bytes(stack_bytes) {}
  Body body;
  std::string name;
  std::size_t prefault_stack_bytes;
  std::stop_source stop;
  std::binary_semaphore set_up{0};
  // Written by the thread before it releases set_up.
  int sched_policy = SCHED_OTHER;
  int sched_priority = 0;

  static void* run(void* arg) noexcept {
    auto& launch = *static_cast<Launch*>(arg);
    // Cannot fail: the constructor checked the name's length, the only thing that can be wrong.
    pthread_setname_np(pthread_self(), launch.name.c_str());
    prefault_stack(launch.prefault_stack_bytes);
    sched_param param{};
    pthread_getschedparam(pthread_self(), &launch.sched_policy, &param);
    launch.sched_priority = param.sched_priority;
    launch.set_up.release();
    launch.body(launch.stop.get_token());
    return nullptr;
  }
};

RealtimeThread::RealtimeThread(const RealtimeThreadConfig& config, Body body)
    : launch_(std::make_unique<Launch>(std::move(body), config.name, config.prefault_stack_bytes)) {
  if (!launch_->body) throw std::invalid_argument("thread '" + config.name + "' has no body");
  // 15 characters and the terminating NUL: the kernel's TASK_COMM_LEN.
  if (config.name.empty() || config.name.size() > 15)
    throw std::invalid_argument("thread name '" + config.name + "' must have 1 to 15 characters");
  if (config.prefault_stack_bytes > config.stack_bytes / 2)
    throw std::invalid_argument("prefault_stack_bytes (" + std::to_string(config.prefault_stack_bytes) +
                                ") must be at most half of stack_bytes (" + std::to_string(config.stack_bytes) + ")");

  auto fail = [&](std::string why) {
    if (config.policy == RealtimePolicy::enforce) throw RealtimeError(why + std::string(kEnforceHint));
    report_.shortfalls.push_back(std::move(why));
  };

  cpu_set_t cpus;
  bool pin = !config.cpus.empty();
  if (pin) {
    if (auto why = build_cpu_set(config.cpus, cpus)) {
      fail(std::move(*why));
      pin = false;
    }
  }

  // First with SCHED_FIFO (unless the policy is none); under the ignore policy, again without if
  // that is not permitted.
  const bool try_fifo = config.policy != RealtimePolicy::none;
  for (const bool fifo : {try_fifo, false}) {
    ThreadAttributes attr;
    const int stack_error = pthread_attr_setstacksize(attr.get(), config.stack_bytes);
    if (stack_error != 0)
      throw std::invalid_argument("stack_bytes " + std::to_string(config.stack_bytes) + " is not a valid stack size (" +
                                  error_text(stack_error) + ")");
    if (pin) ThreadAttributes::check(pthread_attr_setaffinity_np(attr.get(), sizeof cpus, &cpus), "CPU affinity");
    int error = 0;
    if (fifo) {
      ThreadAttributes::check(pthread_attr_setinheritsched(attr.get(), PTHREAD_EXPLICIT_SCHED), "inherit sched");
      ThreadAttributes::check(pthread_attr_setschedpolicy(attr.get(), SCHED_FIFO), "SCHED_FIFO");
      const sched_param param{.sched_priority = config.priority};
      error = pthread_attr_setschedparam(attr.get(), &param);  // EINVAL: out of range
    }
    if (error == 0) error = pthread_create(&thread_, attr.get(), &Launch::run, launch_.get());
    if (error == 0) break;
    if (!fifo || (error != EPERM && error != EINVAL))
      throw std::system_error(error, std::generic_category(), "cannot create thread '" + config.name + "'");
    fail(fifo_shortfall(config, error));
  }

  launch_->set_up.acquire();
  report_.sched_policy = sched_policy_name(launch_->sched_policy);
  report_.priority = launch_->sched_priority;
}

RealtimeThread::~RealtimeThread() {
  request_stop();
  join();
}

void RealtimeThread::request_stop() noexcept { launch_->stop.request_stop(); }

void RealtimeThread::join() noexcept {
  if (joined_) return;
  pthread_join(thread_, nullptr);
  joined_ = true;
}

}  // namespace jointd
