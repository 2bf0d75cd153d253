// The CAN path per tick: the pure codec (pack RPDO1, unpack TPDO1 + TPDO2 by the default
// layouts, pdo_map.hpp), and a whole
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
  const can::PdoMapping m = can::default_mapping(n);
  const can::Frame t1 =
      can::pack_pdo(m.tpdos[0], {.statusword = 0x0237, .position_actual_inc = 123456, .torque_actual_permille = -42});
  const can::Frame t2 = can::pack_pdo(m.tpdos[1], {.velocity_actual = -98765, .modes_of_operation_display = 10});
  can::ProcessData command{.controlword = 0x0F};
  for (auto _ : state) {
    can::ProcessData actual;
    const auto a = can::unpack_pdo(m.tpdos[0], t1, actual);
    const auto b = can::unpack_pdo(m.tpdos[1], t2, actual);
    ++command.target_torque_permille;
    benchmark::DoNotOptimize(can::pack_pdo(m.rpdos[0], command));
    benchmark::DoNotOptimize(actual.position_actual_inc + actual.velocity_actual + *a + *b);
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
    can::DriveSetup d;
    d.node = *can::NodeId::from(id);
    d.mapping = can::default_mapping(d.node);
    d.follows_command_bit = false;  // jointd-simdrive does not set statusword bit 12
    setup.drives.push_back(d);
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
