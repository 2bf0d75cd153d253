#include "daemon/daemon.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <latch>
#include <memory>
#include <optional>
#include <semaphore>
#include <utility>

#include "daemon/flight_recording.hpp"
#include "daemon/joint_backend.hpp"
#include "daemon/loop_config.hpp"
#include "daemon/service_handler.hpp"
#include "daemon/supervisor.hpp"
#include "service/control_server.hpp"
#include "loop/control_loop.hpp"
#include "daemon/loop_summary.hpp"
#include "loop/realtime.hpp"
#include "loop/sd_notify.hpp"
#include "loop/telemetry_writer.hpp"
#include "loop/watchdog_supervisor.hpp"

namespace jointd {

namespace {

constexpr std::size_t kEventRingCapacity = 1024;
constexpr auto kSupervisePeriod = std::chrono::milliseconds(100);
constexpr auto kStatusPeriod = std::chrono::seconds(1);

// Logs the loop's events. Overruns can come every tick (a loaded machine, a slow bus): the first
// is logged at once, the rest as one line a second with their count. Runs on the writer thread.
class EventLogger {
 public:
  EventLogger(const FaultSettings& faults, std::vector<std::string> joint_names, std::vector<std::string> locations)
      : faults_(faults), names_(std::move(joint_names)), locations_(std::move(locations)) {}

  void operator()(const LoopEvent& e) {
    switch (e.kind) {
      case LoopEventKind::started: spdlog::info("control loop running"); break;
      case LoopEventKind::overrun: overrun(e); break;
      case LoopEventKind::io_status_changed:
        spdlog::warn("tick {}: bus I/O is now '{}'", e.tick, hal::to_string(static_cast<hal::IoStatus>(e.value)));
        break;
      case LoopEventKind::overrun_fault:
        spdlog::error("tick {}: overrun policy tripped ({})", e.tick, to_string(static_cast<OverrunFault>(e.value)));
        break;
      case LoopEventKind::fault: {
        const auto kind = static_cast<FaultKind>(e.value);
        std::string joint = e.joint < names_.size() ? names_[e.joint] : std::to_string(e.joint);
        if (e.joint < locations_.size() && !locations_[e.joint].empty()) joint += " (" + locations_[e.joint] + ")";
        if (exit_code(kind) == kExitOk)
          spdlog::info("tick {}: {}: {}", e.tick, to_string(kind), to_string(faults_.reaction(kind)));
        else
          spdlog::error("tick {}: fault {} on joint {}: {}", e.tick, to_string(kind), joint,
                        to_string(faults_.reaction(kind)));
        break;
      }
      case LoopEventKind::stop_escalated: {
        const std::string joint = e.joint < names_.size() ? names_[e.joint] : std::to_string(e.joint);
        spdlog::error("tick {}: joint {} cannot come to rest inside its soft limits at the allowed deceleration: "
                      "{}'s controlled stop is a quick stop instead", e.tick, joint, to_string(static_cast<FaultKind>(e.value)));
        break;
      }
      case LoopEventKind::halted:
        spdlog::info("tick {}: drives halted ({})", e.tick,
                     static_cast<hal::DriveStop>(e.value) == hal::DriveStop::quick_stop ? "quick stop" : "disable voltage");
        break;
    }
  }

 private:
  void overrun(const LoopEvent& e) {
    ++pending_;
    missed_ += e.value;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(1)) return;
    if (pending_ == 1)
      spdlog::warn("tick {} overran: {} period(s) skipped", e.tick, e.value);
    else
      spdlog::warn("{} overruns up to tick {}, {} period(s) skipped", pending_, e.tick, missed_);
    last_ = now;
    pending_ = 0;
    missed_ = 0;
  }

  const FaultSettings& faults_;
  std::vector<std::string> names_;
  std::vector<std::string> locations_;  // "bus can1, node 2" per joint; empty: the sim backend
  std::chrono::steady_clock::time_point last_{};
  std::uint64_t pending_ = 0;
  std::int64_t missed_ = 0;
};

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

// Where the joints are now, after enabling: fresh feedback of every joint, or throws.
JointArray<hal::JointFeedback> measure(hal::JointBus& bus, const LoopSetup& setup) {
  JointArray<hal::JointFeedback> now(bus.joint_count());
  if (bus.read(hal::Clock::now() + setup.feedback_budget, now) != hal::IoStatus::ok)
    throw std::runtime_error("no fresh feedback from the enabled drives");
  return now;
}

// Service mode: every joint held where it is.
std::vector<TrajectoryTable> hold_tables(const DaemonConfig& config, const JointArray<hal::JointFeedback>& now) {
  return make_joint_tables(config, [&](std::size_t j) { return hold_at(now[j].state.position_rad); });
}

// The loop thread's waits, and the main thread's answers to them: the thread waits to start (the
// drives being enabled), then after each run for a resume (a fault reset or an automatic retry)
// or its end. The main thread reads a run's outcome once run_done() is true.
class LoopThreadHandshake {
 public:
  // Loop thread.
  /// Until start() or end(); false: ended before it started, the loop must not run.
  bool wait_start() {
    gate_.wait();
    return !abandoned_.load(std::memory_order_acquire);
  }
  void run_ended() { done_.store(true, std::memory_order_release); }
  /// Until resume() or end(); true: run again.
  bool wait_next() {
    next_.acquire();
    return again_.load(std::memory_order_acquire);
  }

  // Main thread.
  void start() {
    started_ = true;
    gate_.count_down();
  }
  bool run_done() const { return done_.load(std::memory_order_acquire); }
  void resume() {
    done_.store(false, std::memory_order_release);
    again_.store(true, std::memory_order_release);
    next_.release();
  }
  /// Before start(): the loop thread ends without running; after: it ends after its run. Once.
  void end() {
    if (std::exchange(ended_, true)) return;
    if (!started_) {
      abandoned_.store(true, std::memory_order_release);
      gate_.count_down();
      return;
    }
    again_.store(false, std::memory_order_release);
    next_.release();
  }

 private:
  std::latch gate_{1};
  std::atomic<bool> abandoned_{false};
  std::atomic<bool> done_{false};
  // Counting: end() may follow a resume() that the thread has not taken yet.
  std::counting_semaphore<2> next_{0};
  std::atomic<bool> again_{false};
  bool started_ = false;  // main thread only, like ended_
  bool ended_ = false;
};

}  // namespace

timespec to_timespec(std::chrono::nanoseconds duration) noexcept {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(duration);
  return timespec{static_cast<time_t>(s.count()), static_cast<long>((duration - s).count())};
}

void block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int run_daemon(const DaemonConfig& config, const DaemonOptions& options) {
  const RealtimePolicy policy = config.realtime.policy;

  // Everything that allocates or can fail happens here, before the loop starts.
  std::vector<std::string> names;
  for (const DaemonJoint& j : config.joints) names.push_back(j.name);
  std::vector<LoopJoint> joints = make_loop_joints(config);
  LoopSetup setup = make_loop_setup(config);
  spdlog::info("{}", describe_run(config));

  std::optional<CpuDmaLatencyRequest> dma_latency;
  if (policy != RealtimePolicy::none) {
    if (auto shortfall = lock_memory(policy)) spdlog::warn("real-time: {}", *shortfall);
    dma_latency.emplace();
    if (dma_latency->shortfall()) spdlog::warn("real-time: {}", *dma_latency->shortfall());
  }
  const SystemdNotifier notifier = SystemdNotifier::from_environment();

  SpscRing<TelemetrySample> telemetry(static_cast<std::size_t>(config.telemetry.ring_capacity_samples));
  SpscRing<LoopEvent> events(kEventRingCapacity);
  JointBackend backend = make_backend(config);
  hal::JointBus* bus = backend.bus.get();
  if (backend.can) {  // the configured budget, or the one derived from the mapping's bus time
    setup.feedback_budget = backend.can->feedback_budget();
    if (const auto warning = backend.can->budget_warning()) spdlog::warn("CAN: {}", *warning);
    spdlog::info("CAN feedback budget {:.0f} us after SYNC{}", 1e-3 * static_cast<double>(setup.feedback_budget.count()),
                 config.can.feedback_budget_s ? "" : " (derived from the mapping's bus time and can.drive_latency_s)");
  }
  bus->configure();
  if (backend.can) {
    spdlog::info("drives configured: {}", backend.can->setup_report());
    for (std::size_t j = 0; j < config.joints.size(); ++j)
      spdlog::info("joint {}: drive node {} ready, rated torque {:.3f} N·m, torque limit {:.3f} N·m", names[j],
                   config.joints[j].drive.node_id, backend.can->rated_torque_nm(j), config.joints[j].limits.max_torque_nm);
  }
  struct Deactivate {  // whatever fails from here on, the joints are stopped
    hal::JointBus& bus;
    ~Deactivate() { bus.deactivate(); }
  } deactivate_on_exit{*bus};

  std::optional<FlightRecorder> recorder = make_flight_recorder(config, names);
  // The telemetry file is opened below, once the drives are enabled: a start that fails leaves the
  // previous run's file as it was.
  TelemetryWriter writer(telemetry, events, "", EventLogger{config.faults, names, drive_locations(backend)}, recorder ? &*recorder : nullptr,
                         log_flight_record);
  Heartbeat heartbeat;
  ControlLoop loop(*bus, std::move(joints), setup, telemetry, events, heartbeat);
  LoopOutcome outcome;
  // The loop thread is set up before the drives are enabled and waits at the start: once enabled
  // (holding zero torque, and watching for SYNC), the first tick follows within microseconds.
  LoopThreadHandshake handshake;
  RealtimeThreadConfig rt;
  rt.priority = config.realtime.priority;
  rt.cpus = config.realtime.cpu_affinity;
  rt.policy = policy;
  RealtimeThread thread(rt, [&](std::stop_token stop) {
    if (!handshake.wait_start()) return;
    do {
      outcome = loop.run(stop);
      handshake.run_ended();
    } while (handshake.wait_next());
  });
  // From here on the loop thread exists: whatever throws below must end it before `thread` is
  // joined on the way out, or jointd would wait for that thread for ever, its error unprinted.
  // A start that throws is the supervisor's start_failed (below); this is for
  // what throws once the loop runs.
  struct EndLoopThread {
    LoopThreadHandshake& handshake;
    ~EndLoopThread() { handshake.end(); }
  } end_loop_thread{handshake};

  const bool service_mode = config.mode == DaemonMode::service;
  std::optional<ServiceHandler> handler;
  std::optional<service::ControlServer> server;
  Supervisor supervisor(config.mode, config.faults.auto_retries);
  // The supervisor's actions (daemon/supervisor.hpp); a reset or a retry answers how it went.
  auto perform = [&](SupervisorAction action) -> std::optional<SupervisorEvent> {
    switch (action) {
      case SupervisorAction::none: break;
      case SupervisorAction::enable:
        bus->activate();
        if (service_mode) loop.resume(hold_tables(config, measure(*bus, setup)));  // torque ramps in from zero
        if (!config.telemetry.csv_path.empty())  // before the first tick
          writer.open_csv(config.telemetry.csv_path,
                          {config.telemetry.max_bytes, config.telemetry.every_n_ticks,
                           [](const std::string& problem) { spdlog::error("{}", problem); }});
        return SupervisorEvent::enabled;
      case SupervisorAction::start_loop:
        handshake.start();
        // After the start: the log must not delay the first tick. The enabling cycles' figures
        // are not written while the loop runs.
        if (backend.can) spdlog::info("CAN drive latency: {}", backend.can->latency_report(setup.feedback_budget));
        break;
      case SupervisorAction::abandon_start: handshake.end(); break;
      case SupervisorAction::stop_loop: thread.request_stop(); break;
      case SupervisorAction::hold_faulted:
        handler->set_faulted(outcome);
        spdlog::warn("{}: drives halted; waiting for fault-reset", describe(outcome, names));
        notifier.status("faulted: " + describe(outcome, names));
        break;
      case SupervisorAction::reset:
        try {
          bus->deactivate();
          bus->activate();
          loop.resume(hold_tables(config, measure(*bus, setup)));
        } catch (const hal::EnableRefused& e) {  // the drives stay disabled; a later fault-reset may try again
          spdlog::error("fault-reset refused: {}", e.what());
          handler->set_reset_failed(e.what());
          return SupervisorEvent::reset_failed;
        } catch (const std::exception& e) {
          spdlog::error("fault-reset failed: {}", e.what());
          handler->set_reset_failed(e.what());
          return SupervisorEvent::reset_failed;
        }
        spdlog::info("fault reset: drives enabled, holding the measured position");
        handler->set_running();
        return SupervisorEvent::reset_done;
      case SupervisorAction::retry:
        spdlog::warn("{}: automatic retry {} of {}: fault reset, enable, resume from the measured position",
                     describe(outcome, names), config.faults.auto_retries - supervisor.retries_left(),
                     config.faults.auto_retries);
        try {
          bus->deactivate();  // confirms the halt
          if (backend.can) spdlog::info("drives stopped: {}", backend.can->stop_report());
          bus->activate();
          // Where the joints are now: they were not held while the drives were off.
          const JointArray<hal::JointFeedback> now = measure(*bus, setup);
          const double elapsed_s = static_cast<double>(loop.last_sample()) * config.control_period_s;
          loop.resume(make_joint_tables(config, [&](std::size_t j) {
            return resume_from(config.joints[j].trajectory, elapsed_s, now[j].state.position_rad);
          }));
        } catch (const hal::EnableRefused& e) {
          spdlog::error("automatic retry refused: {}", e.what());
          return SupervisorEvent::retry_failed;
        } catch (const std::exception& e) {
          spdlog::error("automatic retry failed: {}", e.what());
          return SupervisorEvent::retry_failed;
        }
        return SupervisorEvent::retry_done;
      case SupervisorAction::resume_loop: handshake.resume(); break;
    }
    return std::nullopt;
  };
  // Feeds an event to the supervisor (exit_code: loop_faulted's), then the events its actions end with.
  auto feed = [&](SupervisorEvent event, ExitCode exit_code) {
    for (std::optional<SupervisorEvent> next = perform(supervisor.on(event, exit_code)); next;)
      next = perform(supervisor.on(*next));
  };

  try {
    for (const std::string& s : thread.report().shortfalls) spdlog::warn("real-time: {}", s);
    spdlog::info("loop thread jointd-rt: {} priority {}", thread.report().sched_policy, thread.report().priority);
    if (service_mode) {  // bound before the drives are touched: a second jointd stops here
      handler.emplace(config, loop, thread.report().sched_policy);
      server.emplace(config.service, *handler);
      spdlog::info("service mode: commands on {}", server->socket_path());
    }
    feed(SupervisorEvent::configured, kExitOk);  // enable, then the first tick
  } catch (...) {
    feed(SupervisorEvent::start_failed, kExitOk);  // the loop thread ends without running
    throw;
  }
  std::jthread server_thread;
  if (server) server_thread = std::jthread([&](std::stop_token st) { server->run(st); });

  std::optional<WatchdogSupervisor> watchdog;
  if (const auto interval = notifier.watchdog_interval())
    watchdog.emplace(notifier, heartbeat, *interval / 2,
                     [] { spdlog::error("control loop stalled: withholding the systemd watchdog"); });

  // One supervision period, or less if SIGTERM or SIGINT comes.
  auto wait_period = [&] {
    if (const auto sig = wait_for_stop_signal(kSupervisePeriod)) {
      spdlog::info("{} received: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      feed(SupervisorEvent::stop_signal, kExitOk);
    }
  };
  bool ready_sent = false;
  auto next_status = std::chrono::steady_clock::now();
  // The states that wait: running, faulted, shutting down (setting up, enabling and retrying are
  // passed within feed()). Until the loop has ended for good.
  while (supervisor.state() != SupervisorState::shutting_down || !handshake.run_done()) {
    if (supervisor.state() == SupervisorState::faulted) {
      // Halted: the drives are stopped, the loop is not ticking, on purpose: keep the watchdog fed
      // from here. A reset asked for in the same period as a stop signal is not done: a stop wins.
      wait_period();
      heartbeat.beat();
      loop.monitor();  // status shows where the joints are, not where they were at the halt
      if (handler->take_fault_reset()) feed(SupervisorEvent::fault_reset_asked, kExitOk);
      continue;
    }
    wait_period();
    if (handler) handler->pump();
    if (!ready_sent && loop.cycles() > 0) {  // READY=1 only once the loop really runs
      notifier.ready();
      ready_sent = true;
    }
    if (std::chrono::steady_clock::now() >= next_status) {
      next_status += kStatusPeriod;
      notifier.status("running: tick " + std::to_string(loop.cycles()) + ", overruns " +
                      std::to_string(loop.overruns()));
    }
    if (handshake.run_done())
      feed(outcome.fault ? SupervisorEvent::loop_faulted : SupervisorEvent::loop_completed, outcome.exit_code());
  }
  handshake.end();
  thread.join();
  if (server_thread.joinable()) {
    server_thread.request_stop();
    server->wake();
    server_thread.join();
  }
  watchdog.reset();
  bus->deactivate();  // at once; the guard above covers the paths that throw
  if (backend.can) spdlog::info("drives stopped: {}", backend.can->stop_report());
  log_sync_skew(backend);
  notifier.stopping();
  writer.finish();
  spdlog::info("control loop ended: {}; {} telemetry samples written", describe(outcome, names),
               writer.samples_written());

  const int code = outcome.exit_code();
  // The joints are stopped and the code is the run's: reporting must not change it.
  try {
    const LoopSummary summary{outcome, config.controller, thread.report().sched_policy, names, &loop.stats()};
    std::optional<BusSummary> bus_counts;
    if (backend.can) {
      const can::MatchingCounts m = backend.can->matching_counts();
      bus_counts = BusSummary{m.missed_syncs, m.late_answers, m.duplicate_tpdos, m.pdo_length_exceeded,
                              m.short_tpdos, m.rx_dropped};
    }
    print_summary(std::cout, summary, bus_counts);
    if (!options.summary_json_path.empty()) {
      std::ofstream f(options.summary_json_path);
      f << summary_to_json(summary, bus_counts).dump(2) << "\n";
      f.close();
      if (!f) spdlog::error("cannot write the summary to {}: {}", options.summary_json_path, std::strerror(errno));
    }
  } catch (const std::exception& e) {
    spdlog::error("cannot report the run's summary: {}", e.what());
  }
  return code;
}

}  // namespace jointd
