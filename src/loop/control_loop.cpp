#include "loop/control_loop.hpp"

#include <sys/resource.h>

#include <algorithm>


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

}  // namespace

std::string_view to_string(LoopEnd end) noexcept {
  switch (end) {
    case LoopEnd::completed: return "completed";
    case LoopEnd::stop_requested: return "stop requested";
    case LoopEnd::overrun_fault: return "overrun fault";
    case LoopEnd::drive_fault: return "drive fault";
    case LoopEnd::bus_fault: return "bus fault";
  }
  return "unknown";
}

ControlLoop::ControlLoop(hal::JointBus& bus, std::vector<TrajectoryTable> tables, std::vector<Controller> controllers,
                         const LoopSetup& setup, SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events,
                         Heartbeat& heartbeat)
    : bus_(bus),
      tables_(std::move(tables)),
      controllers_(std::move(controllers)),
      setup_(setup),
      telemetry_(telemetry),
      events_(events),
      heartbeat_(heartbeat),
      overrun_policy_(setup.overrun),
      timer_(setup.period),
      feedback_(bus.joint_count()),
      torque_nm_(bus.joint_count()) {
  stats_.tracking.resize(tables_.size());
  for (const TrajectoryTable& t : tables_) stats_.theta_max_rad.push_back(t.max_excursion_rad());
}

void ControlLoop::report(std::uint64_t k, LoopEventKind kind, std::int64_t value) noexcept {
  if (!events_.try_push({k, kind, value})) ++stats_.events_dropped;
}

LoopEnd ControlLoop::run(std::stop_token stop) noexcept {
  const long faults_before = minor_faults_of_this_thread();
  timer_.start();
  LoopEnd end = LoopEnd::completed;
  for (std::uint64_t k = 0; k < setup_.total_ticks; ++k) {
    if (stop.stop_requested()) {
      end = LoopEnd::stop_requested;
      break;
    }
    const TimerTick wake = timer_.wait();
    const hal::IoStatus io = tick(k, wake.latency, wake.overran());
    if (k == 0) report(k, LoopEventKind::started, 0);
    if (wake.overran()) {
      ++stats_.overruns;
      overruns_.store(stats_.overruns, std::memory_order_relaxed);
      stats_.missed_periods += static_cast<std::uint64_t>(wake.missed_periods);
      report(k, LoopEventKind::overrun, wake.missed_periods);
    }
    if (const std::optional<LoopEnd> fault = io_verdict(io)) {
      report(k, LoopEventKind::io_fault, static_cast<std::int64_t>(io));
      end = *fault;
      break;
    }
    if (const OverrunFault f = overrun_policy_.record(wake.overran()); f != OverrunFault::none) {
      report(k, LoopEventKind::overrun_fault, static_cast<std::int64_t>(f));
      end = LoopEnd::overrun_fault;
      break;
    }
  }
  stats_.minor_faults_in_loop = minor_faults_of_this_thread() - faults_before;
  return end;
}

std::optional<LoopEnd> ControlLoop::io_verdict(hal::IoStatus io) noexcept {
  bad_io_ticks_ = io == hal::IoStatus::ok ? 0 : bad_io_ticks_ + 1;
  if (io == hal::IoStatus::drive_fault) return LoopEnd::drive_fault;
  if (setup_.max_bad_io_ticks > 0 && bad_io_ticks_ >= setup_.max_bad_io_ticks) return LoopEnd::bus_fault;
  return std::nullopt;
}

hal::IoStatus ControlLoop::tick(std::uint64_t k, std::chrono::nanoseconds wake_latency, bool overran) noexcept {
  const MonotonicClock::time_point start = MonotonicClock::now();
  const hal::IoStatus read_status = bus_.read(start + setup_.feedback_budget, feedback_);

  TelemetrySample sample;
  sample.tick = k;
  sample.time_s = static_cast<double>(k) * std::chrono::duration<double>(setup_.period).count();
  sample.joint_count = static_cast<std::uint32_t>(tables_.size());
  for (std::size_t j = 0; j < tables_.size(); ++j) {
    const TrajectorySample& desired = tables_[j].at(k);
    const JointState& measured = feedback_[j].state;
    const ControlOutput u = controllers_[j].compute(desired, measured);
    torque_nm_[j] = u.torque_nm;
    stats_.tracking[j].add(measured.position_rad - desired.position_rad);
    sample.joints[j] = {desired.position_rad, measured.position_rad, measured.velocity_rad_s,
                        u.feedforward_nm,     u.feedback_nm,         u.torque_nm, u.torque_nm, 0};
  }
  const hal::IoStatus write_status = bus_.write(torque_nm_);
  const std::chrono::nanoseconds compute = MonotonicClock::now() - start;

  const hal::IoStatus io = std::max(read_status, write_status);
  if (io != hal::IoStatus::ok) ++stats_.io_problem_ticks;
  if (io != last_io_) {
    report(k, LoopEventKind::io_status_changed, static_cast<std::int64_t>(io));
    last_io_ = io;
  }
  stats_.wake_latency.add(wake_latency);
  stats_.compute.add(compute);
  sample.wake_latency_ns = wake_latency.count();
  sample.compute_ns = compute.count();
  sample.status = status_bits(read_status) | status_bits(write_status) | (overran ? kTickOverrun : 0u);
  if (!telemetry_.try_push(sample)) ++stats_.telemetry_dropped;
  stats_.cycles = k + 1;
  cycles_.store(k + 1, std::memory_order_relaxed);
  heartbeat_.beat();
  return io;
}

}  // namespace jointd
