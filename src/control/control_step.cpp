#include "control/control_step.hpp"

namespace jointd {

ControlStep::ControlStep(const Controller& controller, const JointLimits& limits, const PendulumParams& model,
                         double period_s, const StepAdaptation& adaptation) noexcept
    : controller_(controller), limiter_(limits, period_s), model_(model) {
  if (adaptation.settings.enabled) adaptive_.emplace(adaptation.settings, model, period_s, adaptation.delay_ticks);
  out_.estimate = model_;
}

void ControlStep::restart_adaptation() noexcept {
  if (adaptive_) adaptive_->restart();
}

const StepOutput& ControlStep::track(const TrajectoryTable& table, std::size_t k, const JointState& measured,
                                     const JointState& fed_back, const IterativeLearning* learning,
                                     double command_scale) noexcept {
  const TrajectorySample& desired = table.at(k);
  ControlOutput u = controller_.compute(desired, fed_back);
  // Adaptation replaces the table's feedforward, learning adds its correction to it.
  double feedforward_change_nm = 0.0;
  if (adaptive_) {
    adaptive_->observe(measured, table, k);
    feedforward_change_nm = adaptive_->feedforward_nm(table, k) - u.feedforward_nm;
  }
  if (learning) feedforward_change_nm += learning->correction_nm(k);
  out_.desired_rad = desired.position_rad;
  out_.feedforward_nm = command_scale * (u.feedforward_nm + feedforward_change_nm);
  out_.feedback_nm = command_scale * u.feedback_nm;
  limit_and_send(command_scale * (u.torque_nm + feedforward_change_nm), measured);
  if (adaptive_) {
    adaptive_->command_sent(out_.torque_nm);
    out_.estimate = adaptive_->active_params();
  }
  return out_;
}

const StepOutput& ControlStep::track_sample(const TrajectorySample& desired, const JointState& measured,
                                            const JointState& fed_back, double command_scale) noexcept {
  const ControlOutput u = controller_.compute(desired, fed_back);
  out_.desired_rad = desired.position_rad;
  out_.feedforward_nm = command_scale * u.feedforward_nm;
  out_.feedback_nm = command_scale * u.feedback_nm;
  limit_and_send(command_scale * u.torque_nm, measured);
  record_off_table(measured);
  return out_;
}

void ControlStep::record_off_table(const JointState& measured) noexcept {
  if (!adaptive_) return;
  adaptive_->observe_off_table(measured);
  adaptive_->command_sent(out_.torque_nm);
}

void ControlStep::limit_and_send(double command_nm, const JointState& measured) noexcept {
  const LimitedTorque limited = limiter_.apply(command_nm);
  out_.position_rad = measured.position_rad;
  out_.velocity_rad_s = measured.velocity_rad_s;
  out_.command_nm = command_nm;
  out_.torque_nm = limited.torque_nm;
  out_.limit_flags = limited.flags;
}

}  // namespace jointd
