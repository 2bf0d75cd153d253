#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "model/lockstep_plant.hpp"

namespace jointd {

std::size_t run_ticks(const SimRun& run) {
  std::size_t ticks = 0;
  for (const SimJoint& j : run.joints) ticks = std::max(ticks, trajectory_ticks(j.trajectory, run.control_period_s));
  return ticks + static_cast<std::size_t>(std::llround(run.hold_s / run.control_period_s));
}

SimResult simulate(const SimRun& run, bool record_ticks, const std::vector<IterativeLearning>* learning) {
  const std::size_t n = run.joints.size();
  std::vector<TrajectoryTable> tables;
  std::vector<LockstepPlant> plants;
  std::vector<ControlStep> steps;
  const std::size_t ticks = run_ticks(run);
  const StepAdaptation adaptation{run.adaptation, run.delay_ticks};
  for (const SimJoint& j : run.joints) {
    tables.emplace_back(j.trajectory, j.model, run.control_period_s, run.compensation);
    plants.emplace_back(j.plant, JointState{j.trajectory.initial_position_rad, 0.0}, run.control_period_s,
                        run.delay_ticks, run.plant_substeps);
    steps.emplace_back(Controller(run.controller, j.gains,
                                  ControllerCompensation{run.compensation, j.model, run.control_period_s}),
                       j.limits, j.model, run.control_period_s, adaptation);
  }

  SimResult result;
  result.joints.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    result.joints[j].theta_max_rad = tables[j].max_excursion_rad();
    result.joints[j].peak_feedforward_nm = tables[j].peak_feedforward_nm();
  }
  if (record_ticks) result.ticks.reserve(ticks);

  for (std::size_t k = 0; k < ticks; ++k) {
    TickRecord rec{static_cast<double>(k) * run.control_period_s, JointArray<JointTick>(n)};
    for (std::size_t j = 0; j < n; ++j) {
      const StepOutput& out = steps[j].track(tables[j], k, plants[j].state(), learning ? &(*learning)[j] : nullptr);
      if (out.saturated()) ++result.joints[j].saturated_ticks;
      result.joints[j].metrics.add(out.error_rad);
      rec.joints[j] = {out.desired_rad,    out.position_rad, out.velocity_rad_s, out.error_rad,   out.feedforward_nm,
                       out.feedback_nm,    out.torque_nm,    out.command_nm,     out.limit_flags, out.estimate};
      plants[j].step(out.torque_nm);
    }
    if (record_ticks) result.ticks.push_back(rec);
    result.duration_s = rec.time_s;
  }
  result.adaptive = run.adaptation.enabled;
  for (std::size_t j = 0; j < n && result.adaptive; ++j) {
    const AdaptiveFeedforward& a = *steps[j].adaptive();
    result.joints[j].final_estimate = a.estimate();
    result.joints[j].fell_back = a.state() == AdaptationState::fallen_back;
    if (result.joints[j].fell_back)
      result.joints[j].fallback_time_s = static_cast<double>(a.fallback_tick()) * run.control_period_s;
  }
  return result;
}

}  // namespace jointd
