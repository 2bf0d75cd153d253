#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "model/lockstep_plant.hpp"
#include "model/pendulum_arm.hpp"
#include "trajectory/arm_tables.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

namespace {

// The tick's set-up for an offline run: what make_loop_setup gives jointd for the same file.
LoopSetup tick_setup(const SimRun& run, std::size_t hold_ticks) {
  LoopSetup setup;
  setup.period = seconds_to_ns(run.control_period_s);
  setup.hold_ticks = hold_ticks;
  setup.faults = run.faults;
  setup.compensation = run.compensation;
  setup.on_complete = run.on_complete;
  setup.adaptation = {run.adaptation, run.delay_ticks};
  return setup;
}

}  // namespace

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
  std::vector<LoopJoint> joints;
  std::vector<JointState> initial;
  const std::size_t ticks = run_ticks(run);
  std::size_t longest = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const SimJoint& sj = run.joints[j];
    longest = std::max(longest, tables[j].size());
    // The caller's correction tables, not owned (an aliasing pointer with no owner).
    std::shared_ptr<const IterativeLearning> learned;
    if (learning) learned = std::shared_ptr<const IterativeLearning>(std::shared_ptr<void>(), &(*learning)[j]);
    joints.push_back({tables[j], Controller(run.controller, sj.gains, run.compensation.enabled), sj.limits, sj.model,
                      std::move(learned)});
    initial.push_back({sj.trajectory.initial_position_rad, 0.0});
  }

  SimResult result;
  result.joints.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    result.joints[j].theta_max_rad = joints[j].table.max_excursion_rad();
    result.joints[j].peak_feedforward_nm = joints[j].table.peak_feedforward_nm();
  }
  if (record_ticks) result.ticks.reserve(ticks);

  LockstepPlant plant(*plant_dynamics(run), initial, run.control_period_s, run.delay_ticks, run.plant_substeps);
  LoopSetup setup = tick_setup(run, ticks - longest);
  setup.arm = run.arm_model;
  ArmTick arm(std::move(joints), setup);
  arm.start_run();
  ArmTickInput in;
  for (std::size_t k = 0;; ++k) {
    const bool stopping = arm.mode() == ArmMode::controlled_stop;
    if (k >= ticks && !stopping) break;
    for (std::size_t j = 0; j < n; ++j) arm.feedback()[j] = {plant.state(j), plant.applied_torque_nm(j), true};
    in.emergency_stop = false;
    in.stop_signal = k >= ticks;  // a controlled stop under way goes on to its end
    for (const SimRequest& r : run.requests) {
      if (r.tick != k) continue;
      if (r.kind == SimRequest::Kind::stop_motion) ++in.stop_id;
      if (r.kind == SimRequest::Kind::stop_signal) in.stop_signal = true;
      if (r.kind == SimRequest::Kind::emergency_stop) in.emergency_stop = true;
    }
    const ArmTickOutput& out = arm.tick(in);
    TickRecord rec{out.sample.time_s, JointArray<StepOutput>(n)};
    for (std::size_t j = 0; j < n; ++j) {
      const StepOutput& t = out.sample.joints[j].step;
      if (t.saturated()) ++result.joints[j].saturated_ticks;
      if (out.record.tracked & (1u << j)) result.joints[j].metrics.add(out.record.error_rad[j]);
      rec.joints[j] = t;
    }
    if (out.write) plant.step({out.torque_nm.begin(), n});
    if (record_ticks) result.ticks.push_back(rec);
    result.duration_s = rec.time_s;
    if (out.end) break;
  }
  result.fault = arm.fault();
  result.adaptive = run.adaptation.enabled;
  for (std::size_t j = 0; j < n && result.adaptive; ++j) {
    const AdaptiveFeedforward& a = *arm.step(j).adaptive();
    result.joints[j].final_estimate = a.estimate();
    result.joints[j].fell_back = a.state() == AdaptationState::fallen_back;
    if (result.joints[j].fell_back)
      result.joints[j].fallback_time_s = static_cast<double>(a.fallback_tick()) * run.control_period_s;
  }
  return result;
}

}  // namespace jointd
