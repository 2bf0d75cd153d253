// SYNC send error (docs/performance.md, "SYNC send error"): how late a SYNC frame's send() returns
// against its deadline, with the loop's timer (loop/periodic_timer.hpp) without and with the spin
// tail, beside cyclictest's wake-up latency on the same CPU, priority and interval, in one run.
//
// Each round runs three phases one after the other, each for the same number of ticks: cyclictest
// (rt-tests, its samples read from -v), the timer without a tail, the timer with the tail. Each
// timer tick does what the CAN bus's read() does first: wait, then send one SYNC on a CanSocket
// (here over an adopted AF_UNIX socketpair: there is no CAN on the development machine), whose
// peer is drained after the measurement; the timer's own wake-up latency is printed too, so the
// send() syscall's share shows. Rounds interleave the phases so that a noisy stretch of
// the machine hits all three alike. Also prints the loop thread's CPU time per tick in each phase
// (getrusage RUSAGE_THREAD): the cost of spinning. Not a test; run by hand, as root:
//
//   build-bench/bench/bench_sync_send_error [seconds_per_phase=10] [spin_us=200] [rounds=3] [priority=80] [cpu=1]
#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/can/can_socket.hpp"
#include "hal/can/sync.hpp"
#include "loop/periodic_timer.hpp"

namespace {

using namespace jointd;
using namespace std::chrono_literals;

constexpr auto kPeriod = 1000us;

struct Quantiles {
  double p50_us = 0, p99_us = 0, max_us = 0;
};

/// Nearest-rank quantiles, as cyclictest's and jointd's summaries report them.
Quantiles quantiles(std::vector<double> us) {
  if (us.empty()) return {};
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) {
    const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * static_cast<double>(us.size()))));
    return us[rank - 1];
  };
  return {at(0.50), at(0.99), us.back()};
}

double thread_cpu_us() {
  rusage u{};
  ::getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e6 +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Phase {
  std::vector<double> error_us;  ///< SYNC send() returned − deadline
  std::vector<double> wake_us;   ///< the timer's wait() returned − deadline (TimerTick::latency)
  double cpu_us = 0;             ///< the loop thread's CPU time over the phase's ticks
  long ticks = 0;
  long not_sent = 0;
};

/// `ticks` timer ticks, each sending one SYNC and recording when send() returned.
void run_timer(Phase& phase, std::chrono::nanoseconds spin, long ticks, can::CanSocket& socket, int peer_fd) {
  PeriodicTimer timer(kPeriod, spin);
  const can::Frame sync = can::encode_sync();
  const double cpu_before = thread_cpu_us();
  timer.start();
  for (long k = 0; k < ticks; ++k) {
    const TimerTick tick = timer.wait();
    const bool sent = socket.send(sync) == can::TxStatus::sent;
    const auto returned = MonotonicClock::now();
    phase.error_us.push_back(std::chrono::duration<double, std::micro>(returned - tick.deadline).count());
    phase.wake_us.push_back(std::chrono::duration<double, std::micro>(tick.latency).count());
    if (!sent) ++phase.not_sent;
    char drain[64];
    while (::recv(peer_fd, drain, sizeof drain, MSG_DONTWAIT) > 0) {
    }
  }
  phase.cpu_us += thread_cpu_us() - cpu_before;
  phase.ticks += ticks;
}

/// cyclictest for `ticks` loops; its per-loop latencies appended to `latency_us`. False if it failed.
bool run_cyclictest(std::vector<double>& latency_us, long ticks, int priority, int cpu) {
  const std::string command =
      "cyclictest --mlockall --quiet --verbose --threads=1 --priority=" + std::to_string(priority) +
      " --affinity=" + std::to_string(cpu) + " --interval=" + std::to_string(kPeriod.count()) +
      " --loops=" + std::to_string(ticks) + " 2>/dev/null";
  FILE* out = ::popen(command.c_str(), "r");
  if (out == nullptr) return false;
  char line[256];
  long thread = 0, loop = 0, latency = 0;
  const std::size_t before = latency_us.size();
  while (std::fgets(line, sizeof line, out) != nullptr)
    if (std::sscanf(line, " %ld: %ld: %ld", &thread, &loop, &latency) == 3)
      latency_us.push_back(static_cast<double>(latency));
  return ::pclose(out) == 0 && latency_us.size() > before;
}

void print_row(const char* what, const Quantiles& q) {
  std::printf("%-34s %9.1f %9.1f %9.1f\n", what, q.p50_us, q.p99_us, q.max_us);
}

void print_ratio(const char* what, const Quantiles& a, const Quantiles& b) {
  const auto r = [](double x, double y) { return y > 0 ? x / y : 0.0; };
  std::printf("%-34s %9.2f %9.2f %9.2f\n", what, r(a.p50_us, b.p50_us), r(a.p99_us, b.p99_us), r(a.max_us, b.max_us));
}

}  // namespace

int main(int argc, char** argv) {
  const long seconds = argc > 1 ? std::atol(argv[1]) : 10;
  const long spin_us = argc > 2 ? std::atol(argv[2]) : 200;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 3;
  const int priority = argc > 4 ? std::atoi(argv[4]) : 80;
  const int cpu = argc > 5 ? std::atoi(argv[5]) : 1;
  if (seconds < 1 || spin_us <= 0 || spin_us >= kPeriod.count() || rounds < 1 || priority < 1 || priority > 99) {
    std::fprintf(stderr, "usage: %s [seconds_per_phase >= 1] [spin_us 1..999] [rounds >= 1] [priority 1..99] [cpu]\n",
                 argv[0]);
    return 2;
  }
  const long ticks = seconds * 1'000'000 / kPeriod.count();

  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  CPU_SET(cpu, &cpus);
  const bool pinned = ::sched_setaffinity(0, sizeof cpus, &cpus) == 0;
  sched_param param{};
  param.sched_priority = priority;
  const bool fifo = ::sched_setscheduler(0, SCHED_FIFO, &param) == 0;
  const bool locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  // As cyclictest does for its run: no deep C-states, so all three phases run alike.
  const int dma_latency = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const std::int32_t zero = 0;
  const bool no_cstates = dma_latency >= 0 && ::write(dma_latency, &zero, sizeof zero) == sizeof zero;

  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) return 1;
  can::CanSocket socket = can::CanSocket::adopt(fds[0], "sync-sender");

  std::vector<double> cyclictest_us;
  Phase plain, tail;
  for (std::vector<double>* v : {&cyclictest_us, &plain.error_us, &plain.wake_us, &tail.error_us, &tail.wake_us})
    v->reserve(static_cast<std::size_t>(ticks * rounds));
  for (int r = 0; r < rounds; ++r) {
    if (!run_cyclictest(cyclictest_us, ticks, priority, cpu)) {
      std::fprintf(stderr, "cyclictest failed or printed no samples (apt-get install rt-tests; run as root)\n");
      return 1;
    }
    run_timer(plain, 0us, ticks, socket, fds[1]);
    run_timer(tail, std::chrono::microseconds(spin_us), ticks, socket, fds[1]);
  }

  std::printf(
      "%d round(s) of 3 phases x %ld ticks at %lld us on CPU %d (%s), SCHED_FIFO %d %s, memory %s, "
      "C-states %s; SYNC not sent: %ld / %ld\n",
      rounds, ticks, static_cast<long long>(kPeriod.count()), cpu, pinned ? "pinned" : "NOT pinned", priority,
      fifo ? "yes" : "NO (not permitted)", locked ? "locked" : "not locked",
      no_cstates ? "off (cpu_dma_latency 0)" : "as they are", plain.not_sent, tail.not_sent);
  const Quantiles ct = quantiles(cyclictest_us), off = quantiles(plain.error_us), on = quantiles(tail.error_us);
  const std::string tail_row = "SYNC send error, spin " + std::to_string(spin_us) + " us";
  std::printf("%-34s %9s %9s %9s\n", "(us)", "p50", "p99", "max");
  const std::string tail_wake_row = "timer wake-up latency, spin " + std::to_string(spin_us) + " us";
  print_row("cyclictest wake-up latency", ct);
  print_row("timer wake-up latency, no tail", quantiles(plain.wake_us));
  print_row(tail_wake_row.c_str(), quantiles(tail.wake_us));
  print_row("SYNC send error, no tail", off);
  print_row(tail_row.c_str(), on);
  print_ratio("ratio no tail / cyclictest", off, ct);
  print_ratio("ratio spin / cyclictest", on, ct);
  print_ratio("ratio spin / no tail", on, off);
  std::printf("loop thread CPU per tick: no tail %.1f us, spin %.1f us (%.1f %% of a core)\n",
              plain.cpu_us / static_cast<double>(plain.ticks), tail.cpu_us / static_cast<double>(tail.ticks),
              100.0 * tail.cpu_us / static_cast<double>(tail.ticks) / static_cast<double>(kPeriod.count()));
  return 0;
}
