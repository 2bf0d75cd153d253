// What adaptation and learning cost per tick: one joint's control step (control/control_step.hpp,
// what jointd's loop and the simulator run per joint and tick) on the paper's move, without a hook,
// with the adaptive feedforward (window_ticks 10, the default, and 64, the most allowed: the
// estimator's work per tick grows with the window), and with an iterative-learning correction
// table. Only the step is timed: the measured states are precomputed (the paper's plant with I =
// 1.2 under the same controller), so that neither a plant nor a bus adds to the figures. After the
// benchmarks, a table of ns per tick side by side, each with its ratio to the step without a hook.
// Figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "control/control_step.hpp"
#include "model/lockstep_plant.hpp"

namespace {

using namespace jointd;

constexpr double kPeriodS = 0.001;
constexpr int kDelayTicks = 1;

struct Move {
  PendulumParams model{1.0, 1.0, 1.0};
  TrajectoryTable table{TrajectorySpec{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 1.0}}}, model, kPeriodS};
  PdGains gains{10.0, 10.0};
  std::vector<JointState> measured;  // the plant (I = 1.2) under the plain step, tick by tick

  Move() {
    ControlStep step(Controller(ControllerMode::combined, gains), JointLimits{}, model, kPeriodS);
    LockstepPlant plant({1.2, 1.0, 1.0}, JointState{}, kPeriodS, kDelayTicks, 2);
    for (std::size_t k = 0; k < table.size(); ++k) {
      measured.push_back(plant.state());
      plant.step(step.track(table, k, plant.state(), plant.state()).torque_nm);
    }
  }
};

const Move& move() {
  static const Move m;
  return m;
}

// Runs the step over the move again and again; a new pass restarts the estimator's window (as a new plan
// does), which the timing includes once per pass.
void run(benchmark::State& state, ControlStep& step, const IterativeLearning* learning) {
  const Move& m = move();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(step.track(m.table, k, m.measured[k], m.measured[k], learning).torque_nm);
    if (++k == m.table.size()) {
      k = 0;
      step.restart_adaptation();
    }
  }
  state.counters["ns_per_tick"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

ControlStep make_step(const StepAdaptation& adaptation = {}) {
  const Move& m = move();
  return ControlStep(Controller(ControllerMode::combined, m.gains), JointLimits{}, m.model, kPeriodS, adaptation);
}

void BM_StepPlain(benchmark::State& state) {
  ControlStep step = make_step();
  run(state, step, nullptr);
}
BENCHMARK(BM_StepPlain);

void BM_StepAdaptive(benchmark::State& state) {
  StepAdaptation a;
  a.settings.enabled = true;
  a.settings.window_ticks = static_cast<int>(state.range(0));
  a.settings.min_params = {0.5, 0.0, 0.0};
  a.settings.max_params = {2.0, 3.0, 3.0};
  a.delay_ticks = kDelayTicks;
  ControlStep step = make_step(a);
  run(state, step, nullptr);
}
BENCHMARK(BM_StepAdaptive)->ArgName("window_ticks")->Arg(10)->Arg(AdaptationSettings::kMaxWindowTicks);

void BM_StepLearning(benchmark::State& state) {
  const Move& m = move();
  LearningSettings s;
  s.repetitions = 5;
  IterativeLearning learning(s, m.model, m.gains, m.table, m.table.size(), kPeriodS, kDelayTicks);
  std::vector<double> error_rad;
  for (std::size_t k = 0; k < m.table.size(); ++k)
    error_rad.push_back(m.measured[k].position_rad - m.table.at(k).position_rad);
  learning.learn(error_rad);  // a correction that is not all zeros
  ControlStep step = make_step();
  run(state, step, &learning);
}
BENCHMARK(BM_StepLearning);

// Prints the usual console lines, and at the end the table of ns per tick with the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(OO_Tabular) {}  // no colour: the output goes into docs
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // CPU time (ns, the default unit): on a shared machine the wall time counts the others' work.
    // With --benchmark_repetitions, the median of the repetitions.
    for (const Run& r : runs)
      if (!r.error_occurred && (r.run_type == Run::RT_Iteration || r.aggregate_name == "median"))
        ns_per_tick_.emplace_back(r.run_name.str(), r.GetAdjustedCPUTime());
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (ns_per_tick_.empty() || ns_per_tick_.front().first != "BM_StepPlain") return;  // filtered out
    const double plain_ns = ns_per_tick_.front().second;
    std::printf("\n%-34s %12s %8s\n", "one joint's control step", "CPU ns/tick", "ratio");
    for (const auto& [name, ns] : ns_per_tick_) std::printf("%-34s %12.1f %8.2f\n", name.c_str(), ns, ns / plain_ns);
  }

 private:
  std::vector<std::pair<std::string, double>> ns_per_tick_;  // in the order run: BM_StepPlain first
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
