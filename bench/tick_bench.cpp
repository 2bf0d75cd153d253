// Per-tick compute of the loop on the in-process plant: bus.read + controller + bus.write (the
// plant's RK4 step), what ControlLoop::tick does between its two clock reads, for 1–8 joints
// and for the plant sub-step counts a config may choose. Target: ≤ 250 ns per joint.
#include <benchmark/benchmark.h>

#include "control/controller.hpp"
#include "hal/sim/sim_bus.hpp"
#include "trajectory/trajectory_table.hpp"

namespace {

using namespace jointd;

void BM_TickOnInProcessPlant(benchmark::State& state) {
  const auto joints = static_cast<std::size_t>(state.range(0));
  const int substeps = static_cast<int>(state.range(1));
  const PendulumParams p{1.0, 1.0, 1.0};
  const TrajectorySpec spec{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.5, 2.5}}};
  const TrajectoryTable table(spec, p, 0.001);
  Controller controller(ControllerMode::combined, {10.0, 10.0});  // compute() keeps the torques sent
  hal::SimBus bus(std::vector<hal::SimJointSetup>(joints, {p, 0.0}), 0.001, 0, substeps);
  bus.configure();
  JointArray<hal::JointFeedback> feedback(joints);
  JointArray<double> torque(joints);
  std::size_t k = 0;
  for (auto _ : state) {
    bus.read(MonotonicClock::time_point{}, feedback);
    for (std::size_t j = 0; j < joints; ++j) torque[j] = controller.compute(table.at(k), feedback[j].state).torque_nm;
    bus.write(torque);
    k = k + 1 < table.size() ? k + 1 : 0;
    benchmark::DoNotOptimize(torque);
  }
  state.counters["ns_per_joint"] = benchmark::Counter(static_cast<double>(state.iterations() * joints),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TickOnInProcessPlant)->ArgNames({"joints", "substeps"})->ArgsProduct({{1, 3, 8}, {1, 2, 10}});

}  // namespace
