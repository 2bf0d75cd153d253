#include "control/adaptive_feedforward.hpp"

#include <algorithm>
#include <cmath>

namespace jointd {

AdaptiveFeedforward::AdaptiveFeedforward(const AdaptationSettings& settings, const PendulumParams& nominal,
                                         double period_s, int delay_ticks) noexcept
    : settings_(settings),
      nominal_(to_vector(nominal)),
      lower_(to_vector(settings.min_params)),
      upper_(to_vector(settings.max_params)),
      period_s_(period_s),
      delay_ticks_(delay_ticks) {
  reset();
}

void AdaptiveFeedforward::reset() noexcept {
  estimate_ = nominal_;
  covariance_ = settings_.initial_covariance * Eigen::Matrix3d::Identity();
  mean_sq_error_nm2_ = 0.0;
  state_ = AdaptationState::adapting;
  fallback_tick_ = 0;
  ticks_since_reset_ = 0;
  rows_formed_ = 0;
  restart();
}

void AdaptiveFeedforward::restart() noexcept {
  ticks_ = 0;
  commands_sent_ = 0;
  table_ = nullptr;
}

void AdaptiveFeedforward::observe_off_table(const JointState& measured) noexcept {
  ++ticks_since_reset_;
  states_[ticks_++ % kRing] = measured;
  table_ = nullptr;
}

void AdaptiveFeedforward::observe(const JointState& measured, const TrajectoryTable& table, std::size_t k) noexcept {
  ++ticks_since_reset_;
  const std::uint64_t g = ticks_++;
  states_[g % kRing] = measured;
  // A row pairs the measured window with the same window of one table: a new table (or a jump
  // in it) starts a new window; p̂ and P carry on.
  if (table_ != &table || k != last_k_ + 1) segment_start_ = g;
  table_ = &table;
  last_k_ = k;
  if (state_ == AdaptationState::fallen_back) return;
  if (!std::isfinite(measured.position_rad) || !std::isfinite(measured.velocity_rad_s)) {
    fall_back();
    return;
  }
  const auto w = static_cast<std::uint64_t>(settings_.window_ticks);
  if (g - segment_start_ < w) return;
  const std::uint64_t first = g - w;
  auto position = [&](int i) { return states_[(first + static_cast<std::uint64_t>(i)) % kRing].position_rad; };
  auto velocity = [&](int i) { return states_[(first + static_cast<std::uint64_t>(i)) % kRing].velocity_rad_s; };
  // Period m acted under the command of tick m − d; before the first command the drive applied 0.
  auto applied = [&](int i) {
    const std::int64_t m = static_cast<std::int64_t>(first) + i - delay_ticks_;
    return m < 0 || static_cast<std::uint64_t>(m) >= commands_sent_
               ? 0.0
               : commands_nm_[static_cast<std::uint64_t>(m) % kRing];
  };
  // The instrument: the same window of the desired trajectory — known in advance, free of
  // measurement noise, and close to the motion while the arm tracks.
  const std::size_t table_first = k - static_cast<std::size_t>(w);  // k ≥ W: W ticks into the table
  auto desired_position = [&](int i) { return table.at(table_first + static_cast<std::size_t>(i)).position_rad; };
  auto desired_velocity = [&](int i) { return table.at(table_first + static_cast<std::size_t>(i)).velocity_rad_s; };
  auto none = [](int) { return 0.0; };
  last_instrument_ = window_row(desired_position, desired_velocity, none, settings_.window_ticks, period_s_).phi;
  last_row_ = window_row(position, velocity, applied, settings_.window_ticks, period_s_);
  ++rows_formed_;
  update(last_row_, last_instrument_);
}

void AdaptiveFeedforward::update(const RegressionRow& row, const PendulumVector& instrument) noexcept {
  const double error_nm = row.torque_nm - row.phi.dot(estimate_);
  if (!std::isfinite(error_nm)) {
    fall_back();
    return;
  }
  const double alpha = 1.0 / settings_.prediction_error_window_ticks;
  mean_sq_error_nm2_ += alpha * (error_nm * error_nm - mean_sq_error_nm2_);
  if (std::sqrt(mean_sq_error_nm2_) > settings_.max_prediction_error_nm) {
    fall_back();
    return;
  }
  // Forgetting only while the covariance is small: at rest φ carries no information and P would
  // otherwise grow as λ⁻ⁿ, so that the first move after a rest would throw the estimate about.
  const double lambda = covariance_.trace() < settings_.max_covariance_trace ? settings_.forgetting_factor : 1.0;
  // Recursive instrumental variables: the gain follows the instrument z, the error the measured φ.
  // Noise on θ̇ in φ is uncorrelated with z, so it neither biases p̂ (errors in variables) nor,
  // while the arm rests, drags the inertia estimate towards zero.
  const Eigen::Vector3d p_z = covariance_ * instrument;
  const double denominator = lambda + row.phi.dot(p_z);
  if (!(denominator > 0.5 * lambda)) return;  // z and φ disagree: no trustworthy step
  const Eigen::Vector3d gain = p_z / denominator;
  estimate_ += gain * error_nm;
  covariance_ = (covariance_ - gain * (row.phi.transpose() * covariance_)) / lambda;
  estimate_ = estimate_.cwiseMax(lower_).cwiseMin(upper_);
  if (!estimate_.allFinite() || !covariance_.allFinite()) fall_back();
}

void AdaptiveFeedforward::fall_back() noexcept {
  state_ = AdaptationState::fallen_back;
  fallback_tick_ = ticks_since_reset_ - 1;
  if (!estimate_.allFinite()) estimate_ = nominal_;
}

double AdaptiveFeedforward::feedforward_nm(const TrajectoryTable& table, std::size_t k) const noexcept {
  const IntervalMean& acts = table.at(k + static_cast<std::size_t>(delay_ticks_)).interval;
  const PendulumVector phi{acts.acceleration_rad_s2, acts.velocity_rad_s, acts.sin_position};
  return phi.dot(state_ == AdaptationState::adapting ? estimate_ : nominal_);
}

void AdaptiveFeedforward::command_sent(double torque_nm) noexcept {
  // The command of the tick just observed (one per tick, after observe*()).
  commands_sent_ = ticks_;
  commands_nm_[(ticks_ - 1) % kRing] = torque_nm;
}

PendulumParams AdaptiveFeedforward::active_params() const noexcept {
  return to_params(state_ == AdaptationState::adapting ? estimate_ : nominal_);
}

double AdaptiveFeedforward::prediction_error_rms_nm() const noexcept { return std::sqrt(mean_sq_error_nm2_); }

}  // namespace jointd
