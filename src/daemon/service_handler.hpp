#pragma once
// jointd's answers to the control socket in service mode (service/command_handler.hpp,
// docs/operating.md): what the loop is doing, read from the telemetry writer's latest sample;
// moves planned here, off the RT thread, from the joints' current θ_d (so θ_d never jumps) and
// handed to the loop as a LoopPlan it takes at a tick boundary; a queue of moves when
// move_while_moving is queue; estop through the loop; fault-reset handed to the daemon's main
// thread, which owns the bus.
//
// Thread use: the command methods run on the control server's thread; pump(), set_faulted(),
// set_running() and take_fault_reset() on the daemon's main thread. One mutex orders them; none
// of them waits for the loop.

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "loop/control_loop.hpp"
#include "loop/telemetry_writer.hpp"
#include "service/command_handler.hpp"

namespace jointd {

class ServiceHandler final : public service::CommandHandler {
 public:
  ServiceHandler(const DaemonConfig& config, ControlLoop& loop, const TelemetryWriter& telemetry,
                 std::string sched_policy);

  service::CommandResult status() override;
  service::CommandResult move(const service::MoveCommand& move) override;
  service::CommandResult stop() override;
  service::CommandResult estop() override;
  service::CommandResult fault_reset() override;
  service::CommandResult stats() override;

  /// Main thread, every supervision period: starts the next queued move once the loop is done
  /// with the current one.
  void pump();
  /// Main thread: the loop halted on this fault; moves are refused until a fault reset.
  void set_faulted(const LoopOutcome& outcome);
  /// Main thread: the drives are enabled again and the loop holds the measured position.
  void set_running();
  /// Main thread: true once, after a fault-reset request was accepted.
  bool take_fault_reset();

 private:
  struct Move {
    std::uint64_t id = 0;
    std::string trajectory;  ///< named, or empty
    service::MoveCommand command;
  };
  /// The plan of a move from the joints' θ_d in `now`, or why it is refused.
  std::variant<std::unique_ptr<LoopPlan>, service::ProtocolError> plan(const Move& move,
                                                                          const TelemetrySample& now) const;
  /// A plan that holds every joint at its θ_d in `now`.
  std::unique_ptr<LoopPlan> hold_plan(const TelemetrySample& now);
  bool moving(const TelemetrySample& now) const;
  TelemetrySample latest() const;
  std::optional<service::ProtocolError> start(Move& move, const TelemetrySample& now);

  const DaemonConfig& config_;
  ControlLoop& loop_;
  const TelemetryWriter& telemetry_;
  std::string sched_policy_;
  std::vector<std::string> names_;

  std::mutex mutex_;
  std::uint64_t next_id_ = 1;
  std::uint64_t offered_id_ = 0;     // the last plan offered to the loop
  double offered_duration_s_ = 0.0;
  std::string offered_trajectory_;
  std::deque<Move> queue_;
  std::optional<LoopOutcome> faulted_;
  bool reset_requested_ = false;
};

}  // namespace jointd
