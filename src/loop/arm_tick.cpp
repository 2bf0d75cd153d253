#include "loop/arm_tick.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "model/pendulum_arm.hpp"

namespace jointd {

namespace {

using A = ArmAction;
using E = ArmEvent;
using G = ArmGuard;
using M = ArmMode;

// The arm, whole. Every mode that moves reacts to a fault; once in a controlled stop only a fault
// that halts makes it worse. Requests (plan_taken, stop_asked) come only in the modes that take
// them (ArmTick::takes_requests()).
constexpr std::array kTable = {
    //     mode                event            guard                          next                action
    ArmRow{M::halted, E::run_started, G::always, M::tracking, A::none},
    ArmRow{M::halted, E::resumed, G::always, M::ramp_in, A::none},
    ArmRow{M::ramp_in, E::ramp_done, G::always, M::tracking, A::none},
    ArmRow{M::ramp_in, E::table_ended, G::complete_with_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::ramp_in, E::table_ended, G::complete_with_quick_stop, M::halted, A::halt_quick_stop},
    ArmRow{M::ramp_in, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::ramp_in, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    ArmRow{M::tracking, E::plan_taken, G::always, M::tracking, A::start_plan},
    ArmRow{M::tracking, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    ArmRow{M::tracking, E::table_ended, G::complete_with_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::tracking, E::table_ended, G::complete_with_quick_stop, M::halted, A::halt_quick_stop},
    ArmRow{M::tracking, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::tracking, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    ArmRow{M::decelerating, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    ArmRow{M::decelerating, E::decelerated, G::always, M::holding, A::none},
    ArmRow{M::decelerating, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::decelerating, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    ArmRow{M::holding, E::plan_taken, G::always, M::tracking, A::start_plan},
    ArmRow{M::holding, E::stop_asked, G::always, M::decelerating, A::plan_stop},
    ArmRow{M::holding, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::begin_controlled_stop},
    ArmRow{M::holding, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    ArmRow{M::controlled_stop, E::fault, G::reaction_controlled_stop, M::controlled_stop, A::none},
    ArmRow{M::controlled_stop, E::fault, G::reaction_halts, M::halted, A::halt_reaction},
    ArmRow{M::controlled_stop, E::stop_outside, G::always, M::halted, A::halt_quick_stop},
    ArmRow{M::controlled_stop, E::at_rest, G::always, M::halted, A::halt_disable},
};

constexpr std::size_t kForever = std::numeric_limits<std::size_t>::max();

// A controlled stop's end (docs/faults.md): once its deceleration is over, the joints are at rest
// when every |θ̇| ≤ kRestVelocity_rad_s and |θ − θ_rest| ≤ kRestPosition_rad (not merely at the
// turning point of an overshoot); held at rest kRestHold_s, they are disabled; if they are not at
// rest kMaxSettle_s after the deceleration, they are disabled all the same.
constexpr double kRestVelocity_rad_s = 0.01;
constexpr double kRestPosition_rad = 0.01;
constexpr double kRestHold_s = 0.1;
constexpr double kMaxSettle_s = 2.0;

// The ticks that last at least duration_s (0.1 s: 100 ticks of 1 ms, not 101 by rounding).
std::size_t ticks_for(double duration_s, double period_s) noexcept {
  return static_cast<std::size_t>(std::ceil(duration_s / period_s - 1e-9));
}

// Faults after which θ_d is not where the arm is: their stop starts from the measured state.
bool stops_from_measured(FaultKind kind) noexcept {
  return kind == FaultKind::following_error || kind == FaultKind::position_limit || kind == FaultKind::velocity_limit;
}

hal::DriveStop drive_stop(FaultReaction r) noexcept {
  return r == FaultReaction::quick_stop ? hal::DriveStop::quick_stop : hal::DriveStop::disable;
}

std::size_t longest(const std::vector<TrajectoryTable>& tables) noexcept {
  std::size_t n = 0;
  for (const TrajectoryTable& t : tables) n = std::max(n, t.size());
  return n;
}

// The compensation's predictor: the arm's model, or each joint's own pendulum.
ArmPredictor make_predictor(const std::vector<LoopJoint>& joints, const LoopSetup& setup, double period_s) {
  const int delay = setup.compensation.enabled ? setup.compensation.delay_ticks : 0;
  if (setup.arm) return ArmPredictor(*setup.arm, delay, period_s);
  std::vector<PendulumParams> models;
  for (const LoopJoint& j : joints) models.push_back(j.model);
  return ArmPredictor(PendulumArm(std::move(models)), delay, period_s);
}

std::uint8_t fault_code(const std::optional<DetectedFault>& f) noexcept {
  return encode_optional(f ? std::optional{f->kind} : std::nullopt);
}

}  // namespace

std::span<const ArmRow> arm_table() noexcept { return kTable; }

bool holds(ArmGuard guard, const ArmContext& c) noexcept {
  switch (guard) {
    case G::always: return true;
    case G::complete_with_stop: return c.on_complete == OnComplete::controlled_stop;
    case G::complete_with_quick_stop: return c.on_complete == OnComplete::quick_stop;
    case G::reaction_controlled_stop: return c.reaction == FaultReaction::controlled_stop;
    case G::reaction_halts: return c.reaction != FaultReaction::controlled_stop;
  }
  return false;
}

ArmTransition next_transition(ArmMode mode, ArmEvent event, const ArmContext& context) noexcept {
  for (const ArmRow& row : kTable)
    if (row.mode == mode && row.event == event && holds(row.guard, context)) return {row.next, row.action};
  return {mode, A::none};
}

std::string_view to_string(ArmMode mode) noexcept {
  switch (mode) {
    case M::ramp_in: return "ramp_in";
    case M::tracking: return "tracking";
    case M::decelerating: return "decelerating";
    case M::holding: return "holding";
    case M::controlled_stop: return "controlled_stop";
    case M::halted: return "halted";
  }
  return "?";
}

std::string describe(const LoopOutcome& outcome, const std::vector<std::string>& joint_names) {
  if (!outcome.fault) return "completed";
  const DetectedFault& f = *outcome.fault;
  if (exit_code(f.kind) == kExitOk) {  // asked for: no joint is at fault
    std::string what(to_string(f.kind));
    std::replace(what.begin(), what.end(), '_', ' ');
    return what + " at tick " + std::to_string(f.tick) + ": " + std::string(to_string(f.reaction));
  }
  const std::string joint = f.joint < joint_names.size() ? joint_names[f.joint] : std::to_string(f.joint);
  return std::string(to_string(f.kind)) + " on joint " + joint + " at tick " + std::to_string(f.tick) + ": " +
         std::string(to_string(f.reaction));
}

ArmTick::ArmTick(std::vector<LoopJoint> joints, const LoopSetup& setup)
    : joints_(std::move(joints)),
      plans_(std::max<std::size_t>(1, setup.queued_plans)),
      setup_(setup),
      period_s_(std::chrono::duration<double>(setup.period).count()),
      ramp_ticks_(static_cast<std::uint32_t>(std::max(1.0, std::round(setup.faults.controlled_stop_s / period_s_)))),
      rest_hold_ticks_(static_cast<std::uint32_t>(ticks_for(kRestHold_s, period_s_))),
      max_settle_ticks_(ticks_for(kMaxSettle_s, period_s_)),
      overrun_policy_(setup.overrun),
      feedback_(joints_.size()),
      previous_feedback_(joints_.size()),
      stale_ticks_(joints_.size()),
      stop_(joints_.size()),
      arm_(setup.arm ? setup.arm->clone() : nullptr),
      predictor_(make_predictor(joints_, setup, period_s_)),
      measured_(joints_.size()),
      fed_back_(joints_.size()),
      stop_ff_nm_(joints_.size()) {
  out_.torque_nm = JointArray<double>(joints_.size());
  for (const LoopJoint& j : joints_) steps_.emplace_back(j.controller, j.limits, j.model, period_s_, setup.adaptation);
}

void ArmTick::resume(std::vector<TrajectoryTable> tables, std::uint64_t stop_id) {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    joints_[j].table = std::move(tables.at(j));
    joints_[j].learning.reset();
  }
  plans_.reset();
  on_stop_profile_ = false;
  stop_seen_ = stop_id;  // asked for while halted: nothing to stop
  for (ControlStep& s : steps_) {
    s.reset_limiter(0.0);
    s.restart_adaptation();  // a new run after a halt: the estimate carries on, its window restarts
  }
  sample_ = 0;
  ramping_ = true;
  ramp_tick_ = 0;
  estop_pending_ = false;
  overrun_policy_.reset();
  on(E::resumed);
}

void ArmTick::start_run() noexcept {
  fault_.reset();
  bad_io_ticks_ = 0;
  for (std::uint32_t& s : stale_ticks_) s = 0;
  predictor_.clear();  // the drives were off: no torque is in flight
  on(E::run_started);
}

const IterativeLearning* ArmTick::learning(std::size_t joint) const noexcept {
  const LoopPlan* plan = plans_.active();
  if (!plan) return joints_[joint].learning.get();
  return joint < plan->learning.size() ? plan->learning[joint].get() : nullptr;
}

std::size_t ArmTick::plan_length() const noexcept {
  if (plans_.active()) return longest(plans_.active()->tables);
  std::size_t n = 0;
  for (const LoopJoint& j : joints_) n = std::max(n, j.table.size());
  return n;
}

std::size_t ArmTick::run_samples() const noexcept {
  return setup_.service ? kForever : plan_length() + setup_.hold_ticks;
}

bool ArmTick::takes_requests() const noexcept {
  return mode_ == M::tracking || mode_ == M::decelerating || mode_ == M::holding;
}

void ArmTick::report(LoopEventKind kind, std::int64_t value, std::uint32_t joint) noexcept {
  if (out_.event_count < out_.events.size())
    out_.events[out_.event_count++] = {tick_, kind, value, joint};
  else
    ++out_.events_dropped;
}

void ArmTick::halt(hal::DriveStop stop) noexcept {
  out_.halt = stop;
  if (!after_write_) out_.write = false;  // instead of this tick's torques
  out_.end = true;
  report(LoopEventKind::halted, static_cast<std::int64_t>(stop));
}

ArmTransition ArmTick::on(ArmEvent event, FaultKind kind, FaultReaction reaction) noexcept {
  const ArmTransition t = next_transition(mode_, event, {setup_.on_complete, reaction});
  mode_ = t.next;
  switch (t.action) {
    case A::none: break;
    case A::start_plan:
      on_stop_profile_ = false;
      sample_ = 0;
      break;
    case A::plan_stop:
      plan_stops(false);
      break;  // the desired trajectory stays inside the limits: so does a stop from it
    case A::begin_controlled_stop: {
      const std::optional<std::uint32_t> outside = plan_stops(stops_from_measured(kind));
      stop_id_ = 0;
      rest_ticks_ = 0;
      if (outside) {
        report(LoopEventKind::stop_escalated, static_cast<std::int64_t>(kind), *outside);
        return on(E::stop_outside, kind, reaction);
      }
      break;
    }
    case A::halt_reaction: halt(drive_stop(reaction)); break;
    case A::halt_quick_stop: halt(hal::DriveStop::quick_stop); break;
    case A::halt_disable: halt(hal::DriveStop::disable); break;
  }
  return t;
}

void ArmTick::take_offer() noexcept {
  // The last tick followed the plan's last sample (or the stop is at rest): the next starts now.
  const bool ended = mode_ == M::holding || (mode_ == M::tracking && sample_ >= plan_length());
  if (ended && plans_.take()) on(E::plan_taken);
}

void ArmTick::take_stop_request(std::uint64_t id) noexcept {
  if (id == stop_seen_) return;
  stop_seen_ = id;
  plans_.drop_offered_while([id](const LoopPlan& p) noexcept { return p.id < id; });  // queued before the stop
  on(E::stop_asked);
  stop_id_ = id;
}

TrajectorySample ArmTick::stop_sample(std::size_t j, std::size_t k) const noexcept {
  TrajectorySample s = stop_[j].sample(k, period_s_, joints_[j].model, setup_.compensation);
  if (!arm_) return s;
  if (!stop_ff_valid_ || stop_ff_tick_ != k) {  // all joints' at once, once per tick
    arm_stop_feedforward(*arm_, stop_, k, period_s_, setup_.compensation, stop_ff_nm_);
    stop_ff_tick_ = k;
    stop_ff_valid_ = true;
  }
  s.feedforward_nm = stop_ff_nm_[j];
  return s;
}

TrajectorySample ArmTick::desired(std::size_t j) const noexcept {
  return on_stop_profile_ ? stop_sample(j, stop_tick_) : table(j).at(sample_);
}

std::optional<std::uint32_t> ArmTick::plan_stops(bool from_measured) noexcept {
  const std::size_t n = joints_.size();
  JointArray<TrajectorySample> from(n);
  JointArray<double> deceleration_rad_s2(n), max_torque_nm(n);
  for (std::size_t j = 0; j < n; ++j) {
    from[j] = desired(j);
    if (from_measured) from[j] = {feedback_[j].state.position_rad, feedback_[j].state.velocity_rad_s, 0.0};
    max_torque_nm[j] = joints_[j].limits.max_torque_nm;
    deceleration_rad_s2[j] = stop_deceleration_rad_s2(joints_[j].limits, joints_[j].model);
  }
  if (arm_) arm_stop_decelerations(*arm_, from, max_torque_nm, setup_.faults.controlled_stop_s, deceleration_rad_s2);
  std::optional<std::uint32_t> outside;
  std::size_t ticks = 0;
  for (std::uint32_t j = 0; j < n; ++j) {
    const JointLimits& limits = joints_[j].limits;
    const PlannedStop plan =
        plan_stop(from[j], setup_.faults.controlled_stop_s, period_s_, deceleration_rad_s2[j], limits);
    if (!plan.inside_limits && !outside) outside = j;
    stop_[j] = plan.profile;
    ticks = std::max(ticks, ticks_for(plan.profile.duration_s(), period_s_));
  }
  on_stop_profile_ = true;
  stop_tick_ = 0;
  stop_ticks_ = ticks;
  stop_ff_valid_ = false;  // new stops: their feedforward is computed afresh
  return outside;
}

bool ArmTick::stop_over(bool stop_signal) const noexcept {
  if (stop_tick_ <= stop_ticks_) return false;  // still decelerating
  const bool asked_to_end = stop_signal || (fault_ && fault_->kind == FaultKind::stop_requested);
  if (setup_.faults.after_controlled_stop == AfterControlledStop::hold && !asked_to_end) return false;
  return rest_ticks_ >= rest_hold_ticks_ || stop_tick_ - stop_ticks_ >= max_settle_ticks_;
}

void ArmTick::step_joints(double ramp_scale) noexcept {
  const LoopPlan* active = plans_.active();
  const std::size_t n = joints_.size();
  for (std::size_t j = 0; j < n; ++j) measured_[j] = feedback_[j].state;
  predictor_.predict({measured_.begin(), n}, {fed_back_.begin(), n});
  for (std::size_t j = 0; j < n; ++j) {
    const JointState& measured = measured_[j];
    ControlStep& step = steps_[j];
    const IterativeLearning* learned = on_stop_profile_ ? nullptr : learning(j);  // a stop has no table
    const StepOutput& s = on_stop_profile_ ? step.track_sample(desired(j), measured, fed_back_[j], ramp_scale)
                                           : step.track(table(j), sample_, measured, fed_back_[j], learned, ramp_scale);
    // A controlled stop's error is not tracking's; nor is a held sample's (a missed answer: the
    // last one, a period or more old), which is no measurement of this tick.
    if (mode_ != M::controlled_stop && feedback_[j].fresh) {
      out_.record.error_rad[j] = s.error_rad();
      out_.record.tracked |= 1u << j;
      if (active && active->errors && !on_stop_profile_) active->errors->record(j, sample_, s.error_rad());
    }
    if (s.saturated()) ++out_.record.saturated;
    out_.torque_nm[j] = s.torque_nm;
    const AdaptiveFeedforward* adaptive = step.adaptive();
    out_.sample.joints[j] = {s, encode_optional(adaptive ? std::optional{adaptive->state()} : std::nullopt),
                             learned != nullptr, learned ? ramp_scale * learned->correction_nm(sample_) : 0.0};
  }
}

std::optional<FaultKind> ArmTick::detect(const ArmTickInput& in, std::uint32_t& joint) noexcept {
  // This tick's read and the last tick's write: a failed send is known only after it.
  const hal::IoStatus io = std::max(in.read_status, in.last_write_status);
  bad_io_ticks_ = io == hal::IoStatus::ok ? 0 : bad_io_ticks_ + 1;
  if (in.read_status == hal::IoStatus::drive_fault ||
      (setup_.max_bad_io_ticks > 0 && bad_io_ticks_ >= setup_.max_bad_io_ticks)) {
    joint = in.io_fault.joint;
    return in.io_fault.kind;
  }
  if (mode_ == M::controlled_stop) return std::nullopt;  // already stopping: only the bus can make it worse
  for (std::uint32_t j = 0; j < joints_.size(); ++j) {
    joint = j;
    const hal::JointFeedback& fb = feedback_[j];
    if (setup_.faults.stale_feedback_ticks > 0) {
      const bool frozen = fb.fresh && fb.state.position_rad == previous_feedback_[j].state.position_rad &&
                          fb.state.velocity_rad_s == previous_feedback_[j].state.velocity_rad_s &&
                          std::abs(steps_[j].last_torque_nm()) >= setup_.faults.stale_feedback_min_torque_nm;
      stale_ticks_[j] = frozen ? stale_ticks_[j] + 1 : 0;
      if (stale_ticks_[j] >= setup_.faults.stale_feedback_ticks) return FaultKind::feedback_stale;
    }
    switch (check_state(joints_[j].limits, fb.state, out_.sample.joints[j].step.desired_rad)) {
      case StateViolation::none: break;
      case StateViolation::position: return FaultKind::position_limit;
      case StateViolation::velocity: return FaultKind::velocity_limit;
      case StateViolation::following_error: return FaultKind::following_error;
    }
    if (out_.sample.joints[j].step.limit_flags & kTorqueNotFinite) return FaultKind::command_not_finite;
  }
  joint = 0;
  return std::nullopt;
}

void ArmTick::react(FaultKind kind, std::uint32_t joint) noexcept {
  const FaultReaction configured = setup_.faults.reaction(kind);
  report(LoopEventKind::fault, static_cast<std::int64_t>(kind), joint);
  // The first fault is the run's; a worse one during a controlled stop replaces an asked-for stop.
  const bool the_runs = !fault_ || fault_->kind == FaultKind::stop_requested;
  out_.sample.fault = encode_optional(std::optional{kind});
  on(E::fault, kind, configured);
  // What was done: a controlled stop that cannot come to rest inside the soft limits is a quick stop.
  const FaultReaction taken =
      mode_ == M::controlled_stop ? FaultReaction::controlled_stop
      : out_.halt ? (*out_.halt == hal::DriveStop::quick_stop ? FaultReaction::quick_stop : FaultReaction::disable)
                  : configured;
  if (the_runs) fault_ = DetectedFault{kind, joint, tick_, taken};
}

const ArmTickOutput& ArmTick::tick(const ArmTickInput& in) noexcept {
  out_.write = true;
  out_.halt.reset();
  out_.end = false;
  out_.event_count = 0;
  out_.events_dropped = 0;
  out_.record = LoopTickRecord{};
  after_write_ = false;
  estop_pending_ = estop_pending_ || in.emergency_stop;
  if (takes_requests()) {
    take_offer();
    take_stop_request(in.stop_id);  // after it: a stop offered behind a move starts from the move's first sample
  }

  TelemetrySample& sample = out_.sample;
  sample.tick = tick_;
  sample.time_s = static_cast<double>(tick_) * period_s_;
  sample.joint_count = static_cast<std::uint32_t>(joints_.size());
  sample.fault = fault_code(fault_);
  sample.stopping = mode_ == M::controlled_stop;
  const LoopPlan* active = plans_.active();
  sample.plan_id = on_stop_profile_ ? stop_id_ : active ? active->id : 0;
  sample.plan_sample = on_stop_profile_ ? stop_tick_ : sample_;
  sample.plan_samples = on_stop_profile_ ? stop_ticks_ : plan_length();
  const double ramp_scale = ramping_ ? std::min(1.0, static_cast<double>(++ramp_tick_) / ramp_ticks_) : 1.0;
  if (ramp_scale >= 1.0) {
    ramping_ = false;
    if (mode_ == M::ramp_in) on(E::ramp_done);
  }
  step_joints(ramp_scale);

  // Faults, worst first: the bus and the drives, the state, then timing and requests.
  const bool was_moving = mode_ != M::controlled_stop;
  const OverrunFault overrun = overrun_policy_.record(in.overran);
  std::uint32_t joint = 0;
  if (const std::optional<FaultKind> kind = detect(in, joint)) {
    react(*kind, joint);
  } else if (was_moving && overrun != OverrunFault::none) {
    report(LoopEventKind::overrun_fault, static_cast<std::int64_t>(overrun));
    react(FaultKind::overrun, 0);
  } else if (estop_pending_) {
    estop_pending_ = false;
    react(FaultKind::emergency_stop, 0);
  } else if (was_moving && in.stop_signal) {
    react(FaultKind::stop_requested, 0);
  }
  const bool stop_begins_now = was_moving && mode_ == M::controlled_stop;  // planned from this tick's state

  // After this tick's torques.
  after_write_ = true;
  switch (mode_) {
    case M::controlled_stop:
      ++stop_tick_;  // past the deceleration: held at rest
      if (stop_tick_ > stop_ticks_) {
        bool at_rest = true;
        for (std::size_t j = 0; j < joints_.size(); ++j) {
          const JointState& s = feedback_[j].state;
          at_rest = at_rest && std::abs(s.velocity_rad_s) <= kRestVelocity_rad_s &&
                    std::abs(s.position_rad - stop_[j].rest_position_rad()) <= kRestPosition_rad;
        }
        rest_ticks_ = at_rest ? rest_ticks_ + 1 : 0;
      }
      if (!stop_begins_now && stop_over(in.stop_signal)) on(E::at_rest);
      break;
    case M::decelerating:
      if (++stop_tick_ >= stop_ticks_) on(E::decelerated);
      break;
    case M::ramp_in:
    case M::tracking:
      if (++sample_ >= run_samples()) on(E::table_ended);  // on_complete hold: no row, at() keeps the last sample
      break;
    case M::holding:
    case M::halted: break;
  }

  if (out_.write) predictor_.sent({out_.torque_nm.begin(), joints_.size()});

  if (tick_ == 0) report(LoopEventKind::started, 0);
  if (in.overran) {
    ++overruns_;
    missed_periods_ += static_cast<std::uint64_t>(in.missed_periods);
    out_.record.overran = true;
    out_.record.missed_periods = in.missed_periods;
    report(LoopEventKind::overrun, in.missed_periods);
  }
  previous_feedback_ = feedback_;
  ++tick_;
  return out_;
}

LoopSnapshot ArmTick::snapshot(bool running) const noexcept {
  LoopSnapshot s;
  s.cycles = tick_;
  s.overruns = overruns_;
  s.missed_periods = missed_periods_;
  const LoopPlan* active = plans_.active();
  s.plan_id = on_stop_profile_ ? stop_id_ : (active ? active->id : 0);
  s.plan_sample = on_stop_profile_ ? stop_tick_ : sample_;
  s.plan_samples = on_stop_profile_ ? stop_ticks_ : plan_length();
  s.mode = running ? mode_ : ArmMode::halted;
  s.fault = fault_code(fault_);
  s.fault_joint = fault_ ? fault_->joint : 0;
  s.fault_tick = fault_ ? fault_->tick : 0;
  s.joint_count = static_cast<std::uint32_t>(joints_.size());
  const bool torque_on = running && mode_ != M::halted;
  for (std::size_t j = 0; j < joints_.size(); ++j)
    s.joints[j] = {out_.sample.joints[j].step.desired_rad, feedback_[j].state.position_rad,
                   feedback_[j].state.velocity_rad_s, torque_on ? out_.torque_nm[j] : 0.0};
  return s;
}

}  // namespace jointd
