#pragma once
// jointd's answers to the control socket in service mode (service/command_handler.hpp,
// docs/operating.md): what the loop is doing, read from the snapshot it publishes every tick
// (ControlLoop::snapshot(): one tick's state, whole); its statistics read consistently
// (ControlLoop::read_stats()); moves planned here, off the RT thread, from the joints' current
// θ_d (so θ_d never jumps) and handed to the loop as a LoopPlan it takes at a tick boundary; a
// queue of moves when move_while_moving is queue, each checked when queued from where it will
// start (the end of the move before it); stop and estop as requests the loop carries out at its
// next tick; fault-reset handed to the daemon's main thread, which owns the bus. With `learning`,
// each run of a named trajectory is a repetition that learns its correction for the next one
// (daemon/service_learning.hpp).
//
// Thread use: the command methods run on the control server's thread; pump(), set_faulted(),
// set_running() and take_fault_reset() on the daemon's main thread. One mutex orders them; none
// of them waits for the loop.

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/daemon_config.hpp"
#include "daemon/service_learning.hpp"
#include "loop/control_loop.hpp"
#include "service/command_handler.hpp"

namespace jointd {

class ServiceHandler final : public service::CommandHandler {
 public:
  ServiceHandler(const DaemonConfig& config, ControlLoop& loop, std::string sched_policy);

  service::CommandResult status() override;
  service::CommandResult move(const service::MoveCommand& move) override;
  service::CommandResult stop() override;
  service::CommandResult estop() override;
  service::CommandResult fault_reset() override;
  service::CommandResult stats() override;

  /// Main thread, every supervision period: starts the next queued move once the loop is done
  /// with the current one (a refusal then is logged and shown by status as `refused`).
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
    std::vector<double> end_rad;  ///< where each joint is when it ends, as planned
    double duration_s = 0.0;
  };
  /// The plan of a move from θ_d = from_rad (one per joint), or why it is refused.
  std::variant<std::unique_ptr<LoopPlan>, service::ProtocolError> plan(const Move& move,
                                                                          const std::vector<double>& from_rad) const;
  /// The fault the run is stopped on: handed over by the main thread, or seen in the snapshot.
  std::optional<LoopOutcome> fault(const LoopSnapshot& now) const;
  /// A move is offered and not yet taken, or the loop is following a move's table.
  bool moving(const LoopSnapshot& now) const;
  /// A stop is requested and not yet taken, or the loop's desired trajectory is decelerating.
  bool stopping(const LoopSnapshot& now) const;
  std::vector<double> desired_rad(const LoopSnapshot& now) const;
  /// Offers a planned move to the loop.
  std::optional<service::ProtocolError> start(Move& move, std::unique_ptr<LoopPlan> plan);

  const DaemonConfig& config_;
  ControlLoop& loop_;
  std::string sched_policy_;
  std::vector<std::string> names_;

  std::mutex mutex_;
  std::uint64_t next_id_ = 1;
  std::uint64_t offered_id_ = 0;     // the last plan offered, or stop requested, to the loop
  bool offered_stop_ = false;        // offered_id_ is a stop
  double offered_duration_s_ = 0.0;
  std::string offered_trajectory_;
  std::vector<double> offered_end_rad_;  // where the offered move ends
  std::deque<Move> queue_;
  std::optional<std::pair<std::uint64_t, std::string>> refused_;  // the last queued move refused when its turn came
  std::optional<LoopOutcome> faulted_;
  bool reset_requested_ = false;
  ServiceLearning learning_;  // learning across repetitions of named trajectories
};

}  // namespace jointd
