#pragma once
// From a validated config to what the control loop runs: its joints (tables, controllers,
// limits, models) and its setup. One place, for jointd and its tests. Start-up only (allocates).

#include <vector>

#include "config/daemon_config.hpp"
#include "loop/control_loop.hpp"

namespace jointd {

std::vector<LoopJoint> make_loop_joints(const DaemonConfig& config);
LoopSetup make_loop_setup(const DaemonConfig& config);
/// After a fault: each joint's remaining trajectory, elapsed_s into it, from where it is now.
std::vector<TrajectoryTable> make_resume_tables(const DaemonConfig& config, double elapsed_s,
                                                const JointArray<hal::JointFeedback>& now);

}  // namespace jointd
