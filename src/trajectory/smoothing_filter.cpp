#include "trajectory/smoothing_filter.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace jointd {

SmoothingFilter::SmoothingFilter(double cutoff_rad_s, double initial_position_rad)
    : cutoff_rad_s_(cutoff_rad_s), initial_position_rad_(initial_position_rad) {
  x_.setZero();
}

void SmoothingFilter::set_input_sinusoid(double amplitude_rad_s2, double omega_rad_s) {
  omega_rad_s_ = omega_rad_s;
  x_[0] = 0.0;  // sin(0)
  x_[1] = amplitude_rad_s2;
}

void SmoothingFilter::set_input_constant(double acceleration_rad_s2) {
  omega_rad_s_ = 0.0;
  x_[0] = acceleration_rad_s2;
  x_[1] = 0.0;
}

void SmoothingFilter::set_input_zero() { set_input_constant(0.0); }

void SmoothingFilter::advance(double h_s) {
  if (h_s <= 0.0) return;
  x_ = transition(h_s) * x_;
}

bool SmoothingFilter::settled_at(double target_rad, double tolerance_rad) const {
  // Input zero: z1 = z1₀·e^{−ωt}, θ̈ = (θ̈₀ + ω·z1₀·t)·e^{−ωt}; integrated twice, what the position
  // still moves is bounded by (2|θ̈₀| + 5|z1₀|)/ω² (the t·e^{−ωt} term peaks at 1/(e·ω)). |θ̇₀|/ω
  // covers the rounding that keeps the final velocity from being exactly zero.
  const double w = cutoff_rad_s_;
  const double bound = std::abs(position_rad() - target_rad) + std::abs(velocity_rad_s()) / w +
                       (2.0 * std::abs(x_[3]) + 5.0 * std::abs(x_[2])) / (w * w);
  return bound <= tolerance_rad;
}

const SmoothingFilter::Matrix6& SmoothingFilter::transition(double h_s) {
  const auto key = std::make_pair(omega_rad_s_, h_s);
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  const double w = cutoff_rad_s_;
  Matrix6 m = Matrix6::Zero();
  m(0, 1) = omega_rad_s_;   // ṡ = Ω·c
  m(1, 0) = -omega_rad_s_;  // ċ = −Ω·s
  m(2, 0) = w;              // ż1 = ω_f·(s − z1)
  m(2, 2) = -w;
  m(3, 2) = w;  // ż2 = ω_f·(z1 − z2)
  m(3, 3) = -w;
  m(4, 3) = 1.0;  // v̇ = z2
  m(5, 4) = 1.0;  // ṗ = v
  const Matrix6 step = (m * h_s).exp();
  return cache_.emplace(key, step).first->second;
}

}  // namespace jointd
