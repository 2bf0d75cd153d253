#pragma once
// The offline lock-step simulator: no wall clock. Every control tick k (t_k = k·period): read the
// plant state, run the arm's tick (loop/arm_tick.hpp: each joint's control step on its table, the
// faults and their reactions, the stops, on_complete — the same tick jointd's loop runs), hand the
// torque to the plant, which applies it with zero-order hold after delay_ticks and integrates one
// period with RK4 sub-steps. The error E_k = θ(t_k) − θ_d(t_k) of the ticks that track a trajectory
// feeds the metrics (not a controlled stop's), as in jointd's statistics.
//
// A run lasts run_ticks() ticks, or less when the tick halts the drives (a fault, the end with a
// quick stop or a controlled stop); a controlled stop under way at run_ticks() goes on to its end
// as if a stop signal came then (a hold, on_complete hold or a stop request's, ends at run_ticks()).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/adaptive_feedforward.hpp"
#include "control/control_step.hpp"
#include "control/controller.hpp"
#include "control/iterative_learning.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "control/tracking_metrics.hpp"
#include "loop/arm_tick.hpp"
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
  /// The torque limits, and the state limits whose violations are faults (as in jointd).
  JointLimits limits{};
  /// How the trajectory was checked against limits.max_torque_nm at loading (informative: the
  /// simulator runs `trajectory`, which is feasibility.spec when it was checked).
  TorqueFeasibility feasibility{};
};

/// A request a run receives at a tick, as jointd's loop takes it in that tick (studies and tests).
struct SimRequest {
  enum class Kind : std::uint8_t {
    stop_motion,     ///< jointctl stop: decelerate the desired trajectory to rest and hold there
    stop_signal,     ///< SIGTERM: the fault stop_requested
    emergency_stop,  ///< jointctl estop
  };
  std::size_t tick = 0;
  Kind kind = Kind::stop_motion;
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
  FaultSettings faults;           ///< the reactions to faults, as jointd's faults: block
  OnComplete on_complete = OnComplete::quick_stop;  ///< what the end of the trajectory does
  std::vector<SimRequest> requests;                 ///< what arrives from outside during the run, by tick
};

/// Ticks a run lasts: the longest trajectory's table plus the hold.
std::size_t run_ticks(const SimRun& run);

/// The run's controller model and simulated arm as ArmDynamics (own copies): arm_model and
/// arm_plant, or a PendulumArm of the joints' model and plant.
std::unique_ptr<ArmDynamics> model_dynamics(const SimRun& run);
std::unique_ptr<ArmDynamics> plant_dynamics(const SimRun& run);
/// Every joint's table of the run, with the feedforward of model_dynamics() (trajectory/arm_tables.hpp).
std::vector<TrajectoryTable> run_tables(const SimRun& run);

/// One tick, as recorded for CSV output: each joint's control step.
struct TickRecord {
  double time_s = 0.0;
  JointArray<StepOutput> joints;
};

struct JointResult {
  TrackingMetrics metrics;
  double theta_max_rad = 0.0;                ///< θ_max of the percent error
  std::size_t saturated_ticks = 0;           ///< ticks whose command was saturated or rate limited
  double peak_feedforward_nm = 0.0;          ///< max |u_ff| of the joint's table (what the move asks for)
  PendulumParams final_estimate{};           ///< adaptive runs: the estimate at the end
  bool fell_back = false;                    ///< adaptive runs: divergence switched it to the nominal model
  double fallback_time_s = 0.0;              ///< … at this time
  std::vector<double> repetition_e_max_rad;  ///< learning runs: E_max of repetition 1 … K
  double saturated_fraction() const noexcept {
    return metrics.count() ? static_cast<double>(saturated_ticks) / static_cast<double>(metrics.count()) : 0.0;
  }
};

struct SimResult {
  double duration_s = 0.0;  ///< last tick's time
  std::vector<JointResult> joints;
  std::vector<TickRecord> ticks;       ///< filled only when asked for
  bool adaptive = false;               ///< the run's feedforward adapted (StepOutput::estimate is the estimate)
  std::optional<DetectedFault> fault;  ///< the fault (a stop signal included) that ended the run, as jointd's
};

/// Runs the run (see the header comment). Preconditions: as validated by config loading.
/// `learning`, when given, holds one correction table per joint, added to u_ff.
SimResult simulate(const SimRun& run, bool record_ticks, const std::vector<IterativeLearning>* learning = nullptr);

}  // namespace jointd
