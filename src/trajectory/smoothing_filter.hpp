#pragma once
// The paper's smoothing filter G_f(s) = (ω_f/(s+ω_f))², applied to a raw acceleration, with the
// filtered acceleration integrated twice into velocity and position.
//
// The raw acceleration is, interval by interval, a sinusoid A·sin(Ω·τ) (Ω = 0: a constant).
// Its generator (ṡ = Ω·c, ċ = −Ω·s), the filter's two first-order stages and the two integrators
// form one linear time-invariant system ẋ = M·x; advance(h) applies its exact transition matrix
// e^{M·h}. There is no discretisation error beyond floating point, whatever h is.
//
// Start-up only: advance() may allocate (it caches transition matrices). Not real-time safe.

#include <Eigen/Core>
#include <map>
#include <utility>

namespace jointd {

class SmoothingFilter {
 public:
  /// At rest at initial_position_rad, input zero.
  SmoothingFilter(double cutoff_rad_s, double initial_position_rad);

  /// From now on the raw acceleration is amplitude·sin(omega·τ), τ counted from now.
  void set_input_sinusoid(double amplitude_rad_s2, double omega_rad_s);
  /// From now on the raw acceleration is a constant (the step-response input).
  void set_input_constant(double acceleration_rad_s2);
  /// From now on the raw acceleration is zero.
  void set_input_zero();

  /// Advances the filter and the integrators by h_s ≥ 0, exactly.
  void advance(double h_s);

  /// After set_input_zero(): the position stays within tolerance_rad of target_rad for ever (a
  /// conservative bound from the filter's state: the rest of its decay cannot move it further).
  bool settled_at(double target_rad, double tolerance_rad) const;

  double position_rad() const { return initial_position_rad_ + x_[5]; }
  double velocity_rad_s() const { return x_[4]; }
  double acceleration_rad_s2() const { return x_[3]; }

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const Matrix6& transition(double h_s);

  double cutoff_rad_s_;
  double initial_position_rad_;  // kept apart so that at rest the position stays exactly there
  double omega_rad_s_ = 0.0;
  Vector6 x_;  // [s, c, z1, z2 = filtered acceleration, velocity, position − initial]
  std::map<std::pair<double, double>, Matrix6> cache_;  // (Ω, h) → e^{M·h}
};

}  // namespace jointd
