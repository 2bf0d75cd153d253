#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "model/lockstep_plant.hpp"
#include "model/pendulum_arm.hpp"
#include "trajectory/arm_tables.hpp"

namespace jointd {

std::size_t run_ticks(const SimRun& run) {
  std::size_t ticks = 0;
  for (const SimJoint& j : run.joints) ticks = std::max(ticks, trajectory_ticks(j.trajectory, run.control_period_s));
  return ticks + static_cast<std::size_t>(std::llround(run.hold_s / run.control_period_s));
}

std::unique_ptr<ArmDynamics> model_dynamics(const SimRun& run) {
  if (run.arm_model) return run.arm_model->clone();
  std::vector<PendulumParams> joints;
  for (const SimJoint& j : run.joints) joints.push_back(j.model);
  return std::make_unique<PendulumArm>(std::move(joints));
}

std::unique_ptr<ArmDynamics> plant_dynamics(const SimRun& run) {
  if (run.arm_plant) return run.arm_plant->clone();
  std::vector<PendulumParams> joints;
  for (const SimJoint& j : run.joints) joints.push_back(j.plant);
  return std::make_unique<PendulumArm>(std::move(joints));
}

std::vector<TrajectoryTable> run_tables(const SimRun& run) {
  std::vector<TrajectorySpec> specs;
  for (const SimJoint& j : run.joints) specs.push_back(j.trajectory);
  return build_arm_tables(specs, *model_dynamics(run), run.control_period_s, run.compensation);
}

SimResult simulate(const SimRun& run, bool record_ticks, const std::vector<IterativeLearning>* learning) {
  const std::size_t n = run.joints.size();
  const std::vector<TrajectoryTable> tables = run_tables(run);
  std::vector<JointState> initial;
  for (const SimJoint& j : run.joints) initial.push_back({j.trajectory.initial_position_rad, 0.0});
  LockstepPlant plant(*plant_dynamics(run), initial, run.control_period_s, run.delay_ticks, run.plant_substeps);
  std::vector<ControlStep> steps;
  const std::size_t ticks = run_ticks(run);
  const StepAdaptation adaptation{run.adaptation, run.delay_ticks};
  std::vector<double> torque_nm(n);
  for (const SimJoint& j : run.joints) {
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
      const StepOutput& out = steps[j].track(tables[j], k, plant.state(j), learning ? &(*learning)[j] : nullptr);
      if (out.saturated()) ++result.joints[j].saturated_ticks;
      result.joints[j].metrics.add(out.error_rad);
      rec.joints[j] = {out.desired_rad,    out.position_rad, out.velocity_rad_s, out.error_rad,   out.feedforward_nm,
                       out.feedback_nm,    out.torque_nm,    out.command_nm,     out.limit_flags, out.estimate};
      torque_nm[j] = out.torque_nm;
    }
    plant.step(torque_nm);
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
