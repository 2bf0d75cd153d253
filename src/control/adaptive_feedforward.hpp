#pragma once
// Adaptive inverse-dynamics feedforward: the model's parameters p = [I, b, mgl_e] are estimated
// online by recursive least squares with forgetting on the window-integrated equation of motion
// (model/pendulum_regressor.hpp), and the feedforward is φ_dᵀ·p̂ on the desired trajectory.
// The update uses instrumental variables: the same window row of the desired trajectory is the
// instrument z (gain P·z/(λ + φᵀ·P·z)), so that measurement noise in the regressor φ neither
// biases p̂ nor makes it drift while the arm rests, when φ holds little but noise.
//
// Per tick, every tick the joint's command is computed, in this order:
//   observe(x, table, k)    tracking tick k of `table`: the measured state; updates p̂ from the
//     or observe_off_table(x)  window that ends now, pairing each period with the command that
//                           acted over it (delay_ticks); off a table (a stop profile's sample, a
//                           controlled stop) the state and command are recorded, p̂ is not updated
//   feedforward_nm(table,k) u_ff for the command of tick k (tracking ticks)
//   command_sent(u)         the torque actually sent (after any limits), every tick
//
// Tables: a regression row pairs the measured window with the same window of the desired
// trajectory (the instrument), so a row must lie within one table's consecutive ticks. observe()
// restarts the window whenever the table is not the previous tick's, or k is not its k + 1 (a
// new plan from k = 0, tracking again after a stop profile): p̂, P and the error RMS are kept, the
// rows start again W ticks into the new table, and the commands acting over them are the ones
// really sent before (recorded every tick). restart() does the same after the drive was halted
// (a resume): the history is cleared, the commands before it are 0, as at construction — the rows
// are then those of a new estimator started from p̂.
//
// The command of tick k acts over [t_{k+d}, t_{k+d+1}] (d = delay_ticks, zero-order hold), so the
// feedforward is the mean of φ_d over that period, the table's IntervalMean of sample k+d
// (trajectory/trajectory_table.hpp, the same mean HoldCompensation's feedforward is made of; the
// table holds its end), times p̂: the delay and the hold are compensated from the precomputed
// table at no cost.
//
// Safeguards: every update is projected onto the configured bounds; forgetting pauses while
// trace(P) is above its cap (no covariance wind-up while the arm rests); and on divergence — a
// non-finite value, or the RMS of the a-priori prediction error above its limit — the estimator
// falls back to the nominal model for good (state() reports it) until reset().
//
// After construction every method is noexcept and allocation-free (fixed-size Eigen types):
// real-time safe.

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "model/pendulum.hpp"
#include "model/pendulum_regressor.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// Off by default. See docs/config.md (`adaptation`).
struct AdaptationSettings {
  static constexpr int kMaxWindowTicks = 64;

  bool enabled = false;
  double forgetting_factor = 0.999;             ///< λ in (0, 1]: memory of about 1/(1−λ) updates
  int window_ticks = 10;                        ///< W: periods each regression row integrates over, 1…kMaxWindowTicks
  double initial_covariance = 10.0;             ///< P₀ = this·identity, in the parameters' units squared
  double max_covariance_trace = 100.0;          ///< forgetting pauses while trace(P) is above this
  PendulumParams min_params{0.1, 0.0, 0.0};     ///< projection bounds, lower
  PendulumParams max_params{10.0, 10.0, 10.0};  ///< projection bounds, upper
  double max_prediction_error_nm = 1.0;         ///< RMS a-priori prediction error that counts as divergence
  int prediction_error_window_ticks = 100;      ///< time constant (updates) of that RMS
};

enum class AdaptationState : std::uint8_t { adapting, fallen_back };
inline constexpr std::size_t kAdaptationStateCount = 2;

class AdaptiveFeedforward {
 public:
  /// Preconditions (config validation): period_s > 0, 0 ≤ delay_ticks ≤ 15, the settings in
  /// their documented ranges, nominal within the bounds (it is the starting estimate).
  AdaptiveFeedforward(const AdaptationSettings& settings, const PendulumParams& nominal, double period_s,
                      int delay_ticks) noexcept;

  /// `table`, `k`: the desired trajectory and the tick of it tracked now (the instrument of the
  /// regression). `table` must stay alive and unchanged while it is the one tracked.
  void observe(const JointState& measured, const TrajectoryTable& table, std::size_t k) noexcept;
  /// A tick without a table (its command not the estimator's): recorded, no update, and the
  /// next observe() starts a new window.
  void observe_off_table(const JointState& measured) noexcept;
  double feedforward_nm(const TrajectoryTable& table, std::size_t k) const noexcept;
  void command_sent(double torque_nm) noexcept;

  /// The current estimate (frozen at its last value after a fall-back).
  PendulumParams estimate() const noexcept { return to_params(estimate_); }
  /// The parameters the feedforward uses: the estimate, or the nominal model after a fall-back.
  PendulumParams active_params() const noexcept;
  AdaptationState state() const noexcept { return state_; }
  double prediction_error_rms_nm() const noexcept;
  /// The tick (counted from the first observe()) at which it fell back; meaningful only then.
  std::uint64_t fallback_tick() const noexcept { return fallback_tick_; }
  /// Back to the nominal model and P₀, history cleared: a new run.
  void reset() noexcept;
  /// History cleared (the drive applied 0 before the next tick), p̂, P and the state kept: a
  /// new run of the same arm after a halt.
  void restart() noexcept;
  /// The last regression row formed and its instrument; valid once rows_formed() > 0.
  const RegressionRow& last_row() const noexcept { return last_row_; }
  const PendulumVector& last_instrument() const noexcept { return last_instrument_; }
  /// Rows formed since construction or reset().
  std::uint64_t rows_formed() const noexcept { return rows_formed_; }

 private:
  static constexpr std::size_t kRing = 128;  // > kMaxWindowTicks + max delay + 1, a power of two

  void update(const RegressionRow& row, const PendulumVector& instrument) noexcept;
  void fall_back() noexcept;

  AdaptationSettings settings_;
  PendulumVector nominal_;
  PendulumVector lower_, upper_;
  double period_s_;
  int delay_ticks_;

  PendulumVector estimate_;
  Eigen::Matrix3d covariance_;
  double mean_sq_error_nm2_ = 0.0;
  AdaptationState state_ = AdaptationState::adapting;
  std::uint64_t fallback_tick_ = 0;

  std::uint64_t ticks_since_reset_ = 0;  // observe*() calls: fallback_tick()'s clock
  // The history since construction, reset() or restart(), one entry per tick.
  std::uint64_t ticks_ = 0;
  std::uint64_t commands_sent_ = 0;
  // The table tracked, and where in the history its consecutive ticks began.
  const TrajectoryTable* table_ = nullptr;
  std::size_t last_k_ = 0;
  std::uint64_t segment_start_ = 0;
  RegressionRow last_row_{};
  PendulumVector last_instrument_ = PendulumVector::Zero();
  std::uint64_t rows_formed_ = 0;
  std::array<JointState, kRing> states_{};
  std::array<double, kRing> commands_nm_{};
};

}  // namespace jointd
