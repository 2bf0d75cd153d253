// SYNC period jitter of the CiA 402 master's tick (docs/performance.md, "SYNC jitter"): the
// master's read()/write() at a fixed rate (SCHED_FIFO when allowed, memory locked) over a
// socketpair, against a scripted drive in another thread (tests/unit/can/scripted_drive.hpp) that
// timestamps every SYNC as it receives it. Prints the SYNC period on the master's side (read()
// sends SYNC first thing after the wake-up) and as the drive saw it (its own wake-up latency
// included), next to the loop's wake-up latency. Not a test; run by hand on a quiet machine:
//
//   build-bench/bench/bench_sync_jitter [ticks=10000] [period_us=1000] [priority=80]
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <vector>

#include "hal/can/cia402_master.hpp"
#include "scripted_drive.hpp"
#include "util/time_conversion.hpp"

namespace {

using namespace jointd;
using namespace std::chrono_literals;

struct Summary {
  double min_us, median_us, p99_us, max_us;
};

Summary summarise(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  return {us.front(), at(0.5), at(0.99), us.back()};
}

void print(const char* what, const Summary& s) {
  std::printf("%-34s min %8.1f  median %8.1f  p99 %8.1f  max %8.1f us\n", what, s.min_us, s.median_us, s.p99_us,
              s.max_us);
}

}  // namespace

int main(int argc, char** argv) {
  const int ticks = argc > 1 ? std::atoi(argv[1]) : 10000;
  const auto period = std::chrono::microseconds(argc > 2 ? std::atoi(argv[2]) : 1000);
  const int priority = argc > 3 ? std::atoi(argv[3]) : 80;
  if (ticks < 10 || period <= 0us) {
    std::fprintf(stderr, "usage: %s [ticks >= 10] [period_us > 0] [priority]\n", argv[0]);
    return 2;
  }
  // Before the drive's thread starts: it inherits the policy, so both sides run at one priority.
  sched_param param{};
  param.sched_priority = priority;
  const bool fifo = ::sched_setscheduler(0, SCHED_FIFO, &param) == 0;
  const bool locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;

  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) return 1;
  const can::NodeId node = *can::NodeId::from(1);
  can::test::ScriptedDrive drive(node, can::default_mapping(node));
  drive.start(fds[0]);

  can::Cia402BusSetup setup;
  setup.interface = "pair";
  setup.period = period;
  can::DriveSetup d;
  d.node = node;
  setup.drives = {d};
  std::vector<double> wake_us, sent_period_us;
  wake_us.reserve(static_cast<std::size_t>(ticks));
  sent_period_us.reserve(static_cast<std::size_t>(ticks));
  int late = 0;
  {
    can::Cia402Bus bus(setup, can::CanSocket::adopt(fds[1], "master-end"));
    bus.activate();
    JointArray<hal::JointFeedback> fb(1);
    JointArray<double> torque(1);
    const auto first_sync = drive.syncs() + 1;
    auto deadline = hal::Clock::now() + 10 * period;
    hal::Clock::time_point last_woke{};
    for (int k = 0; k < ticks; ++k) {
      const timespec ts = to_timespec(deadline.time_since_epoch());
      while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
      }
      const auto woke = hal::Clock::now();
      wake_us.push_back(std::chrono::duration<double, std::micro>(woke - deadline).count());
      // read() sends SYNC first thing: the master's SYNC goes out right after this.
      if (k > 0) sent_period_us.push_back(std::chrono::duration<double, std::micro>(woke - last_woke).count());
      last_woke = woke;
      if (bus.read(woke + period / 2, fb) != hal::IoStatus::ok) ++late;
      bus.write(torque);
      deadline += period;
    }
    std::vector<double> period_us;
    const auto events = drive.events();
    can::test::ScriptedDrive::Clock::time_point last{};
    for (const auto& e : events) {
      if (e.kind != can::test::ScriptedDrive::Event::sync_received || e.sync < first_sync) continue;
      if (last != can::test::ScriptedDrive::Clock::time_point{})
        period_us.push_back(std::chrono::duration<double, std::micro>(e.at - last).count());
      last = e.at;
    }
    std::printf("%d ticks at %lld us, SCHED_FIFO %s (priority %d), memory %s; %d tick(s) not ok\n", ticks,
                static_cast<long long>(period.count()), fifo ? "yes" : "NO (not permitted)", priority,
                locked ? "locked" : "not locked", late);
    print("SYNC period, master side (wake-up)", summarise(sent_period_us));
    print("SYNC period seen by the drive", summarise(period_us));
    print("loop wake-up latency", summarise(wake_us));
  }
  drive.stop();
  return 0;
}
