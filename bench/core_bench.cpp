// Simulator and trajectory-table speed: jointsim on config/paper.yaml must take well under 1 s.
#include <benchmark/benchmark.h>

#include "config/simulation_config.hpp"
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

}  // namespace

BENCHMARK_MAIN();
