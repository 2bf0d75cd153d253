#include "daemon/loop_config.hpp"

#include <cmath>

namespace jointd {

namespace {
std::chrono::nanoseconds seconds_to_ns(double s) { return std::chrono::nanoseconds(std::llround(s * 1e9)); }
}  // namespace

std::vector<LoopJoint> make_loop_joints(const DaemonConfig& config) {
  std::vector<LoopJoint> joints;
  for (const DaemonJoint& j : config.joints)
    joints.push_back({TrajectoryTable(j.trajectory, j.model, config.control_period_s, config.compensation),
                      Controller(config.controller, j.gains,
                                 ControllerCompensation{config.compensation, j.model, config.control_period_s}),
                      j.limits, j.model});
  return joints;
}

LoopSetup make_loop_setup(const DaemonConfig& config) {
  LoopSetup setup;
  setup.period = seconds_to_ns(config.control_period_s);
  if (config.backend == Backend::can) {
    setup.max_bad_io_ticks = static_cast<std::uint32_t>(config.can.max_bad_io_ticks);
  }
  std::size_t longest = 0;
  for (const DaemonJoint& j : config.joints)
    longest = std::max(longest, trajectory_ticks(j.trajectory, config.control_period_s));
  setup.hold_ticks = config.total_ticks() - longest;
  setup.overrun = {static_cast<std::uint32_t>(config.overrun.max_consecutive),
                   static_cast<std::uint32_t>(config.overrun.max_in_window),
                   static_cast<std::uint32_t>(config.overrun.window_ticks)};
  setup.faults = config.faults;
  setup.service = config.mode == DaemonMode::service;
  setup.queued_plans = config.service.max_queued_moves + 1;  // the queue, and a move offered while one ends
  setup.compensation = config.compensation;
  setup.on_complete = config.on_complete;
  // The estimator pairs each measurement with the command that acted: the delay the plant or the
  // drives really have, as jointsim simulates this file.
  setup.adaptation = {config.adaptation, to_sim_run(config).delay_ticks};
  return setup;
}

std::vector<TrajectoryTable> make_joint_tables(const DaemonConfig& config,
                                               const std::function<TrajectorySpec(std::size_t joint)>& spec_of) {
  std::vector<TrajectoryTable> tables;
  for (std::size_t j = 0; j < config.joints.size(); ++j)
    tables.emplace_back(spec_of(j), config.joints[j].model, config.control_period_s, config.compensation);
  return tables;
}

}  // namespace jointd
