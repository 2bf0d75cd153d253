// The service handler's state against a real loop on the in-process plant, driven step by step as
// the daemon's main thread does (daemon/daemon.cpp): the fault-reset's reply and every status after
// it agree, the old fault no longer counts after a reset, and an estop during a reset is not lost.
#include "daemon/service_handler.hpp"

#include <gtest/gtest.h>

#include "support/daemon_config_text.hpp"
#include "support/service_rig.hpp"

namespace jointd {
namespace {

DaemonConfig config() {
  return test::load_daemon_text(test::sim_config_text("service", 1,
                                                          "faults: {controlled_stop_s: 0.05}\n"
                                                          "service: {socket_path: /tmp/unused.sock}\n",
                                                          test::kShoulder),
                                "handler.yaml");
}

struct Rig : test::ServiceRig {
  Rig() : ServiceRig(config()) {}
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
  d.handler->set_faulted(halted);
  EXPECT_EQ(d.state(), "faulted");
  const auto reply = std::get<nlohmann::json>(d.handler->fault_reset());
  EXPECT_EQ(reply["state"], "resetting");
  EXPECT_EQ(d.state(), "resetting");  // the reply and the next status agree
  EXPECT_TRUE(d.refused(d.handler->fault_reset(), service::ErrorCode::not_permitted));  // one is under way
  ASSERT_TRUE(d.handler->take_fault_reset());
  d.loop->resume(d.hold());
  d.handler->set_running();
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
  d.handler->set_faulted(d.run_for(1000));
  d.handler->fault_reset();
  ASSERT_TRUE(d.handler->take_fault_reset());  // the main thread resets: deactivate, activate, ...
  EXPECT_EQ(std::get<nlohmann::json>(d.handler->estop())["state"], "faulted");
  EXPECT_EQ(d.state(), "faulted");
  d.loop->resume(d.hold());  // ... resume (which forgets an estop asked for while halted) ...
  d.handler->set_running();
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
  d.handler->set_faulted(d.run_for(1000));
  d.handler->fault_reset();
  d.handler->estop();
  EXPECT_FALSE(d.handler->take_fault_reset());
  EXPECT_EQ(d.state(), "faulted");
}

}  // namespace
}  // namespace jointd
