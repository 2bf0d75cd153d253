#include "daemon/daemon.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <utility>

#include "daemon/drive_report.hpp"
#include "daemon/event_logger.hpp"
#include "daemon/loop_config.hpp"
#include "daemon/loop_summary.hpp"
#include "loop/watchdog_supervisor.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

namespace {

constexpr std::size_t kEventRingCapacity = 1024;
constexpr auto kSupervisePeriod = std::chrono::milliseconds(100);
constexpr auto kStatusPeriod = std::chrono::seconds(1);

// Waits up to `timeout` for SIGTERM or SIGINT (blocked in every thread, see block_stop_signals).
std::optional<int> wait_for_stop_signal(std::chrono::milliseconds timeout) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  const timespec ts = to_timespec(timeout);
  const int sig = sigtimedwait(&set, nullptr, &ts);
  if (sig > 0) return sig;
  return std::nullopt;
}

std::vector<std::string> joint_names(const DaemonConfig& config) {
  std::vector<std::string> names;
  for (const DaemonJoint& j : config.joints) names.push_back(j.name);
  return names;
}

RealtimeThreadConfig thread_config(const DaemonConfig& config) {
  RealtimeThreadConfig rt;
  rt.priority = config.realtime.priority;
  rt.cpus = config.realtime.cpu_affinity;
  rt.policy = config.realtime.policy;
  return rt;
}

// Each drive's state at the end, for the summary (daemon/drive_report.hpp); the sim backend has
// none.
nlohmann::json drives_at_end(const DaemonConfig& config, const hal::JointBus& bus) {
  std::array<hal::DriveState, kMaxJoints> drives{};
  bus.drive_states({drives.data(), bus.joint_count()});
  return drives_json(config, {drives.data(), bus.joint_count()}, MonotonicClock::now());
}

}  // namespace

void block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

Daemon::RealtimeMemory::RealtimeMemory(const DaemonConfig& config) {
  spdlog::info("{}", describe_run(config));  // the start-up line comes first
  const RealtimePolicy policy = config.realtime.policy;
  if (policy == RealtimePolicy::none) return;
  if (auto shortfall = lock_memory(policy)) spdlog::warn("real-time: {}", *shortfall);
  dma_latency.emplace();
  if (dma_latency->shortfall()) spdlog::warn("real-time: {}", *dma_latency->shortfall());
}

Daemon::ConfiguredBus::ConfiguredBus(JointBackend& backend) : bus(backend.bus()) {
  bus.configure();
  backend.log_configured();
}

Daemon::ConfiguredBus::~ConfiguredBus() { bus.deactivate(); }

// Everything that allocates or can fail happens here, before the loop starts. The telemetry file
// is opened at enabling: a start that fails leaves the previous run's file as it was. The loop
// thread is set up before the drives are enabled and waits at its start: once enabled (holding
// zero torque, and watching for SYNC), the first tick follows within microseconds.
Daemon::Daemon(const DaemonConfig& config, std::unique_ptr<JointBackend> backend)
    : config_(config),
      names_(joint_names(config)),
      memory_(config),
      notifier_(SystemdNotifier::from_environment()),
      telemetry_(static_cast<std::size_t>(config.telemetry.ring_capacity_samples)),
      events_(kEventRingCapacity),
      backend_(std::move(backend)),
      configured_(*backend_),
      recorder_(make_flight_recorder(config, names_)),
      writer_(telemetry_, events_, "", EventLogger{config.faults, names_, backend_->drive_locations()},
              recorder_ ? &*recorder_ : nullptr, log_flight_record),
      loop_(backend_->bus(), make_loop_joints(config), make_loop_setup(config), telemetry_, events_, heartbeat_),
      thread_(thread_config(config),
              [this](std::stop_token stop) {
                if (!handshake_.wait_start()) return;
                do {
                  outcome_ = loop_.run(stop);
                  handshake_.run_ended();
                } while (handshake_.wait_next());
              }),
      supervisor_(config.mode, config.faults.auto_retries) {
  // From here on the loop thread exists: whatever throws must end it before it is joined
  // (end_loop_thread_), or jointd would wait for that thread for ever, its error unprinted.
  for (const std::string& s : thread_.report().shortfalls) spdlog::warn("real-time: {}", s);
  spdlog::info("loop thread jointd-rt: {} priority {}", thread_.report().sched_policy, thread_.report().priority);
  if (config.mode == DaemonMode::service) {  // bound before the drives are touched: a second jointd stops here
    handler_.emplace(config, loop_, thread_.report().sched_policy);
    server_.emplace(config.service, *handler_);
    spdlog::info("service mode: commands on {}", server_->socket_path());
  }
}

Daemon::~Daemon() = default;

JointArray<hal::JointFeedback> Daemon::measure() {
  // Fresh feedback, or the hold would start from an older sample and the loop's first tick with
  // this miss counted against it: a drive that missed one SYNC is asked again.
  JointArray<hal::JointFeedback> now(backend_->bus().joint_count());
  for (int sync = 1; sync <= kMeasureSyncs; ++sync) {
    if (backend_->bus().read(hal::Clock::now() + *feedback_budget_, now) != hal::IoStatus::ok)
      throw std::runtime_error(
          "no feedback from the enabled drives: " + std::string(to_string(backend_->bus().io_fault().kind)) +
          " on joint " + names_.at(backend_->bus().io_fault().joint));
    if (std::all_of(now.begin(), now.end(), [](const hal::JointFeedback& f) { return f.fresh; })) return now;
  }
  throw std::runtime_error("no fresh feedback from the enabled drives in " + std::to_string(kMeasureSyncs) + " SYNCs");
}

std::vector<TrajectoryTable> Daemon::hold_tables(const JointArray<hal::JointFeedback>& now) const {
  return make_joint_tables(config_, [&](std::size_t j) { return hold_at(now[j].state.position_rad); });
}

std::optional<SupervisorEvent> Daemon::perform(SupervisorAction action) {
  switch (action) {
    case SupervisorAction::none: break;
    case SupervisorAction::enable:
      backend_->bus().activate();
      if (!feedback_budget_) {  // from the enabling cycles' figures, fixed before the first tick
        feedback_budget_ = backend_->fix_feedback_budget();
        loop_.set_feedback_budget(*feedback_budget_);
      }
      if (handler_) loop_.resume(hold_tables(measure()));  // torque ramps in from zero
      if (!config_.telemetry.csv_path.empty())             // before the first tick
        writer_.open_csv(config_.telemetry.csv_path,
                         {config_.telemetry.max_bytes, config_.telemetry.every_n_ticks,
                          [](const std::string& problem) { spdlog::error("{}", problem); }});
      return SupervisorEvent::enabled;
    case SupervisorAction::start_loop:
      handshake_.start();
      // After the start: the log must not delay the first tick. The enabling cycles' figures
      // are not written while the loop runs.
      backend_->log_enabled();
      break;
    case SupervisorAction::abandon_start: handshake_.end(); break;
    case SupervisorAction::stop_loop: thread_.request_stop(); break;
    case SupervisorAction::hold_faulted:
      handler_->set_faulted(outcome_);
      spdlog::warn("{}: drives halted; waiting for fault-reset", describe(outcome_, names_));
      notifier_.status(std::string(to_string(state())) + ": " + describe(outcome_, names_));
      break;
    case SupervisorAction::reset: return reset();
    case SupervisorAction::retry: return retry();
    case SupervisorAction::resume_loop: handshake_.resume(); break;
  }
  return std::nullopt;
}

std::optional<SupervisorEvent> Daemon::reset() {
  try {
    backend_->bus().deactivate();
    backend_->bus().activate();
    loop_.resume(hold_tables(measure()));
  } catch (const std::exception& e) {  // the drives stay disabled; a later fault-reset may try again
    const bool refused = dynamic_cast<const hal::EnableRefused*>(&e) != nullptr;
    spdlog::error("fault-reset {}: {}", refused ? "refused" : "failed", e.what());
    handler_->set_reset_failed(e.what());
    return SupervisorEvent::reset_failed;
  }
  spdlog::info("fault reset: drives enabled, holding the measured position");
  handler_->set_running();
  return SupervisorEvent::reset_done;
}

std::optional<SupervisorEvent> Daemon::retry() {
  spdlog::warn("{}: automatic retry {} of {}: fault reset, enable, resume from the measured position",
               describe(outcome_, names_), config_.faults.auto_retries - supervisor_.retries_left(),
               config_.faults.auto_retries);
  try {
    backend_->bus().deactivate();  // confirms the halt
    backend_->log_stopped();
    backend_->bus().activate();
    // Where the joints are now: they were not held while the drives were off.
    const JointArray<hal::JointFeedback> now = measure();
    const double elapsed_s = static_cast<double>(loop_.last_sample()) * config_.control_period_s;
    loop_.resume(make_joint_tables(config_, [&](std::size_t j) {
      return resume_from(config_.joints[j].trajectory, elapsed_s, now[j].state.position_rad);
    }));
  } catch (const std::exception& e) {
    const bool refused = dynamic_cast<const hal::EnableRefused*>(&e) != nullptr;
    spdlog::error("automatic retry {}: {}", refused ? "refused" : "failed", e.what());
    return SupervisorEvent::retry_failed;
  }
  return SupervisorEvent::retry_done;
}

void Daemon::feed(SupervisorEvent event, ExitCode exit_code) {
  auto transition = [&](SupervisorEvent e, ExitCode code) {
    const SupervisorAction action = supervisor_.on(e, code);
    if (handler_) handler_->set_supervisor(supervisor_.state());  // before the action: status sees the new state
    return action;
  };
  for (std::optional<SupervisorEvent> next = perform(transition(event, exit_code)); next;)
    next = perform(transition(*next, kExitOk));
}

DaemonState Daemon::state() {
  return handler_ ? handler_->state() : daemon_state(snapshot_facts(supervisor_.state(), loop_.snapshot()));
}

int Daemon::run(const DaemonOptions& options) {
  try {
    feed(SupervisorEvent::configured);  // enable, then the first tick
  } catch (...) {
    feed(SupervisorEvent::start_failed);  // the loop thread ends without running
    throw;
  }
  supervise();
  return finish(options);
}

void Daemon::supervise() {
  std::jthread server_thread;
  if (server_) server_thread = std::jthread([this](std::stop_token st) { server_->run(st); });
  std::optional<WatchdogSupervisor> watchdog;
  if (const auto interval = notifier_.watchdog_interval())
    watchdog.emplace(notifier_, heartbeat_, *interval / 2,
                     [] { spdlog::error("control loop stalled: withholding the systemd watchdog"); });

  // One supervision period, or less if SIGTERM or SIGINT comes.
  auto wait_period = [&] {
    if (const auto sig = wait_for_stop_signal(kSupervisePeriod)) {
      spdlog::info("{} received: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      feed(SupervisorEvent::stop_signal);
    }
  };
  bool ready_sent = false;
  auto next_status = std::chrono::steady_clock::now();
  // The states that wait (supervisor_wait; the others pass within feed()), until the loop has
  // ended for good.
  while (supervisor_.state() != SupervisorState::shutting_down || !run_done()) {
    const SupervisorWait wait = supervisor_wait(supervisor_.state());
    wait_period();
    if (wait.loop_halted) {
      // The drives are stopped, the loop is not ticking, on purpose: keep the watchdog fed from
      // here. A reset asked for in the same period as a stop signal is not done: a stop wins.
      heartbeat_.beat();
      loop_.monitor();  // status shows where the joints are, not where they were at the halt
      if (handler_->take_fault_reset()) feed(SupervisorEvent::fault_reset_asked);
    }
    if (wait.loop_ticks) {
      if (handler_) handler_->pump();
      if (!ready_sent && loop_.cycles() > 0) {  // READY=1 only once the loop really runs
        notifier_.ready();
        ready_sent = true;
      }
      if (std::chrono::steady_clock::now() >= next_status) {
        next_status += kStatusPeriod;
        notifier_.status(std::string(to_string(state())) + ": tick " + std::to_string(loop_.cycles()) + ", overruns " +
                         std::to_string(loop_.overruns()));
      }
      if (run_done())
        feed(outcome_.fault ? SupervisorEvent::loop_faulted : SupervisorEvent::loop_completed, outcome_.exit_code());
    }
  }
  handshake_.end();
  thread_.join();
  if (server_thread.joinable()) {
    server_thread.request_stop();
    server_->wake();
    server_thread.join();
  }
}

int Daemon::finish(const DaemonOptions& options) {
  backend_->bus().deactivate();  // at once; ConfiguredBus covers the paths that throw
  backend_->log_stopped();
  backend_->log_run_end();
  notifier_.stopping();
  writer_.finish();
  spdlog::info("control loop ended: {}; {} telemetry samples written", describe(outcome_, names_),
               writer_.samples_written());

  const int code = outcome_.exit_code();
  // The joints are stopped and the code is the run's: reporting must not change it.
  try {
    const LoopSummary summary{outcome_, config_.controller, thread_.report().sched_policy, names_, &loop_.stats()};
    const std::optional<BusSummary> bus_counts = backend_->bus_summary();
    const nlohmann::json drives = drives_at_end(config_, backend_->bus());
    print_summary(std::cout, summary, bus_counts, drives);
    if (!options.summary_json_path.empty()) {
      nlohmann::json json = summary_to_json(summary, bus_counts);
      json["drives"] = drives;
      std::ofstream f(options.summary_json_path);
      f << json.dump(2) << "\n";
      f.close();
      if (!f) spdlog::error("cannot write the summary to {}: {}", options.summary_json_path, std::strerror(errno));
    }
  } catch (const std::exception& e) {
    spdlog::error("cannot report the run's summary: {}", e.what());
  }
  return code;
}

int run_daemon(const DaemonConfig& config, const DaemonOptions& options) {
  Daemon daemon(config, make_backend(config));
  return daemon.run(options);
}

}  // namespace jointd
