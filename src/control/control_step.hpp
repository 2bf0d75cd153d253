#pragma once
// One joint's control step, the one per-tick computation that jointd's loop (loop/control_loop.hpp)
// and the offline simulator (sim/simulator.hpp) both run, so that they cannot drift apart:
//
//   table sample k + measured state → controller → feedforward hook → limits → torque to send
//
// The feedforward hook is optional, per joint, and acts on the command before the limits:
//   adaptation  replaces the table's u_ff by the adaptive estimate's (control/adaptive_feedforward.hpp);
//   learning    adds the correction c[k] of an IterativeLearning table (control/iterative_learning.hpp).
// What stays the caller's, around the step: the ramp-in after a resume (command_scale scales the
// controller's and the hook's output together), and a stop profile's samples (track_sample(): no
// table, so no hook).
//
// Saturation is counted one way for every caller: a tick is saturated when the limiter saturated
// *or* rate limited the command (StepOutput::saturated()).
//
// Adaptation: the estimator is told the table and its tick k of every track(), and records the
// state and torque of track_sample() ticks too, so that its history is every tick's:
// a new table (a plan taken, tracking after a stop profile) restarts its regression window
// there, keeping the estimate (control/adaptive_feedforward.hpp), and no row mixes two tables.
//
// After construction every method is noexcept, allocation-free and bounded in time: real-time
// safe. Construction does not allocate either (the adaptive estimator is fixed-size).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "control/adaptive_feedforward.hpp"
#include "control/controller.hpp"
#include "control/iterative_learning.hpp"
#include "control/joint_limits.hpp"
#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// One joint's tick as computed: what telemetry shows and the caller sends.
struct StepOutput {
  double desired_rad = 0.0;      ///< θ_d of the sample tracked (the stop's: its own)
  double position_rad = 0.0;     ///< measured
  double velocity_rad_s = 0.0;   ///< measured
  double feedforward_nm = 0.0;   ///< u_ff as applied: the table's, the estimate's, + c[k]; × command_scale
  double feedback_nm = 0.0;      ///< u_fb as applied, × command_scale
  double command_nm = 0.0;       ///< u as asked, before the limits
  double torque_nm = 0.0;        ///< u as sent, after the limits
  std::uint8_t limit_flags = 0;  ///< TorqueLimitFlag bits
  /// Adaptive joints: the parameters the feedforward used this tick (the estimate, or the nominal
  /// model after a fall-back); otherwise the model the step was built with.
  PendulumParams estimate{};

  double error_rad() const noexcept { return position_rad - desired_rad; }  ///< θ − θ_d
  bool saturated() const noexcept { return (limit_flags & (kTorqueSaturated | kTorqueRateLimited)) != 0; }
};

/// The adaptive part of a step: what an AdaptiveFeedforward is built from besides the model.
struct StepAdaptation {
  AdaptationSettings settings;  ///< settings.enabled false: no adaptation
  /// The command delay the estimator pairs measurements and commands over (the plant's or the
  /// drive's real delay, not the compensation's assumption).
  int delay_ticks = 0;
};

class ControlStep {
 public:
  /// `model`: the controller's model (the adaptation's nominal starting estimate).
  /// Preconditions: as validated by config loading (period_s > 0, adaptation settings in range).
  ControlStep(const Controller& controller, const JointLimits& limits, const PendulumParams& model, double period_s,
              const StepAdaptation& adaptation = {}) noexcept;

  /// Tracking: sample k of `table`, the hook applied. `learning`, when given, adds its c[k].
  /// `fed_back`: what the feedback acts on, the measured state or, for a compensated controller,
  /// the state predicted at t_{k+d} (control/arm_predictor.hpp); `measured` is what the error,
  /// the adaptation and the output show.
  const StepOutput& track(const TrajectoryTable& table, std::size_t k, const JointState& measured,
                          const JointState& fed_back, const IterativeLearning* learning = nullptr,
                          double command_scale = 1.0) noexcept;
  /// Tracking a sample that is not a table's (a stop profile): the controller and the limits, no
  /// hook (the table's feedforward of the sample is used as it is).
  const StepOutput& track_sample(const TrajectorySample& desired, const JointState& measured,
                                 const JointState& fed_back, double command_scale = 1.0) noexcept;

  /// The last tick's output.
  const StepOutput& output() const noexcept { return out_; }
  /// The last torque sent (the rate limit's start).
  double last_torque_nm() const noexcept { return limiter_.last_nm(); }
  /// Starts the rate limit from `torque_nm` (what the drive applies now, e.g. 0 after enabling).
  void reset_limiter(double torque_nm) noexcept { limiter_.reset(torque_nm); }
  /// A new run after the drive was halted (a resume): the estimator keeps its estimate and
  /// restarts its history (AdaptiveFeedforward::restart()).
  void restart_adaptation() noexcept;

  const Controller& controller() const noexcept { return controller_; }
  /// The adaptive estimator, if the joint adapts.
  const AdaptiveFeedforward* adaptive() const noexcept { return adaptive_ ? &*adaptive_ : nullptr; }

 private:
  void limit_and_send(double command_nm, const JointState& measured) noexcept;
  // The adaptive estimator's history of a tick without a table.
  void record_off_table(const JointState& measured) noexcept;

  Controller controller_;
  TorqueLimiter limiter_;
  PendulumParams model_;
  std::optional<AdaptiveFeedforward> adaptive_;
  StepOutput out_{};
};

}  // namespace jointd
