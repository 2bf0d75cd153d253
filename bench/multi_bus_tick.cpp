// One tick of a whole arm (can::Cia402Arm: SYNC on every bus, one wait over all sockets, every
// RPDO) for 1, 3 and 6 joints over 1 and 2 buses, socket I/O included, against the simulated
// drives (hal/simdrive) of tests/unit/can/simulated_bus.hpp: one socketpair "bus" per CAN bus,
// node-IDs 1..n on each, docs/design.md's default mapping (the bus's scripted dictionary answers
// the PDO parameters, so the simulated drive keeps its own layouts), joints contiguous per bus.
// Reported: the master thread's CPU time per tick (the benchmark's CPU column; the drives and the
// relays run on other threads), wall time, the SYNC skew between the first bus's SYNC and the
// last's (Cia402Arm::sync_skew, mean and max, µs) and the ticks that were not ok, by status. Figures and the
// command: docs/performance.md, "Several buses".
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <vector>

#include "hal/can/cia402_arm.hpp"
#include "simulated_bus.hpp"

namespace {

using namespace jointd;
using namespace std::chrono_literals;

// Arguments: joints, buses. The joints are split as evenly as the buses allow, the first buses
// taking the extra one (3 over 2: 2 + 1).
void BM_ArmTick(benchmark::State& state) {
  const auto joints = static_cast<std::size_t>(state.range(0));
  const auto bus_count = static_cast<std::size_t>(state.range(1));
  std::vector<std::unique_ptr<can::test::SimulatedBus>> sims;
  std::vector<std::unique_ptr<can::Cia402Bus>> buses;
  std::vector<std::size_t> bus_of_joint;
  for (std::size_t b = 0; b < bus_count; ++b) {
    const std::size_t on_bus = joints / bus_count + (b < joints % bus_count ? 1 : 0);
    // A SYNC watchdog of 10 s: this shared VM stalls for up to 0.1 s, which would quick-stop the
    // drives (their default) and measure a stopped arm's ticks from then on.
    sims.push_back(std::make_unique<can::test::SimulatedBus>(static_cast<int>(on_bus), simdrive::FaultPlan{},
                                                             std::nullopt, nullptr, 10.0));
    sims.back()->setup.name = "bus" + std::to_string(b);
    buses.push_back(std::make_unique<can::Cia402Bus>(sims.back()->setup, sims.back()->master_socket("master-end")));
    bus_of_joint.insert(bus_of_joint.end(), on_bus, b);
  }
  can::Cia402Arm arm(std::move(buses), bus_of_joint);
  arm.configure();
  arm.activate();
  JointArray<hal::JointFeedback> fb(joints);
  JointArray<double> torque(joints);
  std::array<std::uint64_t, 5> by_status{};  // hal::IoStatus, ok first
  for (auto _ : state) {
    ++by_status[static_cast<std::size_t>(arm.read(hal::Clock::now() + 20ms, fb))];
    if (arm.write(torque) != hal::IoStatus::ok) ++by_status[static_cast<std::size_t>(hal::IoStatus::send_failed)];
  }
  state.counters["late"] = static_cast<double>(by_status[static_cast<std::size_t>(hal::IoStatus::feedback_late)]);
  state.counters["send_failed"] = static_cast<double>(by_status[static_cast<std::size_t>(hal::IoStatus::send_failed)]);
  state.counters["bus_error"] = static_cast<double>(by_status[static_cast<std::size_t>(hal::IoStatus::bus_error)]);
  state.counters["drive_fault"] = static_cast<double>(by_status[static_cast<std::size_t>(hal::IoStatus::drive_fault)]);
  state.counters["sync_skew_mean_us"] = 1e-3 * static_cast<double>(arm.sync_skew().mean().count());
  state.counters["sync_skew_max_us"] = 1e-3 * static_cast<double>(arm.sync_skew().max().count());
  arm.deactivate();
}
BENCHMARK(BM_ArmTick)
    ->ArgNames({"joints", "buses"})
    ->Args({1, 1})
    ->Args({3, 1})
    ->Args({3, 2})
    ->Args({6, 1})
    ->Args({6, 2})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
