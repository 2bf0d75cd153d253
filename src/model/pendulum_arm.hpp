#pragma once
// ArmDynamics of independent joints, each the paper's pendulum (eq. 1; model/pendulum.hpp):
// what every joint is without an `arm:` model. The same functions as the single-joint code, so
// the numbers are exactly those of model/pendulum.hpp.

#include <vector>

#include "model/arm_dynamics.hpp"
#include "model/pendulum.hpp"

namespace jointd {

class PendulumArm final : public ArmDynamics {
 public:
  explicit PendulumArm(std::vector<PendulumParams> joints) : joints_(std::move(joints)) {}

  std::size_t dof() const noexcept override { return joints_.size(); }
  const PendulumParams& joint(std::size_t j) const noexcept { return joints_[j]; }

  void inverse_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> qdd,
                        std::span<double> tau) noexcept override {
    for (std::size_t j = 0; j < joints_.size(); ++j) tau[j] = inverse_dynamics_nm(joints_[j], q[j], qd[j], qdd[j]);
  }
  void gravity(std::span<const double> q, std::span<double> g) noexcept override {
    for (std::size_t j = 0; j < joints_.size(); ++j) g[j] = inverse_dynamics_nm(joints_[j], q[j], 0.0, 0.0);
  }
  void forward_dynamics(std::span<const double> q, std::span<const double> qd, std::span<const double> tau,
                        std::span<double> qdd) noexcept override {
    for (std::size_t j = 0; j < joints_.size(); ++j)
      qdd[j] = acceleration_rad_s2(joints_[j], JointState{q[j], qd[j]}, tau[j]);
  }
  std::unique_ptr<ArmDynamics> clone() const override { return std::make_unique<PendulumArm>(*this); }

 private:
  std::vector<PendulumParams> joints_;
};

}  // namespace jointd
