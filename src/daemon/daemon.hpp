#pragma once
// jointd's run, from a validated config to the exit code: prepare everything that allocates or
// can fail, start the RT loop, supervise it (signals, systemd notify and watchdog, telemetry),
// stop the joints safely, report. The supervisor's table (daemon/supervisor.hpp) decides what
// happens and in which state the main thread waits; Daemon::perform carries out its actions on
// the backend (daemon/joint_backend.hpp), the loop and the service handler. The main thread must
// have blocked SIGTERM and SIGINT before any thread was started (block_stop_signals), so that
// only it receives them.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "daemon/daemon_state.hpp"
#include "daemon/flight_recording.hpp"
#include "daemon/joint_backend.hpp"
#include "daemon/loop_thread_handshake.hpp"
#include "daemon/service_handler.hpp"
#include "daemon/supervisor.hpp"
#include "loop/control_loop.hpp"
#include "loop/realtime.hpp"
#include "loop/sd_notify.hpp"
#include "loop/telemetry_writer.hpp"
#include "safety/exit_code.hpp"
#include "service/control_server.hpp"

namespace jointd {

struct DaemonOptions {
  std::string summary_json_path;  ///< empty: no JSON summary file
};

/// Blocks SIGTERM and SIGINT in the calling thread (and every thread it starts later).
void block_stop_signals();

class Daemon {
 public:
  /// The reads after enabling that may miss before the start fails (measure()).
  static constexpr int kMeasureSyncs = 3;

  /// Prepares what allocates or can fail: memory locked, the backend configured (its report
  /// logged), the loop thread waiting at its start, in service mode the control socket bound.
  /// Nothing moves yet. Throws std::exception on a start-up failure.
  Daemon(const DaemonConfig& config, std::unique_ptr<JointBackend> backend);
  ~Daemon();
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  /// The whole run after construction: enables, supervises until the loop has ended for good,
  /// stops the joints, reports (summary on stdout and to options.summary_json_path); the exit
  /// code. Throws std::exception when enabling fails (nothing moved). Once the loop has run, the
  /// code is the run's: a summary that cannot be written is logged, never thrown.
  int run(const DaemonOptions& options);

  /// Carries out one of the supervisor's actions; enable, reset and retry answer with the event
  /// that says how they went (reset and retry catch their failures and log them; enable throws).
  std::optional<SupervisorEvent> perform(SupervisorAction action);
  /// Feeds an event to the supervisor (exit_code: loop_faulted's), then the events its actions
  /// answer with, until one answers none.
  void feed(SupervisorEvent event, ExitCode exit_code = kExitOk);
  /// The loop thread has ended a run: outcome() is its outcome.
  bool run_done() const { return handshake_.run_done(); }

  /// What jointd is doing (daemon/daemon_state.hpp): the service handler's state in service mode,
  /// else the supervisor's and the snapshot's. systemd's STATUS= line begins with it.
  DaemonState state();
  const Supervisor& supervisor() const noexcept { return supervisor_; }
  ControlLoop& loop() noexcept { return loop_; }
  ServiceHandler* handler() noexcept { return handler_ ? &*handler_ : nullptr; }
  const LoopOutcome& outcome() const noexcept { return outcome_; }

 private:
  struct RealtimeMemory {  // memory locked and /dev/cpu_dma_latency held before anything allocates
    explicit RealtimeMemory(const DaemonConfig& config);
    std::optional<CpuDmaLatencyRequest> dma_latency;
  };
  struct ConfiguredBus {  // configured on construction; whatever fails later, the joints are stopped
    explicit ConfiguredBus(JointBackend& backend);
    ~ConfiguredBus();
    hal::JointBus& bus;
  };
  struct EndLoopThread {  // before the thread is joined: a thread waiting at its start is let go
    LoopThreadHandshake& handshake;
    ~EndLoopThread() { handshake.end(); }
  };

  /// Where the joints are now, after enabling: fresh feedback of every joint within
  /// kMeasureSyncs reads, or throws.
  JointArray<hal::JointFeedback> measure();
  /// Service mode: every joint held where it is.
  std::vector<TrajectoryTable> hold_tables(const JointArray<hal::JointFeedback>& now) const;
  std::optional<SupervisorEvent> reset();
  std::optional<SupervisorEvent> retry();
  /// Until the loop has ended for good; the waits of the states that wait.
  void supervise();
  int finish(const DaemonOptions& options);

  const DaemonConfig& config_;
  const std::vector<std::string> names_;
  RealtimeMemory memory_;
  const SystemdNotifier notifier_;
  SpscRing<TelemetrySample> telemetry_;
  SpscRing<LoopEvent> events_;
  std::unique_ptr<JointBackend> backend_;
  ConfiguredBus configured_;
  std::optional<FlightRecorder> recorder_;
  TelemetryWriter writer_;
  Heartbeat heartbeat_;
  ControlLoop loop_;
  std::optional<std::chrono::nanoseconds> feedback_budget_;  // fixed at the first enabling
  LoopOutcome outcome_;
  LoopThreadHandshake handshake_;
  RealtimeThread thread_;
  EndLoopThread end_loop_thread_{handshake_};
  std::optional<ServiceHandler> handler_;
  std::optional<service::ControlServer> server_;
  Supervisor supervisor_;
};

/// Runs the whole daemon on the backend the config names; logs through spdlog, prints the
/// summary on stdout. Throws std::exception on start-up failures (before anything moves). The
/// telemetry file is opened only once the drives are enabled (an earlier file is kept as PATH.1,
/// loop/telemetry_writer.hpp).
int run_daemon(const DaemonConfig& config, const DaemonOptions& options);

}  // namespace jointd
