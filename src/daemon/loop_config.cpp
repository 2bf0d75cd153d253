#include "daemon/loop_config.hpp"

#include <cmath>

#include <spdlog/fmt/fmt.h>

#include "trajectory/arm_tables.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

std::vector<LoopJoint> make_loop_joints(const DaemonConfig& config) {
  std::vector<TrajectoryTable> tables =
      make_joint_tables(config, [&](std::size_t j) { return config.joints[j].trajectory; });
  std::vector<LoopJoint> joints;
  for (std::size_t i = 0; i < config.joints.size(); ++i) {
    const DaemonJoint& j = config.joints[i];
    joints.push_back(
        {std::move(tables[i]), Controller(config.controller, j.gains, config.compensation.enabled), j.limits, j.model});
  }
  return joints;
}

LoopSetup make_loop_setup(const DaemonConfig& config) {
  LoopSetup setup;
  setup.period = seconds_to_ns(config.control_period_s);
  setup.spin = std::chrono::microseconds(config.realtime.spin_us);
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
  setup.adaptation = {config.adaptation, config.command_delay_ticks()};
  setup.arm = config.arm_model;
  return setup;
}

std::vector<TrajectoryTable> make_joint_tables(const DaemonConfig& config,
                                               const std::function<TrajectorySpec(std::size_t joint)>& spec_of) {
  std::vector<TrajectorySpec> specs;
  for (std::size_t j = 0; j < config.joints.size(); ++j) specs.push_back(spec_of(j));
  return build_arm_tables(specs, *config.controller_dynamics(), config.control_period_s, config.compensation);
}

std::string describe_run(const DaemonConfig& config) {
  std::string what;
  if (config.mode == DaemonMode::service) {
    what = "service mode: holds where the joints are and moves on command (socket " + config.service.socket_path +
           ") until SIGTERM";
  } else {
    const std::size_t ticks = config.total_ticks();
    const char* then = config.on_complete == OnComplete::hold              ? ", then holding the target until SIGTERM"
                       : config.on_complete == OnComplete::controlled_stop ? ", then a controlled stop"
                                                                           : ", then a quick stop";
    what = fmt::format("{} ticks ({:.3f} s){}", ticks, static_cast<double>(ticks) * config.control_period_s, then);
  }
  const std::string telemetry = config.telemetry.csv_path.empty() ? "telemetry off (no telemetry.csv_path)"
                                                                  : "telemetry to " + config.telemetry.csv_path;
  const std::string flight = config.flight_recorder.directory.empty()
                                 ? "flight recorder off"
                                 : "flight records to " + config.flight_recorder.directory;
  return fmt::format("{}: {} joint(s), {} controller, {:.0f} Hz, {}; {}, {}", config.path, config.joints.size(),
                     to_string(config.controller), 1.0 / config.control_period_s, what, telemetry, flight);
}

}  // namespace jointd
