#include "loop/control_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace jointd {

namespace {

std::uint32_t status_bits(hal::IoStatus s) noexcept {
  switch (s) {
    case hal::IoStatus::ok: return 0;
    case hal::IoStatus::feedback_late: return kTickFeedbackLate;
    case hal::IoStatus::send_failed: return kTickSendFailed;
    case hal::IoStatus::bus_error: return kTickBusError;
    case hal::IoStatus::drive_fault: return kTickDriveFault;
  }
  return 0;
}

long minor_faults_of_this_thread() noexcept {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return u.ru_minflt;
}

hal::DriveStop drive_stop(FaultReaction r) noexcept {
  return r == FaultReaction::quick_stop ? hal::DriveStop::quick_stop : hal::DriveStop::disable;
}

std::size_t longest(const std::vector<TrajectoryTable>& tables) noexcept {
  std::size_t n = 0;
  for (const TrajectoryTable& t : tables) n = std::max(n, t.size());
  return n;
}

std::size_t longest(const std::vector<LoopJoint>& joints) noexcept {
  std::size_t n = 0;
  for (const LoopJoint& j : joints) n = std::max(n, j.table.size());
  return n;
}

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

}  // namespace

std::string_view to_string(LoopMotion motion) noexcept {
  switch (motion) {
    case LoopMotion::following: return "following";
    case LoopMotion::decelerating: return "decelerating";
    case LoopMotion::stopped: return "stopped";
    case LoopMotion::controlled_stop: return "controlled_stop";
    case LoopMotion::halted: return "halted";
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

ControlLoop::ControlLoop(hal::JointBus& bus, std::vector<LoopJoint> joints, const LoopSetup& setup,
                         SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, Heartbeat& heartbeat)
    : bus_(bus),
      joints_(std::move(joints)),
      plans_(std::max<std::size_t>(1, setup.queued_plans)),
      setup_(setup),
      period_s_(std::chrono::duration<double>(setup.period).count()),
      ramp_ticks_(static_cast<std::uint32_t>(std::max(1.0, std::round(setup.faults.controlled_stop_s / period_s_)))),
      rest_hold_ticks_(static_cast<std::uint32_t>(ticks_for(kRestHold_s, period_s_))),
      max_settle_ticks_(ticks_for(kMaxSettle_s, period_s_)),
      telemetry_(telemetry),
      events_(events),
      heartbeat_(heartbeat),
      overrun_policy_(setup.overrun),
      timer_(setup.period, setup.spin),
      run_samples_(setup.service ? kForever : longest(joints_) + setup.hold_ticks),
      feedback_(bus.joint_count()),
      previous_feedback_(bus.joint_count()),
      stale_ticks_(bus.joint_count()),
      torque_nm_(bus.joint_count()),
      stop_(bus.joint_count()) {
  for (const LoopJoint& j : joints_) {
    steps_.emplace_back(j.controller, j.limits, j.model, period_s_, setup.adaptation);
    stats_.tracking.emplace_back();
    stats_.theta_max_rad.push_back(j.table.max_excursion_rad());
  }
}

void ControlLoop::resume(std::vector<TrajectoryTable> tables) {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    joints_[j].table = std::move(tables.at(j));
    joints_[j].learning.reset();
  }
  plans_.reset();
  decelerating_ = false;
  stop_seen_ = stop_request_.load(std::memory_order_acquire);  // asked for while halted: nothing to stop
  for (ControlStep& s : steps_) {
    s.reset_limiter(0.0);
    s.restart_adaptation();  // a new run after a halt: the estimate carries on, its window restarts
  }
  run_samples_ = setup_.service ? kForever : longest(joints_) + setup_.hold_ticks;
  sample_ = 0;
  ramp_in_ = true;
  ramp_in_tick_ = 0;
  estop_.store(false, std::memory_order_release);  // asked for while halted: nothing to stop
  overrun_policy_.reset();
}

ControlLoop::~ControlLoop() = default;

void ControlLoop::take_offer() noexcept {
  // The last tick followed the plan's last sample (or the stop is at rest): the next starts now.
  const LoopPlan* active = plans_.active();
  const bool ended = decelerating_ ? stop_tick_ >= stop_ticks_
                                   : sample_ >= (active ? longest(active->tables) : longest(joints_));
  if (!ended || !plans_.take()) return;
  decelerating_ = false;
  sample_ = 0;
  run_samples_ = setup_.service ? kForever : longest(plans_.active()->tables) + setup_.hold_ticks;
}

TrajectorySample ControlLoop::desired(std::size_t j) const noexcept {
  if (decelerating_) return stop_[j].sample(stop_tick_, period_s_, joints_[j].model, setup_.compensation);
  return table(j).at(sample_);
}

std::optional<std::uint32_t> ControlLoop::plan_stops(bool from_measured) noexcept {
  std::optional<std::uint32_t> outside;
  std::size_t ticks = 0;
  for (std::uint32_t j = 0; j < joints_.size(); ++j) {
    TrajectorySample from = desired(j);
    if (from_measured) from = {feedback_[j].state.position_rad, feedback_[j].state.velocity_rad_s, 0.0};
    const JointLimits& limits = joints_[j].limits;
    const PlannedStop plan = plan_stop(from, setup_.faults.controlled_stop_s, period_s_,
                                       stop_deceleration_rad_s2(limits, joints_[j].model), limits);
    if (!plan.inside_limits && !outside) outside = j;
    stop_[j] = plan.profile;
    ticks = std::max(ticks, ticks_for(plan.profile.duration_s(), period_s_));
  }
  decelerating_ = true;
  stop_tick_ = 0;
  stop_ticks_ = ticks;
  return outside;
}

void ControlLoop::take_stop_request() noexcept {
  const std::uint64_t id = stop_request_.load(std::memory_order_acquire);
  if (id == stop_seen_) return;
  stop_seen_ = id;
  plans_.drop_offered_while([id](const LoopPlan& p) noexcept { return p.id < id; });  // queued before the stop
  plan_stops(false);  // the desired trajectory stays inside the limits: a stop from it does too
  stop_id_ = id;
}

bool ControlLoop::begin_controlled_stop(FaultKind kind) noexcept {
  const std::optional<std::uint32_t> outside = plan_stops(stops_from_measured(kind));
  phase_ = Phase::stopping;
  stop_id_ = 0;
  rest_ticks_ = 0;
  if (!outside) return true;
  report(LoopEventKind::stop_escalated, static_cast<std::int64_t>(kind), *outside);
  return false;
}

bool ControlLoop::stop_over(bool stop_requested) noexcept {
  if (stop_tick_ <= stop_ticks_) return false;  // still decelerating
  bool at_rest = true;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const JointState& s = feedback_[j].state;
    at_rest = at_rest && std::abs(s.velocity_rad_s) <= kRestVelocity_rad_s &&
              std::abs(s.position_rad - stop_[j].rest_position_rad()) <= kRestPosition_rad;
  }
  rest_ticks_ = at_rest ? rest_ticks_ + 1 : 0;
  const bool asked_to_end = stop_requested || (fault_ && fault_->kind == FaultKind::stop_requested);
  if (setup_.faults.after_controlled_stop == AfterControlledStop::hold && !asked_to_end) return false;
  return rest_ticks_ >= rest_hold_ticks_ || stop_tick_ - stop_ticks_ >= max_settle_ticks_;
}

LoopMotion ControlLoop::motion() const noexcept {
  if (phase_ == Phase::stopping) return LoopMotion::controlled_stop;
  if (!decelerating_) return LoopMotion::following;
  return stop_tick_ < stop_ticks_ ? LoopMotion::decelerating : LoopMotion::stopped;
}

LoopSnapshot ControlLoop::snapshot() const noexcept {
  // A reader never loses against the loop for long (a publish takes ~100 ns); if it ever did,
  // the last whole value is still better than none.
  while (true)
    if (std::optional<LoopSnapshot> s = snapshot_.read()) return *s;
}

void ControlLoop::publish_snapshot(bool running) noexcept {
  LoopSnapshot s;
  s.cycles = tick_;
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.missed_periods = missed_periods_;
  s.plan_id = decelerating_ ? stop_id_ : (plans_.active() ? plans_.active()->id : 0);
  s.plan_sample = decelerating_ ? stop_tick_ : sample_;
  s.plan_samples = decelerating_ ? stop_ticks_ : (plans_.active() ? longest(plans_.active()->tables) : longest(joints_));
  s.motion = running ? motion() : LoopMotion::halted;
  s.fault = fault_ ? static_cast<std::uint8_t>(1 + static_cast<unsigned>(fault_->kind)) : 0;
  s.fault_joint = fault_ ? fault_->joint : 0;
  s.fault_tick = fault_ ? fault_->tick : 0;
  s.joint_count = static_cast<std::uint32_t>(joints_.size());
  for (std::size_t j = 0; j < joints_.size(); ++j)
    s.joints[j] = {sample_out_.joints[j].desired_rad, feedback_[j].state.position_rad,
                   feedback_[j].state.velocity_rad_s, running ? torque_nm_[j] : 0.0};
  bus_.drive_states({s.drives.data(), joints_.size()});
  snapshot_.publish(s);
}

void ControlLoop::monitor() noexcept {
  bus_.read(MonotonicClock::now() + setup_.feedback_budget, feedback_);
  publish_snapshot(false);
}

ControlLoop::StatsHold::StatsHold(const ControlLoop& loop) : loop_(loop) {
  while (loop_.stats_busy_.exchange(true, std::memory_order_acquire)) std::this_thread::yield();
  loop_.stats_ring_.drain([this](const TickRecord& r) noexcept { loop_.apply(r); });
}

ControlLoop::StatsHold::~StatsHold() { loop_.stats_busy_.store(false, std::memory_order_release); }

void ControlLoop::apply(const TickRecord& r) const noexcept {
  LoopStats& st = stats_;
  st.ticks_unrecorded += r.unrecorded;
  st.telemetry_dropped += r.telemetry_dropped;
  st.events_dropped += r.events_dropped;
  st.minor_faults_in_loop += r.minor_faults;
  if (!r.tick) return;
  ++st.cycles;
  if (r.overran) ++st.overruns;
  st.missed_periods += static_cast<std::uint64_t>(r.missed_periods);
  if (r.io_problem) ++st.io_problem_ticks;
  st.saturated_ticks += r.saturated;
  st.wake_latency.add(std::chrono::nanoseconds(r.wake_latency_ns));
  st.compute.add(std::chrono::nanoseconds(r.compute_ns));
  for (std::size_t j = 0; j < st.tracking.size(); ++j)
    if (r.tracked & (1u << j)) st.tracking[j].add(r.error_rad[j]);
}

void ControlLoop::account() noexcept {
  record_.unrecorded = unrecorded_;
  if (stats_ring_.try_push(record_)) unrecorded_ = 0;
  else if (record_.tick) ++unrecorded_;
  record_ = TickRecord{};
  if (stats_busy_.exchange(true, std::memory_order_acquire)) return;  // a reader has them: it drains
  stats_ring_.drain([this](const TickRecord& r) noexcept { apply(r); });
  stats_busy_.store(false, std::memory_order_release);
}

std::vector<JointState> ControlLoop::last_states() const {
  std::vector<JointState> s;
  for (std::size_t j = 0; j < joints_.size(); ++j) s.push_back(feedback_[j].state);
  return s;
}

void ControlLoop::report(LoopEventKind kind, std::int64_t value, std::uint32_t joint) noexcept {
  if (!events_.try_push({tick_, kind, value, joint})) ++record_.events_dropped;
}

std::optional<FaultKind> ControlLoop::detect(hal::IoStatus read_status, std::uint32_t& joint) noexcept {
  // This tick's read and the last tick's write: a failed send is known only after it.
  const hal::IoStatus io = std::max(read_status, last_write_status_);
  bad_io_ticks_ = io == hal::IoStatus::ok ? 0 : bad_io_ticks_ + 1;
  if (read_status == hal::IoStatus::drive_fault ||
      (setup_.max_bad_io_ticks > 0 && bad_io_ticks_ >= setup_.max_bad_io_ticks)) {
    const hal::IoFault f = bus_.io_fault();
    joint = f.joint;
    return f.kind;
  }
  if (phase_ == Phase::stopping) return std::nullopt;  // already stopping: only the bus can make it worse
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
    switch (check_state(joints_[j].limits, fb.state, sample_out_.joints[j].desired_rad)) {
      case StateViolation::none: break;
      case StateViolation::position: return FaultKind::position_limit;
      case StateViolation::velocity: return FaultKind::velocity_limit;
      case StateViolation::following_error: return FaultKind::following_error;
    }
    if (sample_out_.joints[j].limit_flags & kTorqueNotFinite) return FaultKind::command_not_finite;
  }
  joint = 0;
  return std::nullopt;
}

bool ControlLoop::react(FaultKind kind, std::uint32_t joint) noexcept {
  FaultReaction reaction = setup_.faults.reaction(kind);
  report(LoopEventKind::fault, static_cast<std::int64_t>(kind), joint);
  // The first fault is the run's; a worse one during a controlled stop replaces an asked-for stop.
  const bool the_runs = !fault_ || fault_->kind == FaultKind::stop_requested;
  sample_out_.fault = static_cast<std::uint8_t>(1 + static_cast<unsigned>(kind));
  if (reaction == FaultReaction::controlled_stop) {
    if (phase_ == Phase::stopping) {
      if (the_runs) fault_ = DetectedFault{kind, joint, tick_, reaction};
      return false;
    }
    if (begin_controlled_stop(kind)) {
      if (the_runs) fault_ = DetectedFault{kind, joint, tick_, reaction};
      return false;
    }
    reaction = FaultReaction::quick_stop;  // it cannot come to rest inside the soft limits
  }
  if (the_runs) fault_ = DetectedFault{kind, joint, tick_, reaction};
  bus_.halt(drive_stop(reaction));
  report(LoopEventKind::halted, static_cast<std::int64_t>(drive_stop(reaction)));
  return true;
}

LoopOutcome ControlLoop::run(std::stop_token stop) noexcept {
  const long faults_before = minor_faults_of_this_thread();
  fault_.reset();
  phase_ = Phase::tracking;
  bad_io_ticks_ = 0;
  last_write_status_ = hal::IoStatus::ok;
  for (std::uint32_t& s : stale_ticks_) s = 0;
  const bool first_run = tick_ == 0;
  timer_.start();
  while (true) {
    const TimerTick wake = timer_.wait();
    const MonotonicClock::time_point start = MonotonicClock::now();
    if (phase_ == Phase::tracking && !ramp_in_) {  // a move, or a stop, waits for the torque ramp-in
      take_offer();
      take_stop_request();  // after it: a stop offered behind a move starts from the move's first sample
    }
    const hal::IoStatus read_status = bus_.read(start + setup_.feedback_budget, feedback_);

    sample_out_.tick = tick_;
    sample_out_.time_s = static_cast<double>(tick_) * period_s_;
    sample_out_.joint_count = static_cast<std::uint32_t>(joints_.size());
    sample_out_.fault = fault_ ? static_cast<std::uint8_t>(1 + static_cast<unsigned>(fault_->kind)) : 0;
    sample_out_.stopping = phase_ == Phase::stopping;
    const LoopPlan* active = plans_.active();
    sample_out_.plan_id = decelerating_ ? stop_id_ : active ? active->id : 0;
    sample_out_.plan_sample = decelerating_ ? stop_tick_ : sample_;
    sample_out_.plan_samples = decelerating_ ? stop_ticks_ : active ? longest(active->tables) : longest(joints_);
    const double ramp_in = ramp_in_ ? std::min(1.0, static_cast<double>(++ramp_in_tick_) / ramp_ticks_) : 1.0;
    if (ramp_in >= 1.0) ramp_in_ = false;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const JointState& measured = feedback_[j].state;
      ControlStep& step = steps_[j];
      TelemetryJoint& out = sample_out_.joints[j];
      const IterativeLearning* learned = !decelerating_ ? learning(j) : nullptr;  // a stop has no table
      const StepOutput& s = decelerating_ ? step.track_sample(desired(j), measured, ramp_in)
                                          : step.track(table(j), sample_, measured, learned, ramp_in);
      // A controlled stop's error is not tracking's; nor is a held sample's (a missed answer: the
      // last one, a period or more old), which is no measurement of this tick.
      if (phase_ == Phase::tracking && feedback_[j].fresh) {
        record_.error_rad[j] = s.error_rad;
        record_.tracked |= 1u << j;
        if (active && active->errors && !decelerating_) active->errors->record(j, sample_, s.error_rad);
      }
      if (s.saturated()) ++record_.saturated;
      torque_nm_[j] = s.torque_nm;
      const AdaptiveFeedforward* adaptive = step.adaptive();
      out = {s.desired_rad, s.position_rad, s.velocity_rad_s, s.feedforward_nm, s.feedback_nm, s.torque_nm,
             s.command_nm, s.limit_flags,
             adaptive ? static_cast<std::uint8_t>(1 + static_cast<unsigned>(adaptive->state())) : std::uint8_t{0},
             learned != nullptr, s.estimate, learned ? ramp_in * learned->correction_nm(sample_) : 0.0};
    }

    // Faults, worst first: the bus and the drives, the state, then timing and requests.
    bool halted = false;
    std::uint32_t joint = 0;
    const bool was_tracking = phase_ == Phase::tracking;
    const OverrunFault overrun = overrun_policy_.record(wake.overran());
    if (const std::optional<FaultKind> kind = detect(read_status, joint)) {
      halted = react(*kind, joint);
    } else if (phase_ == Phase::tracking && overrun != OverrunFault::none) {
      report(LoopEventKind::overrun_fault, static_cast<std::int64_t>(overrun));
      halted = react(FaultKind::overrun, 0);
    } else if (estop_.exchange(false, std::memory_order_acq_rel)) {
      halted = react(FaultKind::emergency_stop, 0);
    } else if (phase_ == Phase::tracking && stop.stop_requested()) {
      halted = react(FaultKind::stop_requested, 0);
    }
    const bool stop_begins_now = was_tracking && phase_ == Phase::stopping;  // planned from this tick's state
    hal::IoStatus write_status = hal::IoStatus::ok;
    if (!halted) write_status = bus_.write(torque_nm_);
    last_write_status_ = write_status;

    bool end = halted;
    if (!halted && phase_ == Phase::stopping) {
      ++stop_tick_;  // past the deceleration: held at rest
      if (!stop_begins_now && stop_over(stop.stop_requested())) {
        bus_.halt(hal::DriveStop::disable);
        report(LoopEventKind::halted, static_cast<std::int64_t>(hal::DriveStop::disable));
        end = true;
      }
    } else if (!halted && phase_ == Phase::tracking && decelerating_) {
      if (stop_tick_ < stop_ticks_) ++stop_tick_;  // then held at rest
    } else if (!halted && phase_ == Phase::tracking && ++sample_ >= run_samples_ &&
               setup_.on_complete != OnComplete::hold) {  // hold: at() keeps the last sample
      ramp_in_ = false;
      // controlled_stop: not a fault, the stop of one from the trajectory's end, from the next tick.
      if (setup_.on_complete != OnComplete::controlled_stop || !begin_controlled_stop(FaultKind::stop_requested)) {
        bus_.halt(hal::DriveStop::quick_stop);
        report(LoopEventKind::halted, static_cast<std::int64_t>(hal::DriveStop::quick_stop));
        end = true;
      }
    }
    if (first_run && tick_ == 0) report(LoopEventKind::started, 0);
    if (wake.overran()) {
      overruns_.store(overruns_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      missed_periods_ += static_cast<std::uint64_t>(wake.missed_periods);
      record_.overran = true;
      record_.missed_periods = wake.missed_periods;
      report(LoopEventKind::overrun, wake.missed_periods);
    }
    publish(std::max(read_status, write_status), wake.latency, wake.overran(), start, end);
    if (end) break;
  }
  record_.minor_faults = minor_faults_of_this_thread() - faults_before;
  account();
  return LoopOutcome{fault_};
}

void ControlLoop::publish(hal::IoStatus io, std::chrono::nanoseconds wake_latency, bool overran,
                          MonotonicClock::time_point start, bool last) noexcept {
  const std::chrono::nanoseconds compute = MonotonicClock::now() - start;
  record_.io_problem = io != hal::IoStatus::ok;
  if (io != last_io_) {
    report(LoopEventKind::io_status_changed, static_cast<std::int64_t>(io));
    last_io_ = io;
  }
  previous_feedback_ = feedback_;
  record_.tick = true;
  record_.wake_latency_ns = wake_latency.count();
  record_.compute_ns = compute.count();
  sample_out_.wake_latency_ns = wake_latency.count();
  sample_out_.compute_ns = compute.count();
  const bool held = std::any_of(feedback_.begin(), feedback_.end(), [](const hal::JointFeedback& f) { return !f.fresh; });
  sample_out_.status = status_bits(io) | (overran ? kTickOverrun : 0u) | (held ? kTickFeedbackLate : 0u);
  if (!telemetry_.try_push(sample_out_)) ++record_.telemetry_dropped;
  ++tick_;
  cycles_.store(tick_, std::memory_order_relaxed);
  account();
  publish_snapshot(!last);
  heartbeat_.beat();
}

}  // namespace jointd
