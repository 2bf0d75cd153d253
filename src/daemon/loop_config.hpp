#pragma once
// From a validated config to what the control loop runs: its joints (tables, controllers,
// limits, models) and its setup. One place, for jointd and its tests. Start-up only (allocates).

#include <cstddef>
#include <functional>
#include <vector>

#include "config/daemon_config.hpp"
#include "loop/control_loop.hpp"

namespace jointd {

std::vector<LoopJoint> make_loop_joints(const DaemonConfig& config);
LoopSetup make_loop_setup(const DaemonConfig& config);
/// One table per joint of the config, joint j's from spec_of(j), with its model, the control
/// period and the hold compensation: a hold where the joints are, a resume after a fault, a
/// service move. Not real-time (allocates).
std::vector<TrajectoryTable> make_joint_tables(const DaemonConfig& config,
                                               const std::function<TrajectorySpec(std::size_t joint)>& spec_of);

}  // namespace jointd
