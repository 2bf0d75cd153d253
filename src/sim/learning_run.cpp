#include "sim/learning_run.hpp"

#include "trajectory/arm_tables.hpp"

namespace jointd {

SimResult simulate_learning(const SimRun& run, bool record_ticks) {
  const std::size_t ticks = run_ticks(run);
  std::vector<TrajectorySpec> specs;
  for (const SimJoint& j : run.joints) specs.push_back(j.trajectory);
  // The uncompensated tables of the run's model (the whole arm's with `arm:`).
  const std::vector<TrajectoryTable> tables = build_arm_tables(specs, *model_dynamics(run), run.control_period_s, {});
  std::vector<IterativeLearning> learners;
  for (std::size_t j = 0; j < run.joints.size(); ++j) {
    const SimJoint& joint = run.joints[j];
    learners.emplace_back(run.learning, joint.model, joint.gains, tables[j], ticks, run.control_period_s,
                          run.delay_ticks);
  }

  std::vector<std::vector<double>> e_max(run.joints.size());
  std::vector<double> error_rad(ticks);
  SimResult result;
  for (int rep = 1; rep <= run.learning.repetitions; ++rep) {
    result = simulate(run, true, &learners);
    for (std::size_t j = 0; j < learners.size(); ++j) {
      e_max[j].push_back(result.joints[j].metrics.e_max_rad());
      for (std::size_t k = 0; k < ticks; ++k) error_rad[k] = result.ticks[k].joints[j].error_rad();
      if (rep < run.learning.repetitions) learners[j].learn(error_rad);
    }
  }
  for (std::size_t j = 0; j < learners.size(); ++j) result.joints[j].repetition_e_max_rad = e_max[j];
  if (!record_ticks) result.ticks.clear();
  return result;
}

SimResult simulate_run(const SimRun& run, bool record_ticks) {
  return run.learning.enabled() ? simulate_learning(run, record_ticks) : simulate(run, record_ticks);
}

}  // namespace jointd
