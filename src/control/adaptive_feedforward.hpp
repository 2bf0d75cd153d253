#pragma once
// Adaptive inverse-dynamics feedforward: the model's parameters p = [I, b, mgl_e] are estimated
// online by recursive least squares with forgetting on the window-integrated equation of motion
// (model/pendulum_regressor.hpp), and the feedforward is φ_dᵀ·p̂ on the desired trajectory.
// The update uses instrumental variables: the same window row of the desired trajectory is the
// instrument z (gain P·z/(λ + φᵀ·P·z)), so that measurement noise in the regressor φ neither
// biases p̂ nor makes it drift while the arm rests, when φ holds little but noise.
//
// Per tick k — every tick from k = 0 on (the k-th observe() is tick k of the table) — in this order:
//   observe(x_k)            the measured state; updates p̂ from the window that ends at tick k,
//                           pairing each period with the command that acted over it (delay_ticks)
//   feedforward_nm(table,k) u_ff for the command of tick k
//   command_sent(u_k)       the torque actually sent (after any limits)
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
  double forgetting_factor = 0.999;         ///< λ in (0, 1]: memory of about 1/(1−λ) updates
  int window_ticks = 10;                    ///< W: periods each regression row integrates over, 1…kMaxWindowTicks
  double initial_covariance = 10.0;         ///< P₀ = this·identity, in the parameters' units squared
  double max_covariance_trace = 100.0;      ///< forgetting pauses while trace(P) is above this
  PendulumParams min_params{0.1, 0.0, 0.0};    ///< projection bounds, lower
  PendulumParams max_params{10.0, 10.0, 10.0};  ///< projection bounds, upper
  double max_prediction_error_nm = 1.0;     ///< RMS a-priori prediction error that counts as divergence
  int prediction_error_window_ticks = 100;  ///< time constant (updates) of that RMS
};

enum class AdaptationState : std::uint8_t { adapting, fallen_back };

class AdaptiveFeedforward {
 public:
  /// Preconditions (config validation): period_s > 0, 0 ≤ delay_ticks ≤ 15, the settings in
  /// their documented ranges, nominal within the bounds (it is the starting estimate).
  AdaptiveFeedforward(const AdaptationSettings& settings, const PendulumParams& nominal, double period_s,
                      int delay_ticks) noexcept;

  /// `table`: the desired trajectory whose tick k this is (the instrument of the regression).
  void observe(const JointState& measured, const TrajectoryTable& table) noexcept;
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

  std::uint64_t ticks_observed_ = 0;
  std::uint64_t commands_sent_ = 0;
  std::array<JointState, kRing> states_{};
  std::array<double, kRing> commands_nm_{};
};

}  // namespace jointd
