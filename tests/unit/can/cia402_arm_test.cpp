// Several buses, one loop: Cia402Arm over two socketpair "buses" of drives, node-IDs 1..3 on
// both, joints interleaved across them (joint j on bus j % 2).
#include "hal/can/cia402_arm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <memory>
#include <optional>
#include <vector>

#include "hal/can/can_error.hpp"
#include "scripted_drive.hpp"
#include "simulated_bus.hpp"

namespace jointd::can {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace std::chrono_literals;

// Joint j on bus j % 2: the left bus has joints 0, 2, 4 (its nodes 1, 2, 3), the right 1, 3, 5.
const std::vector<std::size_t> kInterleaved{0, 1, 0, 1, 0, 1};

class ArmAgainstSimDrives : public ::testing::Test {
 protected:
  void start(const simdrive::FaultPlan& left_faults = {}, const simdrive::FaultPlan& right_faults = {},
             std::optional<int> faulty_node = std::nullopt) {
    left_.emplace(3, left_faults, faulty_node);
    right_.emplace(3, right_faults, faulty_node);
    left_->setup.name = "left";
    right_->setup.name = "right";
  }
  Cia402Arm make_arm() {
    std::vector<std::unique_ptr<Cia402Bus>> buses;
    buses.push_back(std::make_unique<Cia402Bus>(left_->setup, left_->master_socket("left-end")));
    buses.push_back(std::make_unique<Cia402Bus>(right_->setup, right_->master_socket("right-end")));
    return Cia402Arm(std::move(buses), kInterleaved);
  }
  // One tick at torque_of(j) on joint j; the status of read().
  template <typename Torque>
  hal::IoStatus tick(Cia402Arm& arm, JointArray<hal::JointFeedback>& fb, Torque torque_of) {
    const hal::IoStatus s = arm.read(hal::Clock::now() + 20ms, fb);
    JointArray<double> u(arm.joint_count());
    for (std::size_t j = 0; j < u.size(); ++j) u[j] = torque_of(j);
    arm.write(u);
    return s;
  }

  std::optional<test::SimulatedBus> left_, right_;
};

double torque_of_joint(std::size_t j) { return 0.1 * static_cast<double>(j + 1); }

TEST_F(ArmAgainstSimDrives, EnablesTracksAndHaltsSixJointsOnTwoBuses) {
  start();
  Cia402Arm arm = make_arm();
  ASSERT_EQ(arm.joint_count(), 6u);
  arm.configure();
  EXPECT_THAT(arm.setup_report(), HasSubstr("bus left: node 1"));
  EXPECT_THAT(arm.setup_report(), HasSubstr("bus right: node 1"));
  arm.activate();
  JointArray<hal::JointFeedback> fb(6);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(tick(arm, fb, torque_of_joint), hal::IoStatus::ok) << k;
  // Each joint's command came back from its own drive: the map holds both ways.
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_TRUE(fb[j].fresh) << j;
    EXPECT_NEAR(fb[j].torque_nm, torque_of_joint(j), 1e-12) << j;
    EXPECT_EQ(arm.status(j).power_state, cia402::PowerState::operation_enabled) << j;
  }
  EXPECT_EQ(arm.where(3).bus, 1u);
  EXPECT_EQ(arm.where(3).bus_name, "right");
  EXPECT_EQ(arm.where(3).node.value(), 2);
  EXPECT_EQ(arm.where(4).bus_name, "left");
  EXPECT_EQ(arm.where(4).node.value(), 3);
  EXPECT_EQ(arm.sync_skew().samples(), 5u);
  EXPECT_GT(arm.sync_skew().max(), 0ns);  // two sends apart
  EXPECT_LE(arm.sync_skew().mean(), arm.sync_skew().max());

  arm.halt(hal::DriveStop::quick_stop);  // reaches both buses at once
  arm.deactivate();
  EXPECT_THAT(arm.stop_report(), HasSubstr("bus left: "));
  EXPECT_THAT(arm.stop_report(), HasSubstr("bus right: "));
  const std::string& r = arm.stop_report();
  ASSERT_NE(r.find("quick stop confirmed"), std::string::npos);
  EXPECT_NE(r.find("quick stop confirmed"), r.rfind("quick stop confirmed")) << r;  // on each bus
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NE(left_->stopped_drive(i).power_state(), simdrive::PowerState::operation_enabled) << i;
    EXPECT_NE(right_->stopped_drive(i).power_state(), simdrive::PowerState::operation_enabled) << i;
  }
}

TEST_F(ArmAgainstSimDrives, ADriveLostOnTheSecondBusIsItsJointAndNamesItsBusAndNode) {
  simdrive::FaultPlan lost;
  lost.go_silent_at_s.push_back(0.05);
  start({}, lost, /*faulty_node=*/2);  // right bus, node 2: joint 3
  Cia402Arm arm = make_arm();
  arm.configure();
  arm.activate();
  JointArray<hal::JointFeedback> fb(6);
  hal::IoStatus s = hal::IoStatus::ok;
  for (int k = 0; k < 2000 && s == hal::IoStatus::ok; ++k) s = tick(arm, fb, [](std::size_t) { return 0.0; });
  EXPECT_EQ(s, hal::IoStatus::drive_fault);  // max_missed_syncs in a row
  EXPECT_EQ(arm.io_fault().kind, FaultKind::feedback_lost);
  EXPECT_EQ(arm.io_fault().joint, 3u);
  EXPECT_EQ(arm.where(arm.io_fault().joint).bus_name, "right");
  EXPECT_EQ(arm.where(arm.io_fault().joint).node.value(), 2);
  EXPECT_FALSE(fb[3].fresh);
  for (std::size_t j : {0u, 1u, 2u, 4u, 5u}) EXPECT_TRUE(fb[j].fresh) << j;  // the others still answer
  // The loop's reaction reaches every joint, on both buses.
  arm.halt(hal::DriveStop::disable);
  tick(arm, fb, [](std::size_t) { return 1.0; });  // a write after the halt repeats it
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(left_->stopped_drive(i).power_state(), simdrive::PowerState::switch_on_disabled) << i;
  for (std::size_t i : {0u, 2u})
    EXPECT_EQ(right_->stopped_drive(i).power_state(), simdrive::PowerState::switch_on_disabled) << i;
}

TEST_F(ArmAgainstSimDrives, ConfigureRunsOnEveryBusAtOnceAndNamesTheBusThatFailed) {
  simdrive::FaultPlan no_boot_up;
  no_boot_up.boot_ups_to_drop = simdrive::FaultPlan::kEveryBootUp;
  start(no_boot_up);  // the first bus fails: the second is configured all the same
  Cia402Arm arm = make_arm();
  try {
    arm.configure();
    FAIL() << "configure() succeeded without the left bus's boot-ups";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bus left: no boot-up from node(s) 1, 2, 3 on left-end"));
    EXPECT_THAT(e.what(), Not(HasSubstr("bus right")));
  }
  EXPECT_DOUBLE_EQ(arm.rated_torque_nm(1), 10.0);  // 0x6076 read from the right bus's node 1
  EXPECT_DOUBLE_EQ(arm.rated_torque_nm(0), 1.0);   // the left bus never got that far
}

TEST_F(ArmAgainstSimDrives, OneBusIsExactlyItsMasterNoThreadNoPrefix) {
  simdrive::FaultPlan no_boot_up;
  no_boot_up.boot_ups_to_drop = simdrive::FaultPlan::kEveryBootUp;
  left_.emplace(1, no_boot_up);
  std::vector<std::unique_ptr<Cia402Bus>> buses;
  buses.push_back(std::make_unique<Cia402Bus>(left_->setup, left_->master_socket("master-end")));
  Cia402Arm arm(std::move(buses), {0});
  try {
    arm.configure();
    FAIL() << "configure() succeeded without a boot-up";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("no boot-up from node(s) 1 on master-end within 0.5 s"));
  }
}

TEST(Cia402ArmMap, RefusesJointsThatDoNotFitTheBuses) {
  const auto buses_of = [](std::size_t left, std::size_t right) {
    std::vector<Cia402BusSetup> setups(2);
    setups[0].interface = "can0";
    setups[1].interface = "can1";
    for (std::size_t i = 0; i < left; ++i) setups[0].drives.push_back({});
    for (std::size_t i = 0; i < right; ++i) setups[1].drives.push_back({});
    return setups;
  };
  EXPECT_NO_THROW(Cia402Arm(buses_of(2, 1), {1, 0, 0}));
  try {
    const Cia402Arm arm(buses_of(2, 1), {0, 1, 1});
    FAIL() << "two joints on a bus with one drive";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bus can0 has 2 drive(s) but 1 joint(s) name it"));
  }
  EXPECT_THROW(Cia402Arm(buses_of(1, 1), {0, 2}), CanError);                  // no bus 2
  EXPECT_THROW(Cia402Arm(buses_of(1, 1), {0}), CanError);                     // a bus without joints
  EXPECT_EQ(Cia402Arm(buses_of(2, 1), {1, 0, 0}).where(0).bus_name, "can1");  // unnamed: its interface
}

// Buses of one scripted drive each (node 1 on both), to see when SYNC reaches each bus.
class ArmAgainstScriptedDrives : public ::testing::Test {
 protected:
  void SetUp() override {
    for (std::size_t b = 0; b < 2; ++b) {
      int fds[2];
      ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
      drives_[b].emplace(kNode, default_mapping(kNode));
      drives_[b]->start(fds[0]);
      Cia402BusSetup setup;
      DriveSetup d;
      d.node = kNode;
      setup.drives = {d};
      setup.interface = b == 0 ? "can0" : "can1";
      setup.state_timeout = 1s;
      setup.feedback_budget = 20ms;
      buses_.push_back(std::make_unique<Cia402Bus>(setup, CanSocket::adopt(fds[1], setup.interface)));
    }
  }
  void TearDown() override {
    for (auto& d : drives_) d.reset();
  }

  const NodeId kNode = *NodeId::from(1);
  std::array<std::optional<test::ScriptedDrive>, 2> drives_;
  std::vector<std::unique_ptr<Cia402Bus>> buses_;
};

TEST_F(ArmAgainstScriptedDrives, SendsSyncOnEveryBusBeforeWaitingForAny) {
  Cia402Arm arm(std::move(buses_), {0, 1});
  arm.activate();
  JointArray<hal::JointFeedback> fb(2);
  ASSERT_EQ(arm.read(hal::Clock::now() + 200ms, fb), hal::IoStatus::ok);
  arm.write(JointArray<double>(2));
  // The first bus answers 40 ms late: the second bus's SYNC must not wait for it.
  drives_[0]->delay_next_answer(40ms);
  const auto called = test::ScriptedDrive::Clock::now();
  EXPECT_EQ(arm.read(hal::Clock::now() + 500ms, fb), hal::IoStatus::ok);  // one wait for both
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_TRUE(fb[1].fresh);
  const std::uint64_t sync = drives_[1]->syncs();
  test::ScriptedDrive::Clock::time_point right_sync_at{}, left_answer_at{};
  for (const auto& e : drives_[1]->events())
    if (e.kind == test::ScriptedDrive::Event::sync_received && e.sync == sync) right_sync_at = e.at;
  for (const auto& e : drives_[0]->events())
    if (e.kind == test::ScriptedDrive::Event::answer_sent && e.sync == drives_[0]->syncs()) left_answer_at = e.at;
  ASSERT_NE(right_sync_at, test::ScriptedDrive::Clock::time_point{});
  ASSERT_NE(left_answer_at, test::ScriptedDrive::Clock::time_point{});
  EXPECT_LT(right_sync_at, left_answer_at);
  EXPECT_LT(right_sync_at - called, 30ms);  // at once, not after the late answer
  EXPECT_EQ(arm.sync_skew().samples(), 2u);
}

// A bus that has finished enabling keeps its SYNC running while a slower bus is still enabling:
// its drives' SYNC watchdog (0.1 s, jointd-simdrive's default) must not remove their torque before
// the loop's first tick.
TEST_F(ArmAgainstScriptedDrives, AFastBusKeepsItsSyncWhileASlowBusIsStillEnabling) {
  test::SimulatedBus fast(2, {}, std::nullopt, nullptr, /*sync_timeout_s=*/0.1);
  fast.setup.name = "fast";
  auto fast_bus = std::make_unique<Cia402Bus>(fast.setup, fast.master_socket("fast-end"));
  fast_bus->configure();
  std::vector<std::unique_ptr<Cia402Bus>> buses;
  buses.push_back(std::move(buses_[0]));  // the scripted drive, node 1: joint 0
  buses.push_back(std::move(fast_bus));   // nodes 1, 2: joints 1, 2
  Cia402Arm arm(std::move(buses), {0, 1, 1});
  // The slow drive's first answer comes 0.4 s late (within its state timeout, 1 s): the fast bus
  // is done long before it.
  drives_[0]->delay_next_answer(400ms);
  arm.activate();
  for (std::size_t j = 1; j < 3; ++j) EXPECT_EQ(arm.status(j).power_state, cia402::PowerState::operation_enabled) << j;
  JointArray<hal::JointFeedback> fb(3);
  EXPECT_EQ(arm.read(hal::Clock::now() + 50ms, fb), hal::IoStatus::ok) << arm.where(arm.io_fault().joint).bus_name;
  arm.write(JointArray<double>(3));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(fast.stopped_drive(i).power_state(), simdrive::PowerState::operation_enabled) << i;
  }
}

// The slow bus fails: the fast bus stops holding, and the failure comes back as without holding.
TEST_F(ArmAgainstScriptedDrives, AFastBusStopsHoldingWhenASlowBusFails) {
  test::SimulatedBus fast(2, {}, std::nullopt, nullptr, /*sync_timeout_s=*/0.1);
  auto fast_bus = std::make_unique<Cia402Bus>(fast.setup, fast.master_socket("fast-end"));
  fast_bus->configure();
  std::vector<std::unique_ptr<Cia402Bus>> buses;
  buses.push_back(std::move(buses_[0]));
  buses.push_back(std::move(fast_bus));
  Cia402Arm arm(std::move(buses), {0, 1, 1});
  drives_[0]->delay_next_answer(10s);  // silent for longer than its state timeout
  const auto called = hal::Clock::now();
  try {
    arm.activate();
    FAIL() << "activate() succeeded without the slow drive's statusword";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bus can0: node 1 did not reach 'operation enabled'"));
  }
  EXPECT_LT(hal::Clock::now() - called, 3s);  // its state timeout (1 s) and a margin
}

}  // namespace
}  // namespace jointd::can
