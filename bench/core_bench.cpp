// Simulator and trajectory-table speed: jointsim on config/paper.yaml must take well under 1 s.
#include <benchmark/benchmark.h>

#include "config/simulation_config.hpp"
#include "control/torque_feasibility.hpp"
#include "sim/simulator.hpp"

namespace {

const std::vector<jointd::SimRun>& paper_runs() {
  static const auto runs = jointd::load_simulation_config("config/paper.yaml");
  return runs;
}

void BM_TrajectoryTable(benchmark::State& state) {
  const jointd::SimJoint& j = paper_runs().front().joints.front();
  for (auto _ : state) {
    jointd::TrajectoryTable table(j.trajectory, j.model, 0.001);
    benchmark::DoNotOptimize(table.at(100));
  }
}
BENCHMARK(BM_TrajectoryTable)->Unit(benchmark::kMillisecond);

void BM_SimulateOneRun(benchmark::State& state) {
  const jointd::SimRun& run = paper_runs().front();
  for (auto _ : state) benchmark::DoNotOptimize(jointd::simulate(run, false));
}
BENCHMARK(BM_SimulateOneRun)->Unit(benchmark::kMillisecond);

void BM_SimulateAllPaperRuns(benchmark::State& state) {
  for (auto _ : state)
    for (const jointd::SimRun& run : paper_runs()) benchmark::DoNotOptimize(jointd::simulate(run, false));
  state.counters["runs"] = static_cast<double>(paper_runs().size());
}
BENCHMARK(BM_SimulateAllPaperRuns)->Unit(benchmark::kMillisecond);

// The per-tick controller call: the paper's (delay −1 here) and the compensated one predicting
// over d ticks (d RK4 integrations of Controller::kPredictorSubsteps steps each).
void BM_ControllerCompute(benchmark::State& state) {
  const jointd::SimJoint& j = paper_runs().front().joints.front();
  const int delay = static_cast<int>(state.range(0));
  const jointd::HoldCompensation hold{delay >= 0, delay < 0 ? 0 : delay};
  const jointd::TrajectoryTable table(j.trajectory, j.model, 0.001, hold);
  jointd::Controller controller(jointd::ControllerMode::combined, j.gains, {hold, j.model, 0.001});
  std::size_t k = 0;
  for (auto _ : state) {
    const jointd::TrajectorySample& desired = table.at(k);
    benchmark::DoNotOptimize(controller.compute(desired, {desired.position_rad + 1e-3, desired.velocity_rad_s}));
    k = k + 1 < table.size() ? k + 1 : 0;
  }
}
BENCHMARK(BM_ControllerCompute)->ArgName("delay")->Arg(-1)->Arg(0)->Arg(1)->Arg(3);

// Start-up: time-scaling the paper's T = 0.5 s move to a 10 N·m limit (tens of table builds).
void BM_TimeScaling(benchmark::State& state) {
  jointd::TrajectorySpec spec{0.0, 30.0, {jointd::MoveSpec{1.0, 0.5, 0.25, 3.25}}};
  spec.torque_limit_policy = jointd::TorqueLimitPolicy::time_scale;
  jointd::JointLimits limits;
  limits.max_torque_nm = 10.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(jointd::check_torque_feasibility(spec, {1.0, 1.0, 1.0}, limits, 0.001));
}
BENCHMARK(BM_TimeScaling)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
