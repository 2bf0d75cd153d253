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

#include "daemon/flight_recording.hpp"
#include "hal/can/cia402_master.hpp"
#include "hal/sim/sim_bus.hpp"
#include "daemon/loop_config.hpp"
#include "daemon/service_handler.hpp"
#include "service/control_server.hpp"
#include "loop/control_loop.hpp"
#include "loop/loop_summary.hpp"
#include "loop/realtime.hpp"
#include "loop/sd_notify.hpp"
#include "loop/telemetry_writer.hpp"
#include "loop/watchdog_supervisor.hpp"

namespace jointd {

namespace {

constexpr std::size_t kEventRingCapacity = 1024;
constexpr auto kSupervisePeriod = std::chrono::milliseconds(100);
constexpr auto kStatusPeriod = std::chrono::seconds(1);

std::chrono::nanoseconds seconds_to_ns(double s) { return std::chrono::nanoseconds(std::llround(s * 1e9)); }

can::Cia402BusSetup cia402_setup(const DaemonConfig& c) {
  can::Cia402BusSetup s;
  const CanBusSettings& bus = c.can.buses.front();  // one bus until the master runs several (issue 13)
  s.interface = bus.interface;
  s.period = seconds_to_ns(c.control_period_s);
  if (c.can.feedback_budget_s) s.feedback_budget = seconds_to_ns(*c.can.feedback_budget_s);
  s.drive_latency = seconds_to_ns(c.can.drive_latency_s);
  s.bitrate_bit_s = bus.bitrate_bit_s;
  s.boot_timeout = seconds_to_ns(c.can.boot_timeout_s);
  s.sdo_timeout = seconds_to_ns(c.can.sdo_timeout_s);
  s.sdo_retries = static_cast<unsigned>(c.can.sdo_retries);
  s.state_timeout = seconds_to_ns(c.can.state_timeout_s);
  s.heartbeat_producer_ms = static_cast<std::uint16_t>(c.can.heartbeat_producer_ms);
  s.nmt_on_stop = c.can.nmt_on_stop;
  s.master_node = *can::NodeId::from(c.can.master_node_id);
  s.master_heartbeat = std::chrono::milliseconds(c.can.master_heartbeat_ms);
  s.drive_consumer_time_ms = static_cast<std::uint16_t>(c.can.drive_consumer_time_ms);
  s.mode_switch_timeout = seconds_to_ns(c.can.mode_switch_timeout_s);
  if (bus.sync_counter_overflow) s.sync_counter_overflow = static_cast<std::uint8_t>(*bus.sync_counter_overflow);
  for (const DaemonJoint& j : c.joints) s.drives.push_back(j.drive.setup);
  return s;
}

// The configured backend; `can` points into `bus` when it is the CiA 402 master.
struct JointBackend {
  std::unique_ptr<hal::JointBus> bus;
  can::Cia402Bus* can = nullptr;
};

JointBackend make_backend(const DaemonConfig& c) {
  if (c.backend == Backend::can) {
    const can::Cia402BusSetup bus_setup = cia402_setup(c);
    const double load = can::cyclic_bus_load(bus_setup.drives, 1.0 / c.control_period_s, bus_setup.bitrate_bit_s,
                                             bus_setup.sync_counter_overflow.value_or(0));
    if (load > 0.7)
      spdlog::warn("CAN bus load {:.1f} % at {:.0f} Hz and {:.0f} kbit/s for {} drive(s): {}", 100 * load,
                   1.0 / c.control_period_s, bus_setup.bitrate_bit_s / 1e3, c.joints.size(),
                   load > 1.0 ? "more than the bus can carry, feedback will be late on a real bus"
                              : "above 70 %, frames may be late");
    else
      spdlog::info("CAN bus load {:.1f} % at {:.0f} Hz and {:.0f} kbit/s for {} drive(s) (worst case, configured mapping)",
                   100 * load, 1.0 / c.control_period_s, bus_setup.bitrate_bit_s / 1e3, c.joints.size());
    auto bus = std::make_unique<can::Cia402Bus>(cia402_setup(c));
    can::Cia402Bus* raw = bus.get();
    return {std::move(bus), raw};
  }
  std::vector<hal::SimJointSetup> joints;
  for (const DaemonJoint& j : c.joints) joints.push_back({j.plant, j.trajectory.initial_position_rad});
  return {std::make_unique<hal::SimBus>(std::move(joints), c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps)};
}

// Logs the loop's events. Overruns can come every tick (a loaded machine, a slow bus): the first
// is logged at once, the rest as one line a second with their count. Runs on the writer thread.
class EventLogger {
 public:
  EventLogger(const FaultSettings& faults, std::vector<std::string> joint_names)
      : faults_(faults), names_(std::move(joint_names)) {}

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
        const std::string joint = e.joint < names_.size() ? names_[e.joint] : std::to_string(e.joint);
        if (exit_code(kind) == kExitOk)
          spdlog::info("tick {}: {}: {}", e.tick, to_string(kind), to_string(faults_.reaction(kind)));
        else
          spdlog::error("tick {}: fault {} on joint {}: {}", e.tick, to_string(kind), joint,
                        to_string(faults_.reaction(kind)));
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
  std::vector<TrajectoryTable> tables;
  for (std::size_t j = 0; j < config.joints.size(); ++j)
    tables.emplace_back(hold_at(now[j].state.position_rad), config.joints[j].model, config.control_period_s,
                        config.compensation);
  return tables;
}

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
  const std::size_t total_ticks = config.total_ticks();
  const char* then = config.mode == DaemonMode::service                 ? ""
                     : config.on_complete == OnComplete::hold            ? ", then holding the target until SIGTERM"
                     : config.on_complete == OnComplete::controlled_stop ? ", then a controlled stop"
                                                                         : ", then a quick stop";
  spdlog::info("{}: {} joint(s), {} controller, {:.0f} Hz, {} ticks ({:.3f} s){}", config.path, config.joints.size(),
               to_string(config.controller), 1.0 / config.control_period_s, total_ticks,
               static_cast<double>(total_ticks) * config.control_period_s, then);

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
  TelemetryWriter writer(telemetry, events, "", EventLogger{config.faults, names}, recorder ? &*recorder : nullptr,
                         log_flight_record);
  Heartbeat heartbeat;
  ControlLoop loop(*bus, std::move(joints), setup, telemetry, events, heartbeat);
  std::atomic<bool> loop_done{false};
  LoopOutcome outcome;
  // After each run the loop thread waits here: for a resume after an automatic retry, or to end.
  std::binary_semaphore next_run(0);
  std::atomic<bool> resume{false};

  // The loop thread is set up before the drives are enabled and waits at this gate: once enabled
  // (holding zero torque, and watching for SYNC), the first tick follows within microseconds.
  std::latch enabled(1);
  std::atomic<bool> enable_failed{false};
  RealtimeThreadConfig rt;
  rt.priority = config.realtime.priority;
  rt.cpus = config.realtime.cpu_affinity;
  rt.policy = policy;
  RealtimeThread thread(rt, [&](std::stop_token stop) {
    enabled.wait();
    if (enable_failed.load(std::memory_order_acquire)) {
      loop_done.store(true, std::memory_order_release);
      return;
    }
    do {
      outcome = loop.run(stop);
      loop_done.store(true, std::memory_order_release);
      next_run.acquire();
    } while (resume.load(std::memory_order_acquire));
  });
  // From here on the loop thread exists: any failure below must release it before `thread` is
  // joined on the way out — open the start-up gate (as a failed enable), or, once it runs, let it
  // end after its run — or jointd would wait for that thread for ever, its error unprinted
  // (issue 12 item 5).
  struct ReleaseLoopThreadOnFailure {
    std::latch& gate;
    std::atomic<bool>& failed;
    std::binary_semaphore& next;
    std::atomic<bool>& again;
    bool opened = false;
    bool released = false;
    void open() {
      opened = true;
      gate.count_down();
    }
    ~ReleaseLoopThreadOnFailure() {
      if (!opened) {
        failed.store(true, std::memory_order_release);
        gate.count_down();
      } else if (!released) {
        again.store(false, std::memory_order_release);
        next.release();
      }
    }
  } gate{enabled, enable_failed, next_run, resume};
  for (const std::string& s : thread.report().shortfalls) spdlog::warn("real-time: {}", s);
  spdlog::info("loop thread jointd-rt: {} priority {}", thread.report().sched_policy, thread.report().priority);
  const bool service_mode = config.mode == DaemonMode::service;
  std::optional<ServiceHandler> handler;
  std::optional<service::ControlServer> server;
  if (service_mode) {  // bound before the drives are touched: a second jointd stops here
    handler.emplace(config, loop, thread.report().sched_policy);
    server.emplace(config.service, *handler);
    spdlog::info("service mode: commands on {}", server->socket_path());
  }
  bus->activate();
  if (service_mode) loop.resume(hold_tables(config, measure(*bus, setup)));  // torque ramps in from zero
  if (!config.telemetry.csv_path.empty()) writer.open_csv(config.telemetry.csv_path);  // before the first tick
  gate.open();
  std::jthread server_thread;
  if (server) server_thread = std::jthread([&](std::stop_token st) { server->run(st); });

  std::optional<WatchdogSupervisor> watchdog;
  if (const auto interval = notifier.watchdog_interval())
    watchdog.emplace(notifier, heartbeat, *interval / 2,
                     [] { spdlog::error("control loop stalled: withholding the systemd watchdog"); });

  bool ready_sent = false;
  bool stop_signalled = false;
  std::uint32_t retries_left = config.faults.auto_retries;
  auto next_status = std::chrono::steady_clock::now();
  while (true) {
    while (!loop_done.load(std::memory_order_acquire)) {
      if (const auto sig = wait_for_stop_signal(kSupervisePeriod)) {
        spdlog::info("{} received: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
        stop_signalled = true;
        thread.request_stop();
      }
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
    }
    if (enable_failed.load(std::memory_order_acquire) || !outcome.fault || stop_signalled) break;
    if (service_mode) {
      // Halted: the drives are stopped; wait for an operator's fault-reset (or SIGTERM). The loop
      // is not ticking, on purpose: keep the watchdog fed from here.
      handler->set_faulted(outcome);
      spdlog::warn("{}: drives halted; waiting for fault-reset", describe(outcome, names));
      notifier.status("faulted: " + describe(outcome, names));
      bool reset = false;
      while (!reset && !stop_signalled) {
        if (wait_for_stop_signal(kSupervisePeriod)) stop_signalled = true;
        heartbeat.beat();
        loop.monitor();  // status shows where the joints are, not where they were at the halt
        if (handler->take_fault_reset()) {
          try {
            bus->deactivate();
            bus->activate();
            loop.resume(hold_tables(config, measure(*bus, setup)));
            reset = true;
          } catch (const std::exception& e) {
            spdlog::error("fault-reset failed: {}", e.what());
          }
        }
      }
      if (!reset) break;
      spdlog::info("fault reset: drives enabled, holding the measured position");
      handler->set_running();
    } else {
      if (exit_code(outcome.fault->kind) == kExitOk || retries_left == 0) break;
      --retries_left;
      spdlog::warn("{}: automatic retry {} of {}: fault reset, enable, resume from the measured position",
                   describe(outcome, names), config.faults.auto_retries - retries_left, config.faults.auto_retries);
      try {
        bus->deactivate();  // confirms the halt
        if (backend.can) spdlog::info("drives stopped: {}", backend.can->stop_report());
        bus->activate();
        // Where the joints are now: they were not held while the drives were off.
        const JointArray<hal::JointFeedback> now = measure(*bus, setup);
        const double elapsed_s = static_cast<double>(loop.last_sample()) * config.control_period_s;
        loop.resume(make_resume_tables(config, elapsed_s, now));
      } catch (const std::exception& e) {
        spdlog::error("automatic retry failed: {}", e.what());
        break;
      }
    }
    loop_done.store(false, std::memory_order_release);
    resume.store(true, std::memory_order_release);
    next_run.release();
  }
  resume.store(false, std::memory_order_release);
  gate.released = true;
  next_run.release();
  thread.join();
  if (server_thread.joinable()) {
    server_thread.request_stop();
    server->wake();
    server_thread.join();
  }
  watchdog.reset();
  bus->deactivate();  // at once; the guard above covers the paths that throw
  if (backend.can) spdlog::info("drives stopped: {}", backend.can->stop_report());
  notifier.stopping();
  writer.finish();
  spdlog::info("control loop ended: {}; {} telemetry samples written", describe(outcome, names),
               writer.samples_written());

  const int code = enable_failed.load() ? kExitStartupFailure : outcome.exit_code();
  // The joints are stopped and the code is the run's: reporting must not change it.
  try {
    const LoopSummary summary{outcome, config.controller, thread.report().sched_policy, names, &loop.stats()};
    print_summary(std::cout, summary);
    if (!options.summary_json_path.empty()) {
      std::ofstream f(options.summary_json_path);
      f << summary_to_json(summary).dump(2) << "\n";
      f.close();
      if (!f) spdlog::error("cannot write the summary to {}: {}", options.summary_json_path, std::strerror(errno));
    }
  } catch (const std::exception& e) {
    spdlog::error("cannot report the run's summary: {}", e.what());
  }
  return code;
}

}  // namespace jointd
