#pragma once
// The offline lock-step simulator: no wall clock. Every control tick k (t_k = k·period):
// read the plant state, run each joint's control step (control/control_step.hpp: the controller
// on the precomputed table, the adaptation or learning hook, the joint's torque limits —
// saturation, rate limit — the same step jointd's loop runs), hand the torque to the plant, which
// applies it with zero-order hold after delay_ticks and integrates one period with RK4 sub-steps.
// The error E_k = θ(t_k) − θ_d(t_k) feeds the metrics.
//
// Since the step is shared, a tick counts as saturated when its command was saturated *or* rate
// limited, as in jointd's loop (before, the simulator counted saturation only); a run without a
// rate limit counts as before.

#include <memory>
#include <string>
#include <vector>

#include "control/adaptive_feedforward.hpp"
#include "control/control_step.hpp"
#include "control/controller.hpp"
#include "control/iterative_learning.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "control/tracking_metrics.hpp"
#include "model/arm_dynamics.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint of a simulated experiment: the true plant, the controller's model of it, gains and
/// the desired trajectory. The plant starts at rest at the trajectory's initial position.
struct SimJoint {
  PendulumParams plant;
  PendulumParams model;
  PdGains gains;
  TrajectorySpec trajectory;
  /// Only the torque limits act here; the state limits are the daemon's faults, not simulated.
  JointLimits limits{};
  /// How the trajectory was checked against limits.max_torque_nm at loading (informative: the
  /// simulator runs `trajectory`, which is feasibility.spec when it was checked).
  TorqueFeasibility feasibility{};
};

struct SimRun {
  std::string scenario;
  std::string title;  ///< heading of the scenario's table
  ControllerMode controller = ControllerMode::combined;
  double control_period_s = 0.001;
  int delay_ticks = 0;
  int plant_substeps = 10;  ///< RK4 steps per control period
  double hold_s = 0.0;      ///< the run goes on this long after the longest trajectory ends
  /// Off: the paper's controller. On: tables and controllers anticipate the hold and the delay
  /// compensation.delay_ticks (which may differ from the plant's delay_ticks, to study a mismatch).
  HoldCompensation compensation{};
  std::vector<SimJoint> joints;
  /// With an `arm:` model (config/arm_config.hpp), the controller's model of the whole arm (the
  /// tables' feedforward) and the simulated arm, joints in chain order; null: every joint its own
  /// pendulum, SimJoint::model and SimJoint::plant.
  std::shared_ptr<const ArmDynamics> arm_model{};
  std::shared_ptr<const ArmDynamics> arm_plant{};
  AdaptationSettings adaptation;  ///< enabled: the feedforward is adaptive (control/adaptive_feedforward.hpp)
  LearningSettings learning;      ///< enabled: run by simulate_learning (sim/learning_run.hpp)
};

/// Ticks a run lasts: the longest trajectory's table plus the hold.
std::size_t run_ticks(const SimRun& run);

/// The run's controller model and simulated arm as ArmDynamics (own copies): arm_model and
/// arm_plant, or a PendulumArm of the joints' model and plant.
std::unique_ptr<ArmDynamics> model_dynamics(const SimRun& run);
std::unique_ptr<ArmDynamics> plant_dynamics(const SimRun& run);
/// Every joint's table of the run, with the feedforward of model_dynamics() (trajectory/arm_tables.hpp).
std::vector<TrajectoryTable> run_tables(const SimRun& run);

/// One joint at one tick, as recorded for CSV output.
struct JointTick {
  double desired_rad = 0.0;
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double error_rad = 0.0;
  double feedforward_nm = 0.0;
  double feedback_nm = 0.0;
  double torque_nm = 0.0;     ///< u as sent, after the limits
  double command_nm = 0.0;    ///< u as the controller asked, before the limits
  std::uint8_t limit_flags = 0;  ///< TorqueLimitFlag bits (control/joint_limits.hpp)
  PendulumParams estimate{};  ///< adaptive runs: the parameters the feedforward used; else the model
};

struct TickRecord {
  double time_s = 0.0;
  JointArray<JointTick> joints;
};

struct JointResult {
  TrackingMetrics metrics;
  double theta_max_rad = 0.0;  ///< θ_max of the percent error
  std::size_t saturated_ticks = 0;  ///< ticks whose command was saturated or rate limited
  double peak_feedforward_nm = 0.0;  ///< max |u_ff| of the joint's table (what the move asks for)
  PendulumParams final_estimate{};  ///< adaptive runs: the estimate at the end
  bool fell_back = false;           ///< adaptive runs: divergence switched it to the nominal model
  double fallback_time_s = 0.0;     ///< … at this time
  std::vector<double> repetition_e_max_rad;  ///< learning runs: E_max of repetition 1 … K
  double saturated_fraction() const noexcept {
    return metrics.count() ? static_cast<double>(saturated_ticks) / static_cast<double>(metrics.count()) : 0.0;
  }
};

struct SimResult {
  double duration_s = 0.0;  ///< last tick's time
  std::vector<JointResult> joints;
  std::vector<TickRecord> ticks;  ///< filled only when asked for
  bool adaptive = false;          ///< the run's feedforward adapted (JointTick::estimate is set)
};

/// Runs until the longest joint trajectory ends, plus hold_s. Preconditions: as validated by config loading.
/// `learning`, when given, holds one correction table per joint, added to u_ff.
SimResult simulate(const SimRun& run, bool record_ticks, const std::vector<IterativeLearning>* learning = nullptr);

}  // namespace jointd
