#pragma once
// From a validated config to what the control loop runs: its joints (tables, controllers,
// limits, models) and its setup. One place, for jointd and its tests. Start-up only (allocates).
//
// Adaptation (`adaptation:`) runs in every mode, in the loop's control step, as jointsim runs it on
// the same file. Learning (`learning:`) does not run in a oneshot jointd: jointsim's learning run
// (sim/learning_run.hpp) repeats the move K times, each repetition from rest at the move's start —
// the arm is put back between them, which a running arm cannot be — so config loading refuses it
// (config/daemon_config.cpp), and learning in jointd is service mode's, across repetitions of a
// named trajectory, each plan bringing its correction tables (LoopPlan::learning).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "loop/control_loop.hpp"

namespace jointd {

std::vector<LoopJoint> make_loop_joints(const DaemonConfig& config);
LoopSetup make_loop_setup(const DaemonConfig& config);
/// One table per joint of the config, joint j's from spec_of(j), with the feedforward of its
/// model (the arm's, with `arm:`: trajectory/arm_tables.hpp), the control period and the hold compensation: a hold
/// where the joints are, a resume after a fault, a service move. Not real-time (allocates).
std::vector<TrajectoryTable> make_joint_tables(const DaemonConfig& config,
                                               const std::function<TrajectorySpec(std::size_t joint)>& spec_of);

/// jointd's start-up line: what it runs ("config/sim.yaml: 1 joint(s), combined controller,
/// 1000 Hz, 4500 ticks (4.500 s), then a controlled stop"; in service mode: on command over the
/// control socket, for as long as it runs), where its telemetry and flight records go.
std::string describe_run(const DaemonConfig& config);

}  // namespace jointd
