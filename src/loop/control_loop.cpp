#include "loop/control_loop.hpp"

#include <sys/resource.h>

#include <algorithm>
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

std::vector<double> theta_max_of(const ArmTick& arm) {
  std::vector<double> theta_max_rad;
  for (std::size_t j = 0; j < arm.joint_count(); ++j) theta_max_rad.push_back(arm.joint(j).table.max_excursion_rad());
  return theta_max_rad;
}

}  // namespace

ControlLoop::ControlLoop(hal::JointBus& bus, std::vector<LoopJoint> joints, const LoopSetup& setup,
                         SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, Heartbeat& heartbeat)
    : bus_(bus),
      arm_(std::move(joints), setup),
      feedback_budget_(setup.feedback_budget),
      telemetry_(telemetry),
      events_(events),
      heartbeat_(heartbeat),
      timer_(setup.period, setup.spin),
      stats_(theta_max_of(arm_)) {}

ControlLoop::~ControlLoop() = default;

void ControlLoop::resume(std::vector<TrajectoryTable> tables) {
  arm_.resume(std::move(tables), stop_request_.load(std::memory_order_acquire));
  estop_.store(false, std::memory_order_release);  // asked for while halted: nothing to stop
}

LoopOutcome ControlLoop::run(std::stop_token stop) noexcept {
  const long faults_before = minor_faults_of_this_thread();
  arm_.start_run();
  last_write_status_ = hal::IoStatus::ok;
  timer_.start();
  while (true) {
    const TimerTick wake = timer_.wait();
    const MonotonicClock::time_point start = MonotonicClock::now();
    ArmTickInput in;
    in.stop_id = stop_request_.load(std::memory_order_acquire);
    in.read_status = bus_.read(start + feedback_budget_, arm_.feedback());
    in.last_write_status = last_write_status_;
    if (std::max(in.read_status, in.last_write_status) != hal::IoStatus::ok) in.io_fault = bus_.io_fault();
    in.overran = wake.overran();
    in.missed_periods = wake.missed_periods;
    in.emergency_stop = estop_.exchange(false, std::memory_order_acq_rel);
    in.stop_signal = stop.stop_requested();
    const ArmTickOutput& out = arm_.tick(in);
    last_write_status_ = out.write ? bus_.write(out.torque_nm) : hal::IoStatus::ok;
    if (out.halt) bus_.halt(*out.halt);
    publish(out, std::max(in.read_status, last_write_status_), wake, start);
    if (out.end) break;
  }
  record_.minor_faults = minor_faults_of_this_thread() - faults_before;
  stats_.account(record_);
  return LoopOutcome{arm_.fault()};
}

void ControlLoop::report(const LoopEvent& event) noexcept {
  if (!events_.try_push(event)) ++record_.events_dropped;
}

void ControlLoop::publish(const ArmTickOutput& out, hal::IoStatus io, const TimerTick& wake,
                          MonotonicClock::time_point start) noexcept {
  const std::chrono::nanoseconds compute = MonotonicClock::now() - start;
  for (std::size_t i = 0; i < out.event_count; ++i) report(out.events[i]);
  if (io != last_io_) {
    report({out.sample.tick, LoopEventKind::io_status_changed, static_cast<std::int64_t>(io)});
    last_io_ = io;
  }
  const LoopTickRecord& tick = out.record;
  record_.saturated = tick.saturated;
  record_.tracked = tick.tracked;
  record_.error_rad = tick.error_rad;
  record_.overran = tick.overran;
  record_.missed_periods = tick.missed_periods;
  record_.events_dropped += out.events_dropped;
  record_.io_problem = io != hal::IoStatus::ok;
  record_.tick = true;
  record_.wake_latency_ns = wake.latency.count();
  record_.compute_ns = compute.count();
  TelemetrySample sample = out.sample;
  sample.wake_latency_ns = wake.latency.count();
  sample.compute_ns = compute.count();
  const JointArray<hal::JointFeedback>& feedback = arm_.feedback();
  const bool held = std::any_of(feedback.begin(), feedback.end(), [](const hal::JointFeedback& f) { return !f.fresh; });
  sample.status = status_bits(io) | (wake.overran() ? kTickOverrun : 0u) | (held ? kTickFeedbackLate : 0u);
  if (!telemetry_.try_push(sample)) ++record_.telemetry_dropped;
  cycles_.store(arm_.ticks(), std::memory_order_relaxed);
  if (wake.overran()) overruns_.store(overruns_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  stats_.account(record_);
  publish_snapshot(!out.end);
  heartbeat_.beat();
}

LoopSnapshot ControlLoop::snapshot() const noexcept {
  // A reader never loses against the loop for long (a publish takes ~100 ns); if it ever did, it
  // gives up rather than spin without end.
  for (int round = 0; round < kSnapshotRounds; ++round) {
    if (const std::optional<LoopSnapshot> s = snapshot_.read()) return *s;
    std::this_thread::yield();
  }
  return LoopSnapshot{};
}

void ControlLoop::monitor() noexcept {
  bus_.read(MonotonicClock::now() + feedback_budget_, arm_.feedback());
  publish_snapshot(false);
}

void ControlLoop::publish_snapshot(bool running) noexcept {
  LoopSnapshot s = arm_.snapshot(running);
  bus_.drive_states({s.drives.data(), bus_.joint_count()});
  snapshot_.publish(s);
}

std::vector<JointState> ControlLoop::last_states() const {
  std::vector<JointState> s;
  for (std::size_t j = 0; j < arm_.joint_count(); ++j) s.push_back(arm_.feedback()[j].state);
  return s;
}

}  // namespace jointd
