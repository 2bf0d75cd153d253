#include "control/iterative_learning.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace jointd {

namespace {

// Q: a first-order low-pass (pole a) run forward, then backward: zero phase, so it shifts nothing in time.
void zero_phase_low_pass(std::vector<double>& x, double a) noexcept {
  double y = x.front();
  for (double& v : x) v = y = a * y + (1.0 - a) * v;
  y = x.back();
  std::for_each(x.rbegin(), x.rend(), [&](double& v) { v = y = a * y + (1.0 - a) * v; });
}

}  // namespace

IterativeLearning::IterativeLearning(const LearningSettings& settings, const PendulumParams& model,
                                     const PdGains& gains, const TrajectoryTable& table, std::size_t ticks,
                                     double period_s, int delay_ticks)
    : settings_(settings),
      model_(model),
      gains_(gains),
      period_s_(period_s),
      delay_ticks_(delay_ticks),
      stiffness_nm_per_rad_(ticks),
      correction_nm_(ticks, 0.0),
      inverse_nm_(ticks, 0.0),
      error_rad_(ticks, 0.0) {
  for (std::size_t k = 0; k < ticks; ++k)
    stiffness_nm_per_rad_[k] = gains.kp_nm_per_rad + model.gravity_torque_nm * std::cos(table.at(k).position_rad);
}

void IterativeLearning::learn(std::span<const double> error_rad) noexcept {
  const std::size_t n = correction_nm_.size();
  if (n < 3) return;
  const double h = period_s_;
  const double a = std::exp(-2.0 * std::numbers::pi * settings_.q_filter_cutoff_hz * h);
  // A sample that is missing or not finite teaches nothing: it counts as no error. The error is
  // smoothed by Q before it is differentiated twice: P̂⁻¹ weighs noise by I·ω².
  for (std::size_t k = 0; k < n; ++k)
    error_rad_[k] = k < error_rad.size() && std::isfinite(error_rad[k]) ? error_rad[k] : 0.0;
  zero_phase_low_pass(error_rad_, a);
  auto e = [&](std::size_t k) { return error_rad_[k]; };
  for (std::size_t k = 0; k < n; ++k) {
    // Central differences inside, one-sided at the ends.
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? k : k + 1;
    const double de = (e(hi) - e(lo)) / (static_cast<double>(hi - lo) * h);
    const std::size_t c = std::clamp<std::size_t>(k, 1, n - 2);
    const double dde = (e(c + 1) - 2.0 * e(c) + e(c - 1)) / (h * h);
    inverse_nm_[k] =
        model_.inertia_kgm2 * dde + (model_.damping_nms + gains_.kd_nms_per_rad) * de + stiffness_nm_per_rad_[k] * e(k);
  }
  const auto d = static_cast<std::size_t>(delay_ticks_);
  for (std::size_t k = 0; k < n; ++k) {
    const double acting = 0.5 * (inverse_nm_[std::min(k + d, n - 1)] + inverse_nm_[std::min(k + d + 1, n - 1)]);
    correction_nm_[k] -= settings_.learning_gain * acting;
  }
  zero_phase_low_pass(correction_nm_, a);
  for (double& c : correction_nm_) c = std::clamp(c, -settings_.max_correction_nm, settings_.max_correction_nm);
}

}  // namespace jointd
