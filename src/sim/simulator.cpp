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
  std::vector<Controller> controllers;
  std::vector<TorqueLimiter> limiters;
  std::vector<AdaptiveFeedforward> adaptive;
  const std::size_t ticks = run_ticks(run);
  for (const SimJoint& j : run.joints) {
    tables.emplace_back(j.trajectory, j.model, run.control_period_s, run.compensation);
    plants.emplace_back(j.plant, JointState{j.trajectory.initial_position_rad, 0.0}, run.control_period_s,
                        run.delay_ticks, run.plant_substeps);
    controllers.emplace_back(run.controller, j.gains,
                             ControllerCompensation{run.compensation, j.model, run.control_period_s});
    limiters.emplace_back(j.limits, run.control_period_s);
    if (run.adaptation.enabled) adaptive.emplace_back(run.adaptation, j.model, run.control_period_s, run.delay_ticks);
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
      const TrajectorySample& desired = tables[j].at(k);
      const JointState measured = plants[j].state();
      ControlOutput u = controllers[j].compute(desired, measured);
      // Adaptation replaces the table's feedforward, learning adds its correction to it; both act
      // on the command, before the limits.
      double feedforward_change_nm = 0.0;
      if (!adaptive.empty()) {
        adaptive[j].observe(measured, tables[j]);
        feedforward_change_nm = adaptive[j].feedforward_nm(tables[j], k) - u.feedforward_nm;
      }
      if (learning) feedforward_change_nm += (*learning)[j].correction_nm(k);
      u.feedforward_nm += feedforward_change_nm;
      u.torque_nm += feedforward_change_nm;
      const LimitedTorque sent = limiters[j].apply(u.torque_nm);
      controllers[j].torque_sent(sent.torque_nm);
      if (sent.flags & kTorqueSaturated) ++result.joints[j].saturated_ticks;
      const double error = measured.position_rad - desired.position_rad;
      result.joints[j].metrics.add(error);
      rec.joints[j] = {desired.position_rad, measured.position_rad, measured.velocity_rad_s, error,
                       u.feedforward_nm,     u.feedback_nm,         sent.torque_nm,          u.torque_nm};
      plants[j].step(sent.torque_nm);
      if (!adaptive.empty()) {
        adaptive[j].command_sent(sent.torque_nm);
        rec.joints[j].estimate = adaptive[j].active_params();
      }
    }
    if (record_ticks) result.ticks.push_back(rec);
    result.duration_s = rec.time_s;
  }
  result.adaptive = !adaptive.empty();
  for (std::size_t j = 0; j < adaptive.size(); ++j) {
    result.joints[j].final_estimate = adaptive[j].estimate();
    result.joints[j].fell_back = adaptive[j].state() == AdaptationState::fallen_back;
    if (result.joints[j].fell_back)
      result.joints[j].fallback_time_s = static_cast<double>(adaptive[j].fallback_tick()) * run.control_period_s;
  }
  return result;
}

}  // namespace jointd
