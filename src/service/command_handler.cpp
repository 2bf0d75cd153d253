#include "service/command_handler.hpp"

namespace jointd::service {

CommandResult dispatch(CommandHandler& handler, const Command& command) {
  try {
    struct Call {
      CommandHandler& h;
      CommandResult operator()(const StatusCommand&) const { return h.status(); }
      CommandResult operator()(const MoveCommand& m) const { return h.move(m); }
      CommandResult operator()(const StopCommand&) const { return h.stop(); }
      CommandResult operator()(const EstopCommand&) const { return h.estop(); }
      CommandResult operator()(const FaultResetCommand&) const { return h.fault_reset(); }
      CommandResult operator()(const StatsCommand&) const { return h.stats(); }
      CommandResult operator()(const TrajectoryCommand& t) const { return h.trajectory(t); }
    };
    return std::visit(Call{handler}, command);
  } catch (const std::exception& e) {
    return ProtocolError{ErrorCode::internal, std::string("the daemon failed to answer: ") + e.what()};
  } catch (...) {
    return ProtocolError{ErrorCode::internal, "the daemon failed to answer"};
  }
}

}  // namespace jointd::service
