#pragma once
// Service-mode tests of the daemon's pieces: a loop on the in-process plant with the service
// handler in front of it, built as the daemon builds them (daemon/daemon.cpp). The loop runs on a
// thread of the rig's: for a number of ticks at a time (run_for, as the daemon's main thread
// drives runs, resets and resumes), or from start() until the rig is destroyed.

#include <chrono>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/joint_backend.hpp"
#include "daemon/loop_config.hpp"
#include "daemon/service_handler.hpp"
#include "support/wait.hpp"

namespace jointd::test {

struct ServiceRig {
  /// `config`: mode service, backend sim (support/daemon_config_text.hpp's service_config_text).
  explicit ServiceRig(DaemonConfig config) : c(std::move(config)), backend(make_backend(c)) {
    backend->bus().configure();
    backend->bus().activate();
    loop.emplace(backend->bus(), make_loop_joints(c), make_loop_setup(c), telemetry, events, heartbeat);
    loop->resume(hold());
    handler.emplace(c, *loop, "SCHED_OTHER");
    handler->set_supervisor(SupervisorState::running);  // as the daemon does once the loop runs
  }
  /// Every joint holding at 0 rad.
  std::vector<TrajectoryTable> hold() const {
    return make_joint_tables(c, [](std::size_t) { return hold_at(0.0); });
  }
  /// Runs the loop for `ticks` ticks, or until it halts (at most kWaitLimit), then ends the run
  /// with the stop signal (a controlled stop's first tick); how the run ended.
  LoopOutcome run_for(std::uint64_t ticks) {
    const std::uint64_t from = loop->cycles();
    const auto give_up = std::chrono::steady_clock::now() + kWaitLimit;
    std::stop_source stop;
    LoopOutcome outcome;
    std::jthread t([&] { outcome = loop->run(stop.get_token()); });
    // The snapshot shows the last run's end until this run's first tick.
    const auto ended = [&] {
      const std::uint64_t now = loop->cycles();
      return now >= from + ticks || (now > from && loop->snapshot().mode == ArmMode::halted);
    };
    while (!ended() && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop.request_stop();
    t.join();
    return outcome;
  }
  /// The loop runs from now until the rig is destroyed.
  void start() {
    thread = std::jthread([this](std::stop_token stop) { loop->run(stop); });
  }
  /// After start(): waits (at most kWaitLimit) until the loop has run `ticks` more ticks.
  void wait_ticks(std::uint64_t ticks) {
    const std::uint64_t until = loop->cycles() + ticks;
    const auto give_up = std::chrono::steady_clock::now() + kWaitLimit;
    while (loop->cycles() < until && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  nlohmann::json status() { return std::get<nlohmann::json>(handler->status()); }

  DaemonConfig c;
  std::unique_ptr<JointBackend> backend;
  SpscRing<TelemetrySample> telemetry{16384};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
  std::optional<ServiceHandler> handler;
  std::jthread thread;  ///< start()'s; destroyed first: stops and joins the loop
};

/// The protocol error of a command's result, or null when it was accepted.
inline const service::ProtocolError* refusal_of(const service::CommandResult& r) {
  return std::get_if<service::ProtocolError>(&r);
}

}  // namespace jointd::test
