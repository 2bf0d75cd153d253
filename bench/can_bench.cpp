// The CAN path per tick: the pure codec (encode RPDO1, decode TPDO1 + TPDO2), and a whole
// master tick (SYNC, wait for the TPDOs, RPDO1: encode + decode + the socket system calls)
// against jointd-simdrive's loop on a socketpair in another thread. vcan exists only in the
// user-mode-linux guest here, whose timing is not representative (docs/performance.md).
#include <benchmark/benchmark.h>
#include <sys/socket.h>

#include <atomic>
#include <thread>

#include "hal/can/can_error.hpp"
#include "hal/can/cia402_master.hpp"
#include "hal/simdrive/drive_bus.hpp"

namespace {

using namespace jointd;
using namespace std::chrono_literals;

void BM_CodecPerDrivePerTick(benchmark::State& state) {
  const can::NodeId n = *can::NodeId::from(1);
  const can::Frame t1 = can::encode_tpdo1(n, {0x0237, 123456, -42});
  const can::Frame t2 = can::encode_tpdo2(n, {-98765, 10});
  std::int16_t torque = 0;
  for (auto _ : state) {
    const auto a = can::decode_tpdo1(n, t1);
    const auto b = can::decode_tpdo2(n, t2);
    benchmark::DoNotOptimize(can::encode_rpdo1(n, {0x0F, ++torque}));
    benchmark::DoNotOptimize(a->position_actual_inc + b->velocity_actual_inc_s);
  }
}
BENCHMARK(BM_CodecPerDrivePerTick);

void BM_MasterTickOverSocketpair(benchmark::State& state) {
  const int drives = static_cast<int>(state.range(0));
  simdrive::DriveTiming timing;
  timing.heartbeat_ms = 0;
  timing.sync_timeout_s = 10.0;
  std::vector<simdrive::SimDrive> sim;
  can::Cia402BusSetup setup;
  for (int id = 1; id <= drives; ++id) {
    sim.emplace_back(simdrive::DriveSettings{.node_id = *can::NodeId::from(id)}, timing, simdrive::FaultPlan{});
    setup.drives.push_back({.node = *can::NodeId::from(id), .increments_per_revolution = 1048576.0, .torque_limit_nm = 10.0});
  }
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
    state.SkipWithError("socketpair failed");
    return;
  }
  std::atomic<bool> stop{false};
  can::CanSocket drive_end = can::CanSocket::adopt(fds[0], "drive-end");
  std::jthread loop([&] {
    try {
      simdrive::run_drives(drive_end, sim, stop);
    } catch (const can::CanError&) {
    }
  });
  {
    can::Cia402Bus bus(setup, can::CanSocket::adopt(fds[1], "master-end"));
    bus.configure();
    bus.activate();
    JointArray<hal::JointFeedback> fb(static_cast<std::size_t>(drives));
    JointArray<double> torque(static_cast<std::size_t>(drives));
    std::uint64_t late = 0;
    for (auto _ : state) {
      if (bus.read(hal::Clock::now() + 10ms, fb) != hal::IoStatus::ok) ++late;
      bus.write(torque);
    }
    state.counters["not_ok_ticks"] = static_cast<double>(late);
    bus.deactivate();
  }
  stop = true;
}
BENCHMARK(BM_MasterTickOverSocketpair)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace
