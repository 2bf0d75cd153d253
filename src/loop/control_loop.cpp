#include "loop/control_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace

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
      setup_(setup),
      period_s_(std::chrono::duration<double>(setup.period).count()),
      ramp_ticks_(static_cast<std::uint32_t>(std::max(1.0, std::round(setup.faults.controlled_stop_s / period_s_)))),
      telemetry_(telemetry),
      events_(events),
      heartbeat_(heartbeat),
      overrun_policy_(setup.overrun),
      timer_(setup.period),
      run_samples_(setup.service ? kForever : longest(joints_) + setup.hold_ticks),
      feedback_(bus.joint_count()),
      previous_feedback_(bus.joint_count()),
      stale_ticks_(bus.joint_count()),
      ramp_from_nm_(bus.joint_count()),
      torque_nm_(bus.joint_count()) {
  for (const LoopJoint& j : joints_) {
    limiters_.emplace_back(j.limits, period_s_);
    stats_.tracking.emplace_back();
    stats_.theta_max_rad.push_back(j.table.max_excursion_rad());
  }
}

void ControlLoop::resume(std::vector<TrajectoryTable> tables) {
  for (std::size_t j = 0; j < joints_.size(); ++j) joints_[j].table = std::move(tables.at(j));
  delete active_;
  delete offered_.exchange(nullptr);
  delete retired_.exchange(nullptr);
  active_ = nullptr;
  for (TorqueLimiter& l : limiters_) l.reset(0.0);
  run_samples_ = setup_.service ? kForever : longest(joints_) + setup_.hold_ticks;
  sample_ = 0;
  ramp_in_ = true;
  ramp_in_tick_ = 0;
  estop_.store(false, std::memory_order_release);  // asked for while halted: nothing to stop
  overrun_policy_.reset();
}

ControlLoop::~ControlLoop() {
  delete active_;
  delete offered_.load();
  delete retired_.load();
}

bool ControlLoop::offer(std::unique_ptr<LoopPlan>& plan) {
  delete retired_.exchange(nullptr, std::memory_order_acq_rel);
  LoopPlan* expected = nullptr;
  if (!offered_.compare_exchange_strong(expected, plan.get(), std::memory_order_acq_rel)) return false;
  plan.release();
  return true;
}

void ControlLoop::take_offer() noexcept {
  LoopPlan* plan = offered_.exchange(nullptr, std::memory_order_acq_rel);
  if (!plan) return;
  // The previous plan is freed by the next offer(); offer() empties this slot before it can
  // make a new plan available, so it is always empty here.
  retired_.store(active_, std::memory_order_release);
  active_ = plan;
  sample_ = 0;
  run_samples_ = setup_.service ? kForever : longest(plan->tables) + setup_.hold_ticks;
}

std::vector<JointState> ControlLoop::last_states() const {
  std::vector<JointState> s;
  for (std::size_t j = 0; j < joints_.size(); ++j) s.push_back(feedback_[j].state);
  return s;
}

void ControlLoop::report(LoopEventKind kind, std::int64_t value, std::uint32_t joint) noexcept {
  if (!events_.try_push({tick_, kind, value, joint})) ++stats_.events_dropped;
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
                          std::abs(limiters_[j].last_nm()) >= setup_.faults.stale_feedback_min_torque_nm;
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
  const FaultReaction reaction = setup_.faults.reaction(kind);
  report(LoopEventKind::fault, static_cast<std::int64_t>(kind), joint);
  // The first fault is the run's; a worse one during a controlled stop replaces an asked-for stop.
  if (!fault_ || fault_->kind == FaultKind::stop_requested) fault_ = DetectedFault{kind, joint, tick_, reaction};
  sample_out_.fault = static_cast<std::uint8_t>(1 + static_cast<unsigned>(kind));
  if (reaction == FaultReaction::controlled_stop) {
    if (phase_ == Phase::stopping) return false;
    phase_ = Phase::stopping;
    ramp_tick_ = 0;
    for (std::size_t j = 0; j < joints_.size(); ++j) ramp_from_nm_[j] = limiters_[j].last_nm();
    return false;
  }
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
    if (phase_ == Phase::tracking && !ramp_in_) take_offer();  // a move waits for the torque ramp-in
    const hal::IoStatus read_status = bus_.read(start + setup_.feedback_budget, feedback_);

    sample_out_.tick = tick_;
    sample_out_.time_s = static_cast<double>(tick_) * period_s_;
    sample_out_.joint_count = static_cast<std::uint32_t>(joints_.size());
    sample_out_.fault = fault_ ? static_cast<std::uint8_t>(1 + static_cast<unsigned>(fault_->kind)) : 0;
    sample_out_.stopping = phase_ == Phase::stopping;
    sample_out_.plan_id = active_ ? active_->id : 0;
    sample_out_.plan_sample = sample_;
    sample_out_.plan_samples = active_ ? longest(active_->tables) : longest(joints_);
    const double ramp = static_cast<double>(ramp_tick_ + 1) / ramp_ticks_;
    const double ramp_in = ramp_in_ ? std::min(1.0, static_cast<double>(++ramp_in_tick_) / ramp_ticks_) : 1.0;
    if (ramp_in >= 1.0) ramp_in_ = false;
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      LoopJoint& joint = joints_[j];
      const JointState& measured = feedback_[j].state;
      TelemetryJoint& out = sample_out_.joints[j];
      double command_nm;
      if (phase_ == Phase::tracking) {
        const TrajectorySample& desired = table(j).at(sample_);
        const ControlOutput u = joint.controller.compute(desired, measured);
        command_nm = ramp_in * u.torque_nm;
        stats_.tracking[j].add(measured.position_rad - desired.position_rad);
        out.desired_rad = desired.position_rad;
        out.feedforward_nm = ramp_in * u.feedforward_nm;
        out.feedback_nm = ramp_in * u.feedback_nm;
      } else {
        // Gravity held by the model, the motion damped by the PD's k_d; reached at the ramp's end.
        const double hold_nm = inverse_dynamics_nm(joint.model, measured.position_rad, 0.0, 0.0) -
                               joint.controller.gains().kd_nms_per_rad * measured.velocity_rad_s;
        command_nm = (1.0 - ramp) * ramp_from_nm_[j] + ramp * hold_nm;
        out.feedforward_nm = 0.0;
        out.feedback_nm = command_nm;
      }
      const LimitedTorque limited = limiters_[j].apply(command_nm);
      joint.controller.torque_sent(limited.torque_nm);
      if (limited.flags & (kTorqueSaturated | kTorqueRateLimited)) ++stats_.saturated_ticks;
      torque_nm_[j] = limited.torque_nm;
      out.position_rad = measured.position_rad;
      out.velocity_rad_s = measured.velocity_rad_s;
      out.torque_nm = limited.torque_nm;
      out.command_nm = command_nm;
      out.limit_flags = limited.flags;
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
    const bool stop_begins_now = was_tracking && phase_ == Phase::stopping;  // its ramp starts next tick
    hal::IoStatus write_status = hal::IoStatus::ok;
    if (!halted) write_status = bus_.write(torque_nm_);
    last_write_status_ = write_status;

    bool end = halted;
    if (!halted && phase_ == Phase::stopping && !stop_begins_now && ++ramp_tick_ >= ramp_ticks_) {
      bus_.halt(hal::DriveStop::disable);
      report(LoopEventKind::halted, static_cast<std::int64_t>(hal::DriveStop::disable));
      end = true;
    } else if (!halted && phase_ == Phase::tracking && ++sample_ >= run_samples_ &&
               setup_.on_complete != OnComplete::hold) {  // hold: at() keeps the last sample
      ramp_in_ = false;
      if (setup_.on_complete == OnComplete::controlled_stop) {  // not a fault: the ramp of one, from the next tick
        phase_ = Phase::stopping;
        ramp_tick_ = 0;
        for (std::size_t j = 0; j < joints_.size(); ++j) ramp_from_nm_[j] = limiters_[j].last_nm();
      } else {
        bus_.halt(hal::DriveStop::quick_stop);
        report(LoopEventKind::halted, static_cast<std::int64_t>(hal::DriveStop::quick_stop));
        end = true;
      }
    }
    if (first_run && tick_ == 0) report(LoopEventKind::started, 0);
    if (wake.overran()) {
      ++stats_.overruns;
      overruns_.store(stats_.overruns, std::memory_order_relaxed);
      stats_.missed_periods += static_cast<std::uint64_t>(wake.missed_periods);
      report(LoopEventKind::overrun, wake.missed_periods);
    }
    publish(std::max(read_status, write_status), wake.latency, wake.overran(), start);
    if (end) break;
  }
  stats_.minor_faults_in_loop += minor_faults_of_this_thread() - faults_before;
  return LoopOutcome{fault_};
}

void ControlLoop::publish(hal::IoStatus io, std::chrono::nanoseconds wake_latency, bool overran,
                          MonotonicClock::time_point start) noexcept {
  const std::chrono::nanoseconds compute = MonotonicClock::now() - start;
  if (io != hal::IoStatus::ok) ++stats_.io_problem_ticks;
  if (io != last_io_) {
    report(LoopEventKind::io_status_changed, static_cast<std::int64_t>(io));
    last_io_ = io;
  }
  previous_feedback_ = feedback_;
  stats_.wake_latency.add(wake_latency);
  stats_.compute.add(compute);
  sample_out_.wake_latency_ns = wake_latency.count();
  sample_out_.compute_ns = compute.count();
  sample_out_.status = status_bits(io) | (overran ? kTickOverrun : 0u);
  if (!telemetry_.try_push(sample_out_)) ++stats_.telemetry_dropped;
  ++tick_;
  stats_.cycles = tick_;
  cycles_.store(tick_, std::memory_order_relaxed);
  heartbeat_.beat();
}

}  // namespace jointd
