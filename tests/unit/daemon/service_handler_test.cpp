// The service handler's state against a real loop on the in-process plant, driven step by step as
// the daemon's main thread does (daemon/daemon.cpp): the fault-reset's reply and every status after
// it agree, the old fault no longer counts after a reset, and an estop during a reset is not lost.
#include "daemon/service_handler.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <thread>

#include "support/daemon_config_text.hpp"
#include "support/service_rig.hpp"

namespace jointd {
namespace {

DaemonConfig config(const std::string& service) {
  return test::load_daemon_text(test::sim_config_text("service", {.delay_ticks = 1},
                                                      "faults: {controlled_stop_s: 0.05}\n"
                                                      "service: " +
                                                          service + "\n",
                                                      test::kShoulder),
                                "handler.yaml");
}

struct Rig : test::ServiceRig {
  explicit Rig(const std::string& service = "{socket_path: /tmp/unused.sock}") : ServiceRig(config(service)) {}
  // As the daemon does when the loop halts on a fault (supervisor: running → faulted, hold_faulted).
  void faulted(const LoopOutcome& outcome) {
    handler->set_supervisor(SupervisorState::faulted);
    handler->set_faulted(outcome);
  }
  // ... and when the reset is done (reset_done: faulted → running, resume_loop).
  void reset_done() {
    loop->resume(hold());
    handler->set_running();
    handler->set_supervisor(SupervisorState::running);
  }
  std::string state() { return status()["state"].get<std::string>(); }
  static bool refused(const service::CommandResult& r, service::ErrorCode code) {
    const service::ProtocolError* e = test::refusal_of(r);
    return e && e->code == code;
  }
};

TEST(ServiceHandler, AfterAResetStatusSaysResettingUntilTheLoopRunsThenHoldingAndTheOldFaultIsGone) {
  Rig d;
  d.run_for(50);
  EXPECT_EQ(d.state(), "holding");
  d.handler->estop();
  const LoopOutcome halted = d.run_for(1000);
  ASSERT_TRUE(halted.fault);
  d.faulted(halted);
  EXPECT_EQ(d.state(), "faulted");
  const auto reply = std::get<nlohmann::json>(d.handler->fault_reset());
  EXPECT_EQ(reply["state"], "resetting");
  EXPECT_EQ(d.state(), "resetting");  // the reply and the next status agree
  EXPECT_TRUE(d.refused(d.handler->fault_reset(), service::ErrorCode::not_permitted));  // one is under way
  ASSERT_TRUE(d.handler->take_fault_reset());
  d.reset_done();
  // The snapshot still shows the halt and its fault until the loop's first tick: still resetting.
  EXPECT_EQ(d.state(), "resetting");
  EXPECT_TRUE(d.refused(d.handler->move(service::MoveCommand{"", {{0, 0.2, 0.5}}}), service::ErrorCode::busy));
  d.run_for(20);
  EXPECT_EQ(d.state(), "holding");
  EXPECT_TRUE(d.refused(d.handler->fault_reset(), service::ErrorCode::not_permitted));  // no fault left
}

TEST(ServiceHandler, AnEstopDuringAResetUnderWayHaltsTheLoopAtItsFirstTick) {
  Rig d;
  d.handler->estop();
  d.faulted(d.run_for(1000));
  d.handler->fault_reset();
  ASSERT_TRUE(d.handler->take_fault_reset());  // the main thread resets: deactivate, activate, ...
  EXPECT_EQ(std::get<nlohmann::json>(d.handler->estop())["state"], "faulted");
  EXPECT_EQ(d.state(), "faulted");
  d.reset_done();  // ... resume (which forgets an estop asked for while halted) ...
  EXPECT_EQ(d.state(), "faulted");
  const std::uint64_t first_tick = d.loop->cycles();
  const LoopOutcome o = d.run_for(1000);
  ASSERT_TRUE(o.fault);
  EXPECT_EQ(o.fault->kind, FaultKind::emergency_stop);
  EXPECT_EQ(o.fault->tick, first_tick);
}

TEST(ServiceHandler, AnEstopCallsOffAResetNotYetStarted) {
  Rig d;
  d.handler->estop();
  d.faulted(d.run_for(1000));
  d.handler->fault_reset();
  d.handler->estop();
  EXPECT_FALSE(d.handler->take_fault_reset());
  EXPECT_EQ(d.state(), "faulted");
}

// The states status shows while the loop runs on its own thread, each change once, in order, from
// `act` on until it shows `until` (or 5 s).
std::vector<std::string> states_while(Rig& d, const std::function<void()>& act, const std::string& until) {
  std::stop_source stop;
  std::jthread t([&] { d.loop->run(stop.get_token()); });
  while (d.loop->cycles() < 100) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // past the ramp-in
  act();
  std::vector<std::string> seen;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < end && (seen.empty() || seen.back() != until)) {
    const std::string s = d.state();
    if (seen.empty() || seen.back() != s) seen.push_back(s);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  stop.request_stop();
  return seen;
}

TEST(ServiceHandler, AMoveIsMovingUntilItsEndThenHolding) {
  Rig d;
  const auto seen = states_while(
      d,
      [&] {
        d.handler->move(service::MoveCommand{"", {{0, 0.2, 0.1}}});
      },
      "holding");
  EXPECT_EQ(seen, (std::vector<std::string>{"moving", "holding"}));
}

TEST(ServiceHandler, AQueuedMoveFollowsWithoutHoldingInBetween) {
  Rig d("{socket_path: /tmp/unused.sock, move_while_moving: queue}");
  bool queued = false;
  const auto seen = states_while(
      d,
      [&] {
        d.handler->move(service::MoveCommand{"", {{0, 0.2, 0.1}}});
        queued = std::get<nlohmann::json>(d.handler->move(service::MoveCommand{"", {{0, 0.0, 0.1}}}))["queued"];
      },
      "holding");
  EXPECT_TRUE(queued);
  EXPECT_EQ(seen, (std::vector<std::string>{"moving", "holding"}));
}

TEST(ServiceHandler, AStopIsStoppingUntilAtRestThenHoldingAndAnEstopFaulted) {
  Rig d;
  std::vector<std::string> seen = states_while(
      d,
      [&] {
        d.handler->move(service::MoveCommand{"", {{0, 0.5, 1.0}}});
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        d.handler->stop();
      },
      "holding");
  EXPECT_EQ(seen, (std::vector<std::string>{"stopping", "holding"}));
  Rig e;
  seen = states_while(
      e,
      [&] {
        e.handler->move(service::MoveCommand{"", {{0, 0.5, 1.0}}});
        e.handler->estop();
      },
      "faulted");
  EXPECT_EQ(seen, (std::vector<std::string>{"faulted"}));
}

}  // namespace
}  // namespace jointd
