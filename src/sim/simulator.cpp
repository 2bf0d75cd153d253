#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "sim/lockstep_plant.hpp"

namespace jointd {

std::size_t run_ticks(const SimRun& run) noexcept {
  std::size_t ticks = 0;
  for (const SimJoint& j : run.joints) ticks = std::max(ticks, trajectory_ticks(j.trajectory, run.control_period_s));
  return ticks + static_cast<std::size_t>(std::llround(run.hold_s / run.control_period_s));
}

SimResult simulate(const SimRun& run, bool record_ticks) {
  const std::size_t n = run.joints.size();
  std::vector<TrajectoryTable> tables;
  std::vector<LockstepPlant> plants;
  std::vector<Controller> controllers;
  std::vector<TorqueLimiter> limiters;
  const std::size_t ticks = run_ticks(run);
  for (const SimJoint& j : run.joints) {
    tables.emplace_back(j.trajectory, j.model, run.control_period_s, run.compensation);
    plants.emplace_back(j.plant, JointState{j.trajectory.initial_position_rad, 0.0}, run.control_period_s,
                        run.delay_ticks, run.plant_substeps);
    controllers.emplace_back(run.controller, j.gains,
                             ControllerCompensation{run.compensation, j.model, run.control_period_s});
    limiters.emplace_back(j.limits, run.control_period_s);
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
      const ControlOutput u = controllers[j].compute(desired, measured);
      const LimitedTorque sent = limiters[j].apply(u.torque_nm);
      controllers[j].torque_sent(sent.torque_nm);
      if (sent.flags & kTorqueSaturated) ++result.joints[j].saturated_ticks;
      const double error = measured.position_rad - desired.position_rad;
      result.joints[j].metrics.add(error);
      rec.joints[j] = {desired.position_rad, measured.position_rad, measured.velocity_rad_s, error,
                       u.feedforward_nm,     u.feedback_nm,         sent.torque_nm,          u.torque_nm};
      plants[j].step(sent.torque_nm);
    }
    if (record_ticks) result.ticks.push_back(rec);
    result.duration_s = rec.time_s;
  }
  return result;
}

}  // namespace jointd
