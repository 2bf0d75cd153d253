#pragma once
// jointd's answers to the control socket in service mode (service/command_handler.hpp,
// docs/operating.md): what the loop is doing, read from the snapshot it publishes every tick
// (ControlLoop::snapshot(): one tick's state, whole); its statistics read consistently
// (ControlLoop::read_stats()); moves planned here, off the RT thread, from the joints' current
// θ_d (so θ_d never jumps) and handed to the loop as LoopPlans; with move_while_moving queue, a
// queued move is planned from where the move before it ends and queued in the loop at once, which
// starts it in the tick after that move's last (no gap); stop and estop as requests the loop
// carries out at its next tick; fault-reset handed to the daemon's main thread, which owns the
// bus. With `learning`, each run of a named trajectory is a repetition that learns its correction
// for the next one (daemon/service_learning.hpp): a repetition queued behind another waits here
// until that one has been learned from, and is offered by pump().
//
// One state, one place: every command and status take the daemon's state from state(), under the
// mutex: daemon_state() (daemon/daemon_state.hpp) of the supervisor's state (handed over by the
// daemon at each transition), the loop's snapshot, and the requests accepted here that neither has
// taken yet (a fault-reset, an estop, a stop, moves). A command that changes the state records the
// request before it replies, so the reply and the next status agree.
//
// Thread use: the command methods run on the control server's thread; pump(), state(),
// set_supervisor(), set_faulted(), set_running(), set_reset_failed() and take_fault_reset() on the
// daemon's main thread. One mutex orders them; none of them waits for the loop.

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "config/daemon_config.hpp"
#include "daemon/daemon_state.hpp"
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
  service::CommandResult trajectory(const service::TrajectoryCommand& trajectory) override;

  /// The state status reports now.
  DaemonState state();
  /// Main thread: the supervisor's state, after each of its transitions.
  void set_supervisor(SupervisorState state);
  /// Main thread, every supervision period: learns from a repetition that has ended (off the
  /// mutex: commands are answered meanwhile) and offers a repetition that waited for it (a
  /// refusal then is logged and shown by status as `refused`). The only place that learns.
  void pump();
  /// Main thread: the loop halted on this fault; moves are refused until a fault reset.
  void set_faulted(const LoopOutcome& outcome);
  /// Main thread: the reset is done, the drives are enabled again, the loop (not yet running)
  /// holds the measured position. An estop that came during the reset is passed on to the loop.
  void set_running();
  /// Main thread: the reset failed (`reason`); the fault stays.
  void set_reset_failed(const std::string& reason);
  /// Main thread: true once, after a fault-reset request was accepted.
  bool take_fault_reset();

 private:
  struct Move {
    std::uint64_t id = 0;
    std::string trajectory;  ///< named, or empty
    service::MoveCommand command;
    service::TrajectoryCommand path;  ///< a trajectory command's waypoints (none: a move)
    std::vector<double> end_rad;      ///< where each joint is when it ends, as planned
    double duration_s = 0.0;
  };
  /// The plan of a move from θ_d = from_rad (one per joint), or why it is refused.
  std::variant<std::unique_ptr<LoopPlan>, service::ProtocolError> plan(const Move& move,
                                                                       const std::vector<double>& from_rad) const;
  /// Joint j's trajectories through the path's waypoints from θ_d = from_rad, checked, or why not.
  std::variant<std::vector<TrajectorySpec>, service::ProtocolError> plan_path(
      const service::TrajectoryCommand& path, const std::vector<double>& from_rad) const;
  /// A move or trajectory: refused in the states that refuse one, else planned and offered or queued.
  service::CommandResult submit(Move move);
  /// The fault the run is stopped on: handed over by the main thread, or seen in the snapshot
  /// (this run's: detected since the last reset).
  std::optional<LoopOutcome> fault(const LoopSnapshot& now) const;
  /// The daemon's state, the one every reply and status report.
  DaemonState state(const LoopSnapshot& now) const;
  /// Forgets the offered moves the loop has left behind.
  void prune(const LoopSnapshot& now);
  /// The move the loop follows now or will take next (null: none) ...
  const Move* current_offered(const LoopSnapshot& now) const;
  /// ... or else the first accepted move waiting here to be offered.
  const Move* current(const LoopSnapshot& now) const;
  std::size_t queued(const LoopSnapshot& now) const;
  std::vector<double> desired_rad(const LoopSnapshot& now) const;
  /// Offers a planned move to the loop.
  std::optional<service::ProtocolError> offer(Move& move, std::unique_ptr<LoopPlan> plan);
  /// Offers the moves waiting here (behind a repetition not yet learned from) whose turn it is.
  void offer_waiting(const LoopSnapshot& now);
  bool waits_for_learning(const std::string& trajectory) const;

  const DaemonConfig& config_;
  ControlLoop& loop_;
  std::string sched_policy_;
  std::vector<std::string> names_;

  std::mutex mutex_;
  SupervisorState supervisor_ = SupervisorState::setting_up;
  std::uint64_t next_id_ = 1;
  std::uint64_t stop_id_ = 0;         // the last stop requested of the loop
  std::deque<Move> offered_;          // offered to the loop, oldest first, not yet left behind
  std::deque<Move> waiting_;          // queued, not yet offered (behind a repetition)
  std::uint64_t run_start_tick_ = 0;  // the loop's ticks at the last reset: older faults are reset
  std::optional<std::pair<std::uint64_t, std::string>> refused_;  // the last queued move refused when its turn came
  std::optional<LoopOutcome> faulted_;
  bool reset_requested_ = false;  // asked for, not yet taken by the main thread
  bool resetting_ = false;        // a reset asked for, not yet done or failed
  bool estop_during_reset_ = false;
  std::optional<std::string> reset_failure_;  // why the last reset failed (until the next one)
  ServiceLearning learning_;                  // learning across repetitions of named trajectories
};

}  // namespace jointd
