// The daemon's actions without processes: Daemon::perform against a fake backend (the in-process
// plant, every call recorded, enabling refused on demand), and whole runs fed event by event as
// the main thread feeds them.
#include "daemon/daemon.hpp"

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "hal/sim/sim_bus.hpp"
#include "support/daemon_config_text.hpp"
#include "support/wait.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using ::testing::ElementsAre;

// The in-process plant, with each call to the bus recorded in `calls`, activate() refused while
// `refuse` is set and the next `stale_reads` reads outside the loop late.
class RecordingBus final : public hal::JointBus {
 public:
  explicit RecordingBus(const DaemonConfig& c)
      : sim_({{c.joints[0].plant, c.joints[0].trajectory.initial_position_rad, c.joints[0].name}}, c.control_period_s,
             c.sim.delay_ticks, c.sim.plant_substeps, {0.0, 0ns}) {}
  std::size_t joint_count() const noexcept override { return 1; }
  void configure() override {
    calls.push_back("configure");
    sim_.configure();
  }
  void activate() override {
    calls.push_back("activate");
    if (refuse) throw hal::EnableRefused("joint shoulder moves at 0.2 rad/s");
    sim_.activate();
  }
  void deactivate() noexcept override {
    calls.push_back("deactivate");
    sim_.deactivate();
  }
  hal::IoStatus read(hal::Clock::time_point deadline, JointArray<hal::JointFeedback>& fb) noexcept override {
    if (!ticking) calls.push_back("read");  // the loop's reads are not recorded
    const hal::IoStatus s = sim_.read(deadline, fb);
    if (stale_reads > 0 && !ticking) {
      --stale_reads;
      fb[0].fresh = false;
    }
    return s;
  }
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override { return sim_.write(torque_nm); }
  void halt(hal::DriveStop stop) noexcept override { sim_.halt(stop); }
  hal::IoFault io_fault() const noexcept override { return sim_.io_fault(); }

  std::vector<std::string> calls;
  bool refuse = false;
  int stale_reads = 0;  ///< reads outside the loop whose feedback is late (a drive that missed a SYNC)
  std::atomic<bool> ticking{false};

 private:
  hal::SimBus sim_;
};

class FakeBackend final : public JointBackend {
 public:
  FakeBackend(RecordingBus& bus, std::chrono::nanoseconds budget) : bus_(bus), budget_(budget) {}
  hal::JointBus& bus() noexcept override { return bus_; }
  std::chrono::nanoseconds fix_feedback_budget() override {
    ++budgets_fixed;
    if (budget_ < 0ns) throw std::runtime_error("bus can0, node 1 answers SYNC in up to 0.900 ms");
    return budget_;
  }
  void log_stopped() const override { bus_.calls.push_back("stop report"); }
  int budgets_fixed = 0;

 private:
  RecordingBus& bus_;
  std::chrono::nanoseconds budget_;
};

const std::string kOneshot = test::sim_config_text(
    "oneshot", {.delay_ticks = 1}, "on_complete: quick_stop\nfaults: {auto_retries: 1}\n",
    std::string(test::kShoulder) + "    trajectory: {moves: [{target_rad: 0.1, duration_s: 0.05}]}\n");

const std::string kService = test::sim_config_text(
    "service", {.delay_ticks = 1}, "service: {socket_path: /tmp/jointd-daemon-test.sock}\n", test::kShoulder);

// Each test process its own control socket: ctest runs this file's tests in parallel.
DaemonConfig with_own_socket(DaemonConfig config) {
  config.service.socket_path = "/tmp/jointd-daemon-test-" + std::to_string(::getpid()) + ".sock";
  return config;
}

struct Rig {
  explicit Rig(const std::string& text, std::chrono::nanoseconds budget = 0ns)
      : config(with_own_socket(test::load_daemon_text(text, "daemon.yaml"))), bus(config) {
    auto b = std::make_unique<FakeBackend>(bus, budget);
    backend = b.get();
    daemon.emplace(config, std::move(b));
  }
  // Feeds what the main thread feeds once the loop thread has ended a run.
  void wait_run_end() {
    ASSERT_TRUE(test::eventually([&] { return daemon->run_done(); }));
    daemon->feed(daemon->outcome().fault ? SupervisorEvent::loop_faulted : SupervisorEvent::loop_completed,
                 daemon->outcome().exit_code());
  }
  std::string service_state() {
    return std::get<nlohmann::json>(daemon->handler()->status())["state"].get<std::string>();
  }

  DaemonConfig config;
  RecordingBus bus;
  FakeBackend* backend = nullptr;
  std::optional<Daemon> daemon;
};

TEST(Daemon, ConstructionConfiguresTheBusAndMovesNothing) {
  Rig r(kOneshot);
  EXPECT_THAT(r.bus.calls, ElementsAre("configure"));
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::setting_up);
  EXPECT_EQ(r.daemon->loop().cycles(), 0u);
}

TEST(Daemon, EnableActivatesAndFixesTheFeedbackBudgetOnce) {
  Rig r(kOneshot, 300us);
  EXPECT_EQ(r.daemon->perform(SupervisorAction::enable), SupervisorEvent::enabled);
  EXPECT_THAT(r.bus.calls, ElementsAre("configure", "activate"));
  EXPECT_EQ(r.backend->budgets_fixed, 1);
  r.daemon->perform(SupervisorAction::enable);
  EXPECT_EQ(r.backend->budgets_fixed, 1);  // fixed at the first enabling
}

TEST(Daemon, ServiceModeEnableHoldsTheMeasuredPosition) {
  Rig r(kService);
  EXPECT_EQ(r.daemon->perform(SupervisorAction::enable), SupervisorEvent::enabled);
  EXPECT_THAT(r.bus.calls, ElementsAre("configure", "activate", "read"));
}

// A drive that missed the measuring read's SYNC is asked again: the hold starts from fresh
// feedback, and no miss is left counted against the loop's first ticks.
TEST(Daemon, ServiceModeEnableMeasuresAgainUntilTheFeedbackIsFresh) {
  Rig r(kService);
  r.bus.stale_reads = 2;
  EXPECT_EQ(r.daemon->perform(SupervisorAction::enable), SupervisorEvent::enabled);
  EXPECT_THAT(r.bus.calls, ElementsAre("configure", "activate", "read", "read", "read"));
}

TEST(Daemon, ServiceModeEnableWithoutFreshFeedbackFails) {
  Rig r(kService);
  r.bus.stale_reads = Daemon::kMeasureSyncs;
  try {
    r.daemon->perform(SupervisorAction::enable);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "no fresh feedback from the enabled drives in 3 SYNCs");
  }
  r.daemon->perform(SupervisorAction::abandon_start);
}

TEST(Daemon, ABudgetThatCannotFitFailsTheStartAndTheLoopThreadEndsWithoutRunning) {
  Rig r(kOneshot, -1ns);
  EXPECT_THROW(r.daemon->feed(SupervisorEvent::configured), std::runtime_error);
  r.daemon->feed(SupervisorEvent::start_failed);  // abandon_start
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::shutting_down);
  r.daemon.reset();  // joins the loop thread: it must not wait for ever
  EXPECT_THAT(r.bus.calls, ElementsAre("configure", "activate", "deactivate"));
}

TEST(Daemon, AOneshotRunCompletesAndShutsDown) {
  Rig r(kOneshot);
  r.bus.ticking = true;
  r.daemon->feed(SupervisorEvent::configured);
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::running);
  r.wait_run_end();
  EXPECT_TRUE(r.daemon->outcome().completed());
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::shutting_down);
  EXPECT_GE(r.daemon->loop().cycles(), 50u);
}

TEST(Daemon, StopLoopEndsTheRunWithStopRequested) {
  Rig r(kService);
  r.bus.ticking = true;
  r.daemon->feed(SupervisorEvent::configured);
  ASSERT_TRUE(test::eventually([&] { return r.daemon->loop().cycles() > 10; }));
  r.daemon->feed(SupervisorEvent::stop_signal);  // stop_loop
  r.wait_run_end();
  ASSERT_TRUE(r.daemon->outcome().fault);
  EXPECT_EQ(r.daemon->outcome().fault->kind, FaultKind::stop_requested);
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::shutting_down);
}

TEST(Daemon, ResetDeactivatesActivatesAndHoldsWhereTheJointIs) {
  Rig r(kService);
  r.daemon->perform(SupervisorAction::enable);
  r.bus.calls.clear();
  EXPECT_EQ(r.daemon->perform(SupervisorAction::reset), SupervisorEvent::reset_done);
  EXPECT_THAT(r.bus.calls, ElementsAre("deactivate", "activate", "read"));
}

TEST(Daemon, ARefusedResetLeavesTheFaultAndSaysWhy) {
  Rig r(kService);
  r.daemon->perform(SupervisorAction::enable);
  // As feed() leaves it after loop_faulted: the supervisor faulted, the handler told the fault.
  r.daemon->handler()->set_supervisor(SupervisorState::faulted);
  r.daemon->handler()->set_faulted(
      LoopOutcome{DetectedFault{FaultKind::emergency_stop, 0, 0, FaultReaction::quick_stop}});
  r.bus.calls.clear();
  r.bus.refuse = true;
  EXPECT_EQ(r.daemon->perform(SupervisorAction::reset), SupervisorEvent::reset_failed);
  EXPECT_THAT(r.bus.calls, ElementsAre("deactivate", "activate"));
  const nlohmann::json s = std::get<nlohmann::json>(r.daemon->handler()->status());
  EXPECT_EQ(s["state"], "faulted");
  EXPECT_EQ(s["fault"]["reset_failed"], "joint shoulder moves at 0.2 rad/s");
}

TEST(Daemon, RetryResumesFromTheMeasuredPositionOrFails) {
  Rig r(kOneshot);
  r.daemon->perform(SupervisorAction::enable);
  r.bus.calls.clear();
  EXPECT_EQ(r.daemon->perform(SupervisorAction::retry), SupervisorEvent::retry_done);
  EXPECT_THAT(r.bus.calls, ElementsAre("deactivate", "stop report", "activate", "read"));
  r.bus.refuse = true;
  EXPECT_EQ(r.daemon->perform(SupervisorAction::retry), SupervisorEvent::retry_failed);
}

TEST(Daemon, AFaultInServiceModeIsHeldAndAResetResumesTheLoop) {
  Rig r(kService);
  r.bus.ticking = true;
  r.daemon->feed(SupervisorEvent::configured);
  ASSERT_TRUE(test::eventually([&] { return r.daemon->loop().cycles() > 10; }));
  r.daemon->handler()->estop();
  r.wait_run_end();
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::faulted);  // hold_faulted
  EXPECT_EQ(r.service_state(), "faulted");
  ASSERT_FALSE(std::holds_alternative<service::ProtocolError>(r.daemon->handler()->fault_reset()));
  ASSERT_TRUE(r.daemon->handler()->take_fault_reset());
  const std::uint64_t before = r.daemon->loop().cycles();
  r.daemon->feed(SupervisorEvent::fault_reset_asked);  // reset, then resume_loop
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::running);
  EXPECT_TRUE(test::eventually([&] { return r.daemon->loop().cycles() > before + 10; }));
  EXPECT_TRUE(test::eventually([&] { return r.service_state() == "holding"; }));
  r.daemon->feed(SupervisorEvent::stop_signal);
  r.wait_run_end();
}

TEST(Daemon, ACompletedOneshotRunIsNotRetried) {
  Rig r(kOneshot);
  r.bus.ticking = true;
  r.daemon->feed(SupervisorEvent::configured);
  r.wait_run_end();
  EXPECT_EQ(r.daemon->supervisor().state(), SupervisorState::shutting_down);
  EXPECT_EQ(r.daemon->supervisor().retries_left(), 1u);
}

}  // namespace
}  // namespace jointd
