#include "control/arm_predictor.hpp"

#include <stdexcept>
#include <string>

#include "model/arm_rk4.hpp"

namespace jointd {

ArmPredictor::ArmPredictor(const ArmDynamics& model, int delay_ticks, double period_s)
    : model_(model.clone()), dof_(model.dof()), delay_ticks_(delay_ticks), period_s_(period_s) {
  if (delay_ticks < 0 || delay_ticks > kMaxDelayTicks)
    throw std::invalid_argument("predictor delay " + std::to_string(delay_ticks) + " ticks; allowed: 0.." +
                                std::to_string(kMaxDelayTicks));
  if (!(period_s > 0.0)) throw std::invalid_argument("predictor period must be > 0 s");
  if (dof_ > kMaxJoints)
    throw std::invalid_argument("predictor for " + std::to_string(dof_) + " joints; allowed: at most " +
                                std::to_string(kMaxJoints));
  clear();
}

void ArmPredictor::clear() noexcept {
  for (JointArray<double>& torques : sent_nm_) {
    torques = JointArray<double>(dof_);
    for (double& t : torques) t = 0.0;
  }
  head_ = 0;
}

void ArmPredictor::predict(std::span<const JointState> measured, std::span<JointState> predicted) noexcept {
  JointArray<double> q(dof_), qd(dof_);
  for (std::size_t j = 0; j < dof_; ++j) {
    q[j] = measured[j].position_rad;
    qd[j] = measured[j].velocity_rad_s;
  }
  for (int i = 0; i < delay_ticks_; ++i) {
    const JointArray<double>& torque = sent_nm_[static_cast<std::size_t>((head_ + i) % delay_ticks_)];
    integrate_arm_rk4(*model_, {q.begin(), dof_}, {qd.begin(), dof_}, {torque.begin(), dof_}, period_s_, kSubsteps);
  }
  for (std::size_t j = 0; j < dof_; ++j) predicted[j] = {q[j], qd[j]};
}

void ArmPredictor::sent(std::span<const double> torque_nm) noexcept {
  if (delay_ticks_ == 0) return;
  JointArray<double>& slot = sent_nm_[static_cast<std::size_t>(head_)];  // the oldest has just begun to act
  for (std::size_t j = 0; j < dof_; ++j) slot[j] = torque_nm[j];
  head_ = (head_ + 1) % delay_ticks_;
}

}  // namespace jointd
