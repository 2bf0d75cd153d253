// Simulator and trajectory-table speed: jointsim on config/paper.yaml must take well under 1 s.
#include <benchmark/benchmark.h>

#include "config/simulation_config.hpp"
#include "control/arm_predictor.hpp"
#include "control/torque_feasibility.hpp"
#include "model/pendulum_arm.hpp"
#include "sim/simulator.hpp"
#include "trajectory/arm_tables.hpp"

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

// The per-tick controller call: the paper's (delay −1 here) and the compensated one, its
// feedback on the state the whole arm's predictor gives over d ticks (d RK4 integrations of
// ArmPredictor::kSubsteps steps each, on the paper's pendulum).
void BM_ControllerCompute(benchmark::State& state) {
  const jointd::SimJoint& j = paper_runs().front().joints.front();
  const int delay = static_cast<int>(state.range(0));
  const jointd::HoldCompensation hold{delay >= 0, delay < 0 ? 0 : delay};
  const jointd::TrajectoryTable table(j.trajectory, j.model, 0.001, hold);
  const jointd::Controller controller(jointd::ControllerMode::combined, j.gains, hold.enabled);
  jointd::ArmPredictor predictor(jointd::PendulumArm({j.model}), hold.delay_ticks, 0.001);
  std::size_t k = 0;
  for (auto _ : state) {
    const jointd::TrajectorySample& desired = table.at(k);
    const jointd::JointState measured{desired.position_rad + 1e-3, desired.velocity_rad_s};
    jointd::JointState fed_back;
    predictor.predict({&measured, 1}, {&fed_back, 1});
    const jointd::ControlOutput u = controller.compute(desired, fed_back);
    predictor.sent({&u.torque_nm, 1});
    benchmark::DoNotOptimize(u);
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
  for (auto _ : state) benchmark::DoNotOptimize(jointd::check_torque_feasibility(spec, {1.0, 1.0, 1.0}, limits, 0.001));
}
BENCHMARK(BM_TimeScaling)->Unit(benchmark::kMillisecond);

// Start-up: every joint's table with the whole arm's RNE feedforward (trajectory/arm_tables.hpp),
// config/two-link.yaml (2 joints, 3001 samples) and config/arm-sim.yaml (UR5, 6 joints, 3001
// samples); the counter is the time per sample (one RNE of the whole arm, plus the kinematics).
void arm_tables(benchmark::State& state, const char* path, jointd::HoldCompensation compensation) {
  const jointd::SimRun run = jointd::load_simulation_config(path).front();
  std::vector<jointd::TrajectorySpec> specs;
  for (const jointd::SimJoint& j : run.joints) specs.push_back(j.trajectory);
  const std::unique_ptr<jointd::ArmDynamics> arm = jointd::model_dynamics(run);
  std::size_t samples = 0;
  for (auto _ : state) {
    const std::vector<jointd::TrajectoryTable> t =
        jointd::build_arm_tables(specs, *arm, run.control_period_s, compensation);
    samples = t.front().size();
    benchmark::DoNotOptimize(t.front().at(100));
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["us_per_sample"] = benchmark::Counter(
      static_cast<double>(samples) * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(arm_tables, two_link, "config/two-link.yaml", jointd::HoldCompensation{})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arm_tables, two_link_compensated, "config/two-link.yaml", jointd::HoldCompensation{true, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arm_tables, six_joints, "config/arm-sim.yaml", jointd::HoldCompensation{})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(arm_tables, six_joints_compensated, "config/arm-sim.yaml", jointd::HoldCompensation{true, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
