#pragma once
// A CommandHandler standing in for the daemon: one joint pair at rest, moves that never end
// unless the test says so, the move_while_moving policy, and a record of every call.

#include <stdexcept>
#include <string>
#include <vector>

#include "config/service_config.hpp"
#include "service/command_handler.hpp"

namespace jointd::test {

class FakeCommandHandler : public service::CommandHandler {
 public:
  explicit FakeCommandHandler(MoveWhileMoving policy = MoveWhileMoving::refuse) : policy_(policy) {}

  std::vector<std::string> calls;                        ///< command names, in call order
  std::vector<service::MoveCommand> moves;               ///< every move passed in, accepted or not
  std::vector<service::TrajectoryCommand> trajectories;  ///< every trajectory passed in
  bool moving = false;
  bool faulted = false;
  bool throw_on_status = false;
  int queued = 0;
  int next_move_id = 1;
  int resetting_statuses = 0;  ///< after a fault-reset: this many status replies say resetting

  service::CommandResult status() override {
    calls.push_back("status");
    if (throw_on_status) throw std::runtime_error("snapshot unavailable");
    nlohmann::json move = nullptr;
    if (moving)
      move = {{"move_id", next_move_id - 1},
              {"progress", 42.0},
              {"elapsed_s", 0.42},
              {"duration_s", 1.0},
              {"queued", queued}};
    nlohmann::json fault = nullptr;
    if (faulted)
      fault = {{"kind", "following_error"},
               {"joint", "shoulder"},
               {"message", "following_error on joint shoulder at tick 4211: quick_stop"}};
    const bool resetting = resetting_statuses > 0 && resetting_statuses-- > 0;
    return nlohmann::json{
        {"state", resetting ? "resetting"
                  : faulted ? "faulted"
                  : moving  ? "moving"
                            : "holding"},
        {"fault", fault},
        {"move", move},
        {"joints",
         {{{"name", "shoulder"}, {"position_rad", 0.5}, {"velocity_rad_s", 0.0}, {"torque_nm", 0.48}},
          {{"name", "elbow"}, {"position_rad", -0.25}, {"velocity_rad_s", 0.0}, {"torque_nm", -0.25}}}},
        {"loop", {{"cycles", 1234}, {"overruns", 0}, {"missed_periods", 0}}},
        {"drives", nlohmann::json::parse(kDrives)}};
  }

  /// Two drives as jointd reports them (daemon/drive_report.hpp): one with a warning EMCY and a
  /// late answer.
  static constexpr const char* kDrives = R"json([
    {"joint": "shoulder", "bus": "can0", "node": 1, "power_state": "operation enabled", "statusword": 4279,
     "mode_display": 10, "error_register": 129, "last_emcy": {"code": 33040, "text": "CAN overrun (objects lost)", "age_s": 3.25},
     "counters": {"missed_answers": 0, "late_answers": 1, "duplicate_tpdos": 0, "long_tpdos": 0, "short_tpdos": 0,
                  "malformed_frames": 0, "emcys": 1, "warnings": 1, "rx_dropped": 0},
     "latency_ms": {"enabling_max": 0.412, "last": 0.301, "max": 0.533}},
    {"joint": "elbow", "bus": "can0", "node": 2, "power_state": "switch on disabled", "statusword": 592,
     "mode_display": 0, "error_register": 0, "last_emcy": null,
     "counters": {"missed_answers": 3, "late_answers": 0, "duplicate_tpdos": 2, "long_tpdos": 0, "short_tpdos": 0,
                  "malformed_frames": 0, "emcys": 0, "warnings": 0, "rx_dropped": 5},
     "latency_ms": {"enabling_max": 0.0, "last": 0.0, "max": 0.0}}])json";

  service::CommandResult move(const service::MoveCommand& m) override {
    calls.push_back("move");
    moves.push_back(m);
    if (faulted) return service::ProtocolError{service::ErrorCode::not_permitted, "faulted: send fault-reset first"};
    for (const auto& j : m.joints)
      if (j.joint >= 2) return service::ProtocolError{service::ErrorCode::rejected, "joints[0].joint: allowed: 0 to 1"};
    if (!m.trajectory.empty() && m.trajectory != "wave")
      return service::ProtocolError{service::ErrorCode::rejected,
                                    "no trajectory '" + m.trajectory + "'; allowed: wave"};
    if (moving && policy_ == MoveWhileMoving::refuse)
      return service::ProtocolError{service::ErrorCode::busy, "a move is running (move_while_moving: refuse)"};
    const bool queue = moving;
    if (queue) ++queued;
    moving = true;
    // As the daemon: a queued move's duration is known when it starts.
    return nlohmann::json{{"move_id", next_move_id++},
                          {"queued", queue},
                          {"duration_s", queue ? nlohmann::json(nullptr) : nlohmann::json(1.0)}};
  }

  service::CommandResult stop() override {
    calls.push_back("stop");
    moving = false;
    queued = 0;
    return nlohmann::json{{"state", "stopping"}};
  }
  service::CommandResult estop() override {
    calls.push_back("estop");
    moving = false;
    faulted = true;
    return nlohmann::json{{"state", "faulted"}};
  }
  service::CommandResult fault_reset() override {
    calls.push_back("fault-reset");
    if (!faulted) return service::ProtocolError{service::ErrorCode::not_permitted, "no active fault"};
    faulted = false;
    resetting_statuses = 2;  // as the daemon: the reset runs after the reply
    return nlohmann::json{{"state", "resetting"}};
  }
  service::CommandResult stats() override {
    calls.push_back("stats");
    return nlohmann::json{{"cycles", 1234}, {"overruns", 0}, {"e_max_rad", 1e-3}};
  }
  service::CommandResult trajectory(const service::TrajectoryCommand& t) override {
    calls.push_back("trajectory");
    trajectories.push_back(t);
    if (faulted) return service::ProtocolError{service::ErrorCode::not_permitted, "faulted: send fault-reset first"};
    moving = true;
    return nlohmann::json{{"move_id", next_move_id++}, {"queued", false}, {"duration_s", t.waypoints.back().t_s}};
  }

 private:
  MoveWhileMoving policy_;
};

}  // namespace jointd::test
