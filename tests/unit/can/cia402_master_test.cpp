// The CiA 402 master against the simulated drive's own loop over a socketpair that carries
// struct can_frame records: the whole protocol, no CAN needed (over vcan: tests/hil).
#include "hal/can/cia402_master.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <cmath>
#include <numbers>

#include "hal/can/can_error.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/emcy.hpp"
#include "hal/simdrive/drive_bus.hpp"
#include "scripted_dictionary.hpp"
#include "scripted_drive.hpp"
#include "simulated_bus.hpp"
#include "support/alloc_counter.hpp"
#include "support/wait.hpp"

namespace jointd::can {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace std::chrono_literals;

class MasterAgainstSimDrive : public ::testing::Test {
 protected:
  // Drives with node-IDs 1..count (test::SimulatedBus), the given faults.
  void start(int count, simdrive::FaultPlan faults = {}) {
    sim_.emplace(count, faults);
    setup_ = sim_->setup;
    injector_fd_ = sim_->injector_fd;
    // The whole test's bound: a master that waits for ever (for a state it never recognises, say)
    // meets silent drives after jointd::test::kWaitLimit and ends in its own timeout error.
    guard_ = std::jthread([this](std::stop_token done) {
      std::mutex m;
      std::unique_lock lock(m);
      std::condition_variable_any().wait_for(lock, done, jointd::test::kWaitLimit, [] { return false; });
      if (done.stop_requested()) return;
      ADD_FAILURE() << "the test ran longer than " << jointd::test::kWaitLimit.count()
                    << " s: the drives were silenced";
      sim_->stop = true;
    });
  }
  Cia402Bus make_bus() { return Cia402Bus(setup_, sim_->master_socket("master-end")); }
  // A drive, once the drives' thread has ended: its state is read without a race (ThreadSanitizer).
  const simdrive::SimDrive& stopped_drive(std::size_t i) { return sim_->stopped_drive(i); }
  void inject(std::uint16_t cob_id, std::initializer_list<std::uint8_t> data) {
    ASSERT_LE(data.size(), kMaxDataBytes);
    sim_->inject(cob_id, data);
  }
  // One enabled drive (node 1) holding 1.0 N·m, the command seen in its torque actual.
  void enable_holding_one_nm(Cia402Bus& bus, JointArray<hal::JointFeedback>& fb) {
    bus.configure();
    bus.activate();
    for (int k = 0; k < 3; ++k) EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
    EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  }
  // One control tick at zero or the given torque; returns the status of read().
  hal::IoStatus tick(Cia402Bus& bus, JointArray<hal::JointFeedback>& fb, double torque_nm) {
    const hal::IoStatus s = bus.read(hal::Clock::now() + 20ms, fb);
    JointArray<double> u(bus.joint_count());
    for (double& t : u) t = torque_nm;
    bus.write(u);
    return s;
  }

  Cia402BusSetup setup_;
  int injector_fd_ = -1;
  std::optional<test::SimulatedBus> sim_;
  std::jthread guard_;  // last: stopped first
};

TEST_F(MasterAgainstSimDrive, EnablesRunsAndStopsTwoDrives) {
  start(2);
  Cia402Bus bus = make_bus();
  bus.configure();
  EXPECT_DOUBLE_EQ(bus.rated_torque_nm(0), 10.0);  // 0x6076 = 10000 mN·m
  bus.activate();
  EXPECT_EQ(bus.status(1).power_state, cia402::PowerState::operation_enabled);

  JointArray<hal::JointFeedback> fb(2);
  EXPECT_EQ(tick(bus, fb, 1.234), hal::IoStatus::ok);
  EXPECT_TRUE(fb[0].fresh);
  tick(bus, fb, 1.234);  // applied at the SYNC after the one it followed
  tick(bus, fb, 1.234);
  EXPECT_NEAR(fb[0].torque_nm, 1.23, 1e-12);  // rounded to 1 ‰ of 10 N·m
  EXPECT_GT(fb[0].state.velocity_rad_s, 0.0);

  bus.halt(hal::DriveStop::quick_stop);  // the loop's reaction, sent at once
  bus.deactivate();                      // confirms it
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
  EXPECT_NE(stopped_drive(0).power_state(), simdrive::PowerState::operation_enabled);
}

TEST_F(MasterAgainstSimDrive, WithoutAHaltDeactivateDisablesTheDrives) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("disable voltage confirmed"));
  EXPECT_EQ(stopped_drive(0).power_state(), simdrive::PowerState::switch_on_disabled);
}

TEST_F(MasterAgainstSimDrive, AHaltIsOnTheBusAtOnceAndEveryLaterWriteRepeatsIt) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) tick(bus, fb, 2.0);
  bus.halt(hal::DriveStop::disable);
  tick(bus, fb, 5.0);  // a write after the halt sends the halt again, no torque
  tick(bus, fb, 5.0);
  EXPECT_EQ(stopped_drive(0).power_state(), simdrive::PowerState::switch_on_disabled);
  EXPECT_NEAR(fb[0].torque_nm, 0.0, 1e-12);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::drive_left_operation);
}

TEST_F(MasterAgainstSimDrive, SaturatesTheCommandToTheTorqueLimit) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) tick(bus, fb, 500.0);
  EXPECT_NEAR(fb[0].torque_nm, 10.0, 1e-12);  // torque_limit_nm
  for (int k = 0; k < 3; ++k) tick(bus, fb, std::numeric_limits<double>::quiet_NaN());
  EXPECT_NEAR(fb[0].torque_nm, 0.0, 1e-12);  // a non-finite command is zero torque
}

TEST_F(MasterAgainstSimDrive, TheCommissioningRunsLookEnablesNothingAndMeasuresTheLatency) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.observe_disabled(std::chrono::milliseconds(100));
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::switch_on_disabled);
  EXPECT_GT(bus.status(0).enabling_latency_max.count(), 0);  // TPDOs came: the drive was operational
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
  bus.deactivate();
  EXPECT_EQ(stopped_drive(0).power_state(), simdrive::PowerState::switch_on_disabled);  // as the drive sees it
}

TEST_F(MasterAgainstSimDrive, PublishesEachDrivesStateModeAndLatency) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 5; ++k) tick(bus, fb, 0.0);
  std::array<hal::DriveState, 1> published{};
  bus.drive_states(published);
  EXPECT_EQ(published[0].node, 1);
  EXPECT_EQ(cia402::decode_power_state(published[0].statusword), cia402::PowerState::operation_enabled);
  EXPECT_EQ(published[0].mode_display, 10);    // CST, from TPDO2 of the default mapping
  EXPECT_EQ(published[0].last_emcy_at_ns, 0);  // none
  EXPECT_GT(published[0].latency_max_ns, 0);
  EXPECT_GT(published[0].enabling_latency_max_ns, 0);
  EXPECT_EQ(published[0].missed_answers, bus.status(0).missed_syncs);
}

TEST_F(MasterAgainstSimDrive, ADriveFaultDuringTheLoopIsReported) {
  simdrive::FaultPlan faults;
  faults.drive_faults.push_back({0.05, 0x2310});
  start(1, faults);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  hal::IoStatus worst = hal::IoStatus::ok;
  for (int k = 0; k < 200; ++k) worst = std::max(worst, tick(bus, fb, 0.5));
  EXPECT_EQ(worst, hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::fault);
  EXPECT_EQ(bus.status(0).last_emcy_code, 0x2310);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::drive_fault);
}

TEST_F(MasterAgainstSimDrive, ASilentDriveIsLostFeedbackNotABlockedTick) {
  simdrive::FaultPlan faults;
  faults.go_silent_at_s.push_back(0.02);
  start(1, faults);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 30; ++k) tick(bus, fb, 0.0);
  const auto before = hal::Clock::now();
  EXPECT_EQ(bus.read(hal::Clock::now() + 5ms, fb), hal::IoStatus::drive_fault);  // missed 3 in a row by now
  EXPECT_LT(hal::Clock::now() - before, 100ms);                                  // the budget bounds the wait
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_GE(bus.status(0).consecutive_missed, 3u);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::feedback_lost);
}

TEST_F(MasterAgainstSimDrive, HeartbeatsThatStopComingAreLostAfterThreeTimesTheProducerTime) {
  simdrive::FaultPlan faults;
  faults.go_silent_at_s.push_back(0.1);
  start(1, faults);
  setup_.heartbeat_producer_ms = 20;  // the master sets 0x1017; the consumer time is 60 ms
  setup_.max_missed_syncs = 1000;     // the silence is not to be seen as lost feedback first
  setup_.max_missed_in_window = 999;
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  const auto start = hal::Clock::now();
  hal::IoStatus s = hal::IoStatus::ok;
  while (s != hal::IoStatus::drive_fault && hal::Clock::now() - start < 2s) {
    s = bus.read(hal::Clock::now() + 2ms, fb);
    bus.write(JointArray<double>(1));
  }
  EXPECT_EQ(s, hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::heartbeat_lost);
  EXPECT_TRUE(bus.status(0).heartbeat);  // they did come, before the drive fell silent
  EXPECT_GE(hal::Clock::now() - bus.status(0).heartbeat_at, kHeartbeatConsumerFactor * 20ms);
}

TEST_F(MasterAgainstSimDrive, NoBootUpIsAClearStartUpError) {
  simdrive::FaultPlan faults;
  faults.boot_ups_to_drop = simdrive::FaultPlan::kEveryBootUp;
  start(1, faults);
  Cia402Bus bus = make_bus();
  try {
    bus.configure();
    FAIL() << "configure() succeeded without a boot-up";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no boot-up from node(s) 1 on master-end within 0.5 s"));
  }
}

TEST_F(MasterAgainstSimDrive, AnSdoAbortNamesTheObjectAndTheCode) {
  simdrive::FaultPlan faults;
  faults.sdo_aborts.push_back({{0x6060, 0}, SdoAbortCode::invalid_value});
  start(1, faults);
  Cia402Bus bus = make_bus();
  try {
    bus.configure();
    FAIL() << "configure() succeeded despite the abort";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 1: object 0x6060:00: SDO write of 10 aborted by the drive"));
    EXPECT_THAT(e.what(), HasSubstr("(0x06090030)"));
  }
}

// Bad input from the bus: each kind is counted and ignored, and the command stays what the loop
// asked for (the drive's torque actual follows the RPDO1 one SYNC later).

TEST_F(MasterAgainstSimDrive, FramesWithTheWrongDlcOnOurCobIdsAreCountedAndIgnored) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  const double position = fb[0].state.position_rad;
  inject(0x181, {0x08, 0x00, 0xFF, 0xFF, 0xFF, 0x7F, 0x10});  // TPDO1 of 7 bytes: "fault", far away
  inject(0x281, {0xFF, 0xFF, 0xFF, 0x7F});                    // TPDO2 of 4 bytes
  inject(0x081, {0x10, 0x23, 0x11});                          // EMCY of 3 bytes
  inject(0x701, {0x04, 0x00});                                // heartbeat of 2 bytes: "stopped"
  inject(0x581, {0x43, 0x41, 0x60, 0x00});                    // SDO response of 4 bytes
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).malformed_frames, 3u);
  EXPECT_EQ(bus.status(0).short_tpdos, 2u);  // too short for the mapping: dropped
  EXPECT_EQ(bus.status(0).emcy_count, 0u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  EXPECT_NEAR(fb[0].state.position_rad, position, 0.01);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  bus.deactivate();
  // The duplicates are not this test's: a drive thread starved by a loaded host that answers a
  // SYNC after the next one went out adds some (the matching's limit, docs/design.md).
  EXPECT_THAT(bus.stop_report(), HasSubstr("bad input ignored: node 1: 3 malformed, 0 unexpected frame(s), 0 extra, "));
  EXPECT_THAT(bus.stop_report(), HasSubstr(" duplicate, 2 short TPDO(s) (dropped)"));
  EXPECT_EQ(bus.status(0).unexpected_frames, 0u);
}

TEST_F(MasterAgainstSimDrive, FramesForNodesWeDoNotDriveAreCountedAndIgnored) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  inject(0x185, {0x08, 0x00, 0, 0, 0, 0, 0, 0});           // node 5's TPDO1: in fault
  inject(0x085, {0x10, 0x23, 0x11, 0, 0, 0, 0, 0});        // node 5's EMCY
  inject(0x585, {0x80, 0x60, 0x60, 0, 0, 0, 0x09, 0x06});  // node 5's SDO abort
  inject(0x000, {0x02, 0x00});                             // another master: NMT stop all
  inject(0x080, {});                                       // another master's SYNC
  inject(0x123, {0xDE, 0xAD});                             // no CANopen object at all
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_EQ(bus.foreign_frames(), 6u);
  EXPECT_EQ(bus.status(0).malformed_frames + bus.status(0).unexpected_frames, 0u);  // all for others
  EXPECT_EQ(bus.status(0).last_emcy_code, 0u);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("6 frame(s) for no drive of ours"));
}

TEST_F(MasterAgainstSimDrive, SdoResponsesNobodyAskedForAreCountedAndIgnored) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  inject(0x581, {0x4B, 0x41, 0x60, 0x00, 0x08, 0x00, 0, 0});  // a read response of 0x6041: "fault"
  inject(0x581, {0x80, 0x40, 0x60, 0x00, 0, 0, 0, 0x08});     // an abort of a request never made
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).unexpected_frames, 2u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
}

// A TPDO received between ticks, after the drive answered the last SYNC, is a second answer to
// that SYNC (CAN cannot tell who sent it): counted as a duplicate and dropped, never applied.
TEST_F(MasterAgainstSimDrive, AnImpostorTpdoBetweenTicksIsADuplicateAndDropped) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  const double position = fb[0].state.position_rad;
  // Well-formed, on node 1's COB-IDs, after node 1 already answered the last SYNC: an impostor.
  // Received before the next SYNC, for a SYNC that had its answer: a second answer, dropped.
  inject(0x181, {0x08, 0x00, 0xFF, 0xFF, 0xFF, 0x3F, 0x10, 0x27});  // fault, 2^30 increments, 10 N·m
  inject(0x281, {0xFF, 0xFF, 0xFF, 0x3F, 0x0A});
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  // At least the impostor's two: a drive thread starved by a loaded host that answers a SYNC after
  // the next one went out adds its own (the matching's limit, docs/design.md).
  EXPECT_GE(bus.status(0).duplicate_tpdos, 2u);
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  EXPECT_NEAR(fb[0].state.position_rad, position, 0.01);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
}

// The SyncKeeper's SYNCs are answered like any (the drive cannot tell them from the loop's): their
// answers are the latest news, never extra, duplicate or the next SYNC's answer.
TEST_F(MasterAgainstSimDrive, AnswersToTheKeepersSyncsBeforeTheFirstTickAreNoExtraTpdos) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  std::this_thread::sleep_for(30ms);  // the daemon's start-up between activate() and the first tick
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).extra_tpdos, 0u);
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u);
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
}

TEST_F(MasterAgainstSimDrive, AnswersToTheKeepersSyncsBetweenTheHaltAndTheStopAreNoDuplicates) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  bus.halt(hal::DriveStop::quick_stop);
  std::this_thread::sleep_for(30ms);  // the loop's end and the daemon's until deactivate(): SYNC kept
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
  EXPECT_GT(bus.largest_kept_sync_gap(), 0ns);
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u) << "missed " << bus.status(0).missed_syncs << ", late "
                                               << bus.status(0).late_answers << ", extra " << bus.status(0).extra_tpdos;
  EXPECT_EQ(bus.status(0).extra_tpdos, 0u);
}

TEST_F(MasterAgainstSimDrive, AnswersToTheKeepersSyncsInTheStopsSdoPhaseAreNoDuplicates) {
  start(1);
  setup_.sdo_timeout = 30ms;
  setup_.sdo_retries = 0;
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  sim_->silence_object(0, cia301::kCommunicationCyclePeriod);  // 30 ms of SDO phase, SYNC kept
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("not cleared"));
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u);
}

TEST_F(MasterAgainstSimDrive, ABacklogOfBadFramesIsTakenInOverSeveralTicksNotInOne) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  // Nearly all the socketpair holds (278 records), all TPDO1s of 7 bytes, queued before a tick
  // whose deadline has passed: it takes in a bounded part and reports late feedback, where
  // reading until the queue is empty would have held the tick for all of them.
  constexpr std::uint64_t kBacklog = 260;
  for (std::uint64_t i = 0; i < kBacklog; ++i) inject(0x181, {0x27, 0x06, 0xFF, 0xFF, 0xFF, 0x7F, 0x10});
  EXPECT_EQ(bus.read(hal::Clock::now(), fb), hal::IoStatus::ok);  // one miss: forgiven
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_GT(bus.status(0).short_tpdos, 0u);
  EXPECT_LT(bus.status(0).short_tpdos, kBacklog);
  // The next ticks take in the rest; then the drive's answers are on time again, and the command
  // never changed.
  for (int k = 0; k < 10 && !fb[0].fresh; ++k) EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_EQ(bus.status(0).short_tpdos, kBacklog);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
}

TEST_F(MasterAgainstSimDrive, AFloodOfBadFramesNeverChangesTheCommand) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  // Wrong DLCs on our COB-IDs and frames for other nodes, as fast as the socket takes them, from
  // before the first of the ticks below until after the last (measured: the master keeps up, 50
  // ticks in 17-93 ms). The drive's answers compete for the same queue: a tick may be late.
  std::atomic<bool> flooding{true};
  std::atomic<std::uint64_t> sent{0};
  std::jthread flood([&] {
    const std::uint16_t ids[] = {0x181, 0x281, 0x081, 0x701, 0x581, 0x185, 0x7FF, 0x000};
    for (std::uint64_t i = 0; flooding; ++i) {
      can_frame cf{};
      cf.can_id = ids[i % std::size(ids)];
      cf.len = static_cast<std::uint8_t>(i % 4 + 1);  // 1..4 bytes: no TPDO, EMCY or SDO has these
      if (cf.can_id == 0x701) cf.len = 2;             // nor a heartbeat this
      if (::send(injector_fd_, &cf, sizeof cf, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof cf)) ++sent;
    }
  });
  ASSERT_TRUE(jointd::test::eventually([&] { return sent >= 100; }));
  for (int k = 0; k < 50; ++k) {
    const hal::IoStatus s = tick(bus, fb, 1.0);
    EXPECT_TRUE(s == hal::IoStatus::ok || bus.io_fault().kind == FaultKind::feedback_lost)
        << hal::to_string(s) << ": " << to_string(bus.io_fault().kind) << ", "
        << cia402::to_string(bus.status(0).power_state) << " sw " << bus.status(0).statusword;
    if (fb[0].fresh) {
      EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12) << "tick " << k;
    }
  }
  flooding = false;
  flood.join();
  // What is still queued is taken in; then the ticks are on time again, the command unchanged,
  // even when the flood filled the queue so that the drive lost an answer: a lost answer costs its
  // own cycle and nothing after it.
  for (int k = 0; k < 10 && !fb[0].fresh; ++k) tick(bus, fb, 1.0);
  tick(bus, fb, 1.0);
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  EXPECT_GT(bus.status(0).malformed_frames, 0u);
  EXPECT_EQ(bus.status(0).unexpected_frames, 0u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
}

// --- against a scripted drive: any mapping, late answers, warnings, bit 12, the error history ----

constexpr double kRadPerIncrement = 2.0 * std::numbers::pi / 1048576.0;

PdoLayout layout(std::uint16_t cob_id, std::uint8_t transmission_type, std::initializer_list<MappedObject> objects) {
  PdoLayout l;
  l.cob_id = cob_id;
  l.transmission_type = transmission_type;
  for (const MappedObject& o : objects) EXPECT_TRUE(l.add(o));
  return l;
}

// Other COB-IDs than the default's, the controlword and the target torque in separate RPDOs, the
// torque actual in an event-driven TPDO.
PdoMapping custom_mapping() {
  using namespace pdo_object;
  PdoMapping m;
  m.rpdos[0] = layout(0x221, 1, {kControlword});
  m.rpdos[1] = layout(0x321, 1, {kTargetTorque});
  m.rpdo_count = 2;
  m.tpdos[0] = layout(0x1A1, 1, {kStatusword, kPositionActual});
  m.tpdos[1] = layout(0x2A1, 1, {kVelocityActual});
  m.tpdos[2] = layout(0x3A1, kTransmissionEventProfile, {kTorqueActual});
  m.tpdo_count = 3;
  return m;
}

// Statusword, position and torque actual in TPDO1; no velocity actual anywhere.
PdoMapping mapping_without_velocity() {
  using namespace pdo_object;
  PdoMapping m = default_mapping(*NodeId::from(1));
  m.tpdos[0] = layout(0x181, 1, {kStatusword, kPositionActual, kTorqueActual});
  m.tpdo_count = 1;
  return m;
}

class MasterAgainstScriptedDrive : public ::testing::Test {
 protected:
  void start(PdoMapping mapping, bool follows_command_bit = true) {
    EXPECT_EQ(check_mapping(mapping), std::nullopt);
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    drive_.emplace(kNode, mapping);
    configure_drive(*drive_);
    drive_->start(fds[0]);
    master_fd_ = fds[1];
    DriveSetup d;
    d.node = kNode;
    d.mapping = mapping;
    d.follows_command_bit = follows_command_bit;
    d.torque_limit_nm = 10.0;
    setup_.drives = {d};
    setup_.interface = "pair";
    setup_.state_timeout = 300ms;
    setup_.feedback_budget = 20ms;
  }
  virtual void configure_drive(test::ScriptedDrive&) {}
  // No configure(): the start-up's SDO set-up is not what these tests are about (rated torque
  // 1 N·m: 1 ‰ = 1 mN·m).
  Cia402Bus make_bus() { return Cia402Bus(setup_, CanSocket::adopt(master_fd_, "master-end")); }
  void TearDown() override { drive_.reset(); }
  hal::IoStatus tick(Cia402Bus& bus, JointArray<hal::JointFeedback>& fb, double torque_nm,
                     std::chrono::nanoseconds wait = 200ms) {  // generous: the machine is shared
    const hal::IoStatus s = bus.read(hal::Clock::now() + wait, fb);
    JointArray<double> u(bus.joint_count());
    for (double& t : u) t = torque_nm;
    bus.write(u);
    return s;
  }
  // The SYNC an answer was for, from its position (the drive's default ramp: 1000 increments per SYNC).
  static std::uint64_t sample_of(const hal::JointFeedback& f) {
    return static_cast<std::uint64_t>(std::llround(f.state.position_rad / kRadPerIncrement / 1000.0));
  }

  const NodeId kNode = *NodeId::from(1);
  Cia402BusSetup setup_;
  std::optional<test::ScriptedDrive> drive_;
  int master_fd_ = -1;
};

TEST_F(MasterAgainstScriptedDrive, RunsTheTickOnANonDefaultMappingWithoutAllocating) {
  start(custom_mapping());
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(tick(bus, fb, 0.5), hal::IoStatus::ok);
  EXPECT_EQ(drive_->controlword(), cia402::controlword::kEnableOperation);  // from RPDO1 0x221
  EXPECT_EQ(drive_->target_torque_permille(), 500);                         // from RPDO2 0x321
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_EQ(sample_of(fb[0]), drive_->syncs());                             // TPDO 0x1A1 answered this SYNC
  EXPECT_NEAR(fb[0].state.velocity_rad_s, 1000 * kRadPerIncrement, 1e-12);  // TPDO 0x2A1
  EXPECT_NEAR(fb[0].torque_nm, 0.5, 1e-12);  // the event-driven TPDO 0x3A1, sent when it changed

  // Event-driven TPDOs count for nothing: the torque no longer changes, and every tick is fresh.
  bus.read(hal::Clock::now() + 200ms, fb);  // answered: the drive has taken the last tick's RPDOs
  const std::uint64_t rpdos = drive_->rpdos_received();
  JointArray<double> u(1);
  u[0] = 0.5;
  int fresh = 0;
  jointd::test::start_counting_allocations();
  for (int k = 0; k < 100; ++k) {
    bus.read(hal::Clock::now() + 200ms, fb);
    fresh += fb[0].fresh ? 1 : 0;
    bus.write(u);
  }
  const jointd::test::AllocationCounts counts = jointd::test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(fresh, 100);
  bus.read(hal::Clock::now() + 200ms, fb);            // the drive has taken the last RPDOs by its answer
  EXPECT_EQ(drive_->rpdos_received() - rpdos, 200u);  // two RPDOs a tick
  EXPECT_EQ(bus.status(0).extra_tpdos, 0u);
  EXPECT_EQ(bus.status(0).late_answers, 0u);
}

TEST_F(MasterAgainstScriptedDrive, EstimatesTheVelocityFromThePositionWhenItIsNotMapped) {
  start(mapping_without_velocity());
  // θ = 10 n² increments at SYNC n: the backward difference is 10 (2n − 1) increments a period.
  drive_->set_position_of([](std::uint64_t n) { return static_cast<std::int32_t>(10 * n * n); });
  setup_.period = 2ms;
  setup_.enable_guard.max_velocity_rad_s = 0.0;  // the joint moves while disabled too: no guard here
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  const auto expected = [&](std::uint64_t n) {
    return 10.0 * (2.0 * static_cast<double>(n) - 1.0) * kRadPerIncrement / 2e-3;
  };
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    EXPECT_NEAR(fb[0].state.velocity_rad_s, expected(drive_->syncs()), 1e-9);
  }
  const double before = fb[0].state.velocity_rad_s;
  // The next answer comes one SYNC late: that tick and the next (whose pair is two periods apart)
  // hold the estimate; the one after has a consecutive on-time pair again.
  drive_->delay_next_answer(10ms);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::ok);  // a miss, forgiven
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_EQ(fb[0].state.velocity_rad_s, before);
  std::this_thread::sleep_for(30ms);  // the late answer comes before the next SYNC
  EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  EXPECT_EQ(fb[0].state.velocity_rad_s, before);
  EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  EXPECT_NEAR(fb[0].state.velocity_rad_s, expected(drive_->syncs()), 1e-9);
  // Quantisation: one increment a period.
  drive_->set_position_of([](std::uint64_t n) { return static_cast<std::int32_t>(n); });
  tick(bus, fb, 0.0);
  tick(bus, fb, 0.0);
  EXPECT_NEAR(fb[0].state.velocity_rad_s, kRadPerIncrement / 2e-3, 1e-9);
}

TEST_F(MasterAgainstScriptedDrive, SendsSyncBeforeALateAnswerToTheLastOneIsTaken) {
  start(default_mapping(*NodeId::from(1)));
  setup_.feedback_budget = 200ms;  // the old master waited up to this, before SYNC, for the late answer
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  drive_->delay_next_answer(40ms);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::ok);  // a miss, forgiven
  const std::uint64_t late_sync = drive_->syncs();
  const auto called = test::ScriptedDrive::Clock::now();
  EXPECT_EQ(tick(bus, fb, 0.0, 500ms), hal::IoStatus::ok);
  // The late answer went on the wire after the next SYNC: by the rule it is that SYNC's answer
  // (a TPDO carries no SYNC counter); the drive's own answer to it is then a second one, dropped.
  EXPECT_EQ(sample_of(fb[0]), late_sync);
  std::this_thread::sleep_for(5ms);  // the drive's own answer is in before the next SYNC
  tick(bus, fb, 0.0);
  EXPECT_EQ(sample_of(fb[0]), drive_->syncs());  // and the next cycle is its own again
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 2u);  // TPDO1 and TPDO2 of that SYNC
  test::ScriptedDrive::Clock::time_point next_sync_at{}, late_answer_at{};
  for (const auto& e : drive_->events()) {
    if (e.kind == test::ScriptedDrive::Event::sync_received && e.sync == late_sync + 1) next_sync_at = e.at;
    if (e.kind == test::ScriptedDrive::Event::answer_sent && e.sync == late_sync) late_answer_at = e.at;
  }
  ASSERT_NE(next_sync_at, test::ScriptedDrive::Clock::time_point{});
  ASSERT_NE(late_answer_at, test::ScriptedDrive::Clock::time_point{});
  EXPECT_LT(next_sync_at, late_answer_at);
  EXPECT_LT(next_sync_at - called, 30ms);  // at once, not after the late answer (~37 ms later)
}

TEST_F(MasterAgainstScriptedDrive, OneSkippedSyncIsForgivenHeldAndCounted) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  const std::uint64_t held = sample_of(fb[0]);
  drive_->skip_answers(1);
  EXPECT_EQ(tick(bus, fb, 0.0, 5ms), hal::IoStatus::ok);  // forgiven: no fault, not fresh
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_EQ(sample_of(fb[0]), held);  // the last sample, held
  EXPECT_EQ(bus.status(0).missed_syncs, 1u);
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    EXPECT_TRUE(fb[0].fresh) << k;                      // the next cycle is fresh again, and every later one
    EXPECT_EQ(sample_of(fb[0]), drive_->syncs()) << k;  // with its own SYNC's sample
  }
  EXPECT_EQ(bus.status(0).missed_syncs, 1u);
  EXPECT_EQ(bus.status(0).consecutive_missed, 0u);
  EXPECT_EQ(bus.status(0).late_answers + bus.status(0).duplicate_tpdos + bus.status(0).extra_tpdos, 0u);
}

TEST_F(MasterAgainstScriptedDrive, ADuplicateTpdoIsCountedAndNeverShiftsALaterCycle) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  drive_->duplicate_answers(1);
  EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  std::this_thread::sleep_for(5ms);  // the copies are in before the next SYNC
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    EXPECT_TRUE(fb[0].fresh) << k;
    EXPECT_EQ(sample_of(fb[0]), drive_->syncs()) << k;  // each SYNC's answer is still its own
  }
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 2u);  // TPDO1 and TPDO2, once each
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
}

TEST_F(MasterAgainstScriptedDrive, ALateAnswerIsCountedAndNotTakenAsTheNextCyclesAnswer) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  // After its tick's deadline, before the next SYNC: the master reads it only after that SYNC
  // was sent, but its receive timestamp is older.
  drive_->delay_next_answer(10ms);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::ok);
  EXPECT_FALSE(fb[0].fresh);
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_EQ(sample_of(fb[0]), drive_->syncs());  // this SYNC's own answer, not the late one
  EXPECT_EQ(bus.status(0).late_answers, 2u);     // TPDO1 and TPDO2 of the late SYNC
  EXPECT_EQ(bus.status(0).missed_syncs, 1u);
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u);
}

// A drive starved while the master stops it (a loaded host) takes in the SYNCs queued meanwhile at
// once and answers each: in the stopping cycles (whose debts are given up at every SYNC) several
// answers come in one cycle. The older ones are stragglers, dropped; no duplicate, which counts
// in the loop's ticks alone.
TEST_F(MasterAgainstScriptedDrive, StragglersInTheStoppingCyclesAreNoDuplicates) {
  start(default_mapping(*NodeId::from(1)));
  setup_.feedback_budget = 5ms;
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  bus.halt(hal::DriveStop::disable);
  drive_->pause(true);
  std::jthread starved([this] {
    std::this_thread::sleep_for(30ms);
    drive_->pause(false);
  });
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("disable voltage confirmed"));
  EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u) << bus.stop_report();
}

TEST_F(MasterAgainstScriptedDrive, MeasuresTheDriveLatencyWhileEnablingAndWarnsWhenItDoesNotFit) {
  start(default_mapping(*NodeId::from(1)));
  drive_->delay_next_answer(3ms);  // the first enabling cycle's answer: the largest
  setup_.period = 20ms;            // longer than that: the budget is what does not fit
  Cia402Bus bus = make_bus();
  bus.activate();
  const std::chrono::nanoseconds l = bus.status(0).enabling_latency_max;
  EXPECT_GE(l, 3ms);  // SYNC sent → its last TPDO received
  EXPECT_LT(l, 200ms);
  EXPECT_THAT(bus.latency_report(20ms), HasSubstr("SYNC -> last TPDO while enabling, at most: node 1 "));
  EXPECT_THAT(bus.latency_report(20ms), Not(HasSubstr("will be missed")));
  EXPECT_THAT(bus.latency_report(1ms), HasSubstr("more than the feedback budget 1.000 ms: its answers will be missed; "
                                                 "raise can.feedback_budget_s above it"));
}

TEST_F(MasterAgainstScriptedDrive, ConsecutiveMissesUpToTheBoundAreLostFeedback) {
  start(default_mapping(*NodeId::from(1)));
  setup_.max_missed_syncs = 3;
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  drive_->skip_answers(3);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::ok);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::ok);
  EXPECT_EQ(tick(bus, fb, 0.0, 3ms), hal::IoStatus::drive_fault);  // the third in a row: the loop stops at once
  EXPECT_EQ(bus.io_fault().kind, FaultKind::feedback_lost);
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_EQ(bus.status(0).consecutive_missed, 3u);
}

TEST_F(MasterAgainstScriptedDrive, MoreMissesThanTheWindowAllowsAreLostFeedback) {
  start(default_mapping(*NodeId::from(1)));
  setup_.max_missed_in_window = 2;
  setup_.missed_window_syncs = 100;
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int miss = 1; miss <= 3; ++miss) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    drive_->skip_answers(1);
    const hal::IoStatus s = tick(bus, fb, 0.0, 3ms);
    EXPECT_EQ(s, miss <= 2 ? hal::IoStatus::ok : hal::IoStatus::drive_fault) << miss;  // 3 > 2 in 100
    EXPECT_EQ(bus.status(0).missed_in_window, static_cast<std::uint32_t>(miss));
  }
  EXPECT_EQ(bus.io_fault().kind, FaultKind::feedback_lost);
  EXPECT_EQ(bus.status(0).consecutive_missed, 1u);
}

TEST_F(MasterAgainstScriptedDrive, TpdosPaddedToDlc8AreUsedAndCounted) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_tpdo_dlc(8);
  Cia402Bus bus = make_bus();
  bus.activate();  // enables on padded frames
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
    EXPECT_TRUE(fb[0].fresh);
    EXPECT_EQ(sample_of(fb[0]), drive_->syncs());
  }
  EXPECT_NEAR(fb[0].state.velocity_rad_s, 1000 * kRadPerIncrement, 1e-12);  // TPDO2, its mapped bytes
  EXPECT_GT(bus.status(0).pdo_length_exceeded, 6u);                         // two a cycle
  EXPECT_EQ(bus.status(0).malformed_frames + bus.status(0).short_tpdos, 0u);
}

TEST_F(MasterAgainstScriptedDrive, AShortTpdoIsDroppedAndCounted) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  drive_->set_tpdo_dlc(3);
  EXPECT_EQ(tick(bus, fb, 0.0, 5ms), hal::IoStatus::ok);  // one miss, forgiven
  EXPECT_FALSE(fb[0].fresh);
  drive_->set_tpdo_dlc(0);
  EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_EQ(bus.status(0).short_tpdos, 2u);
  EXPECT_EQ(bus.status(0).missed_syncs, 1u);
}

TEST_F(MasterAgainstScriptedDrive, ShortTpdosAtStartUpAreNamedWithTheirDlc) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_tpdo_dlc(3);
  Cia402Bus bus = make_bus();
  try {
    bus.activate();
    FAIL() << "activated on TPDOs too short for the mapping";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing feedback: no TPDO from it in "));
    EXPECT_THAT(e.what(), HasSubstr("frame(s) on 0x181 were too short (the last had DLC 3), the mapping needs 8"));
    EXPECT_THAT(e.what(), Not(HasSubstr("stuck in")));
  }
}

TEST_F(MasterAgainstScriptedDrive, ASyncThatWasNeverQueuedIsOwedNothing) {
  start(default_mapping(*NodeId::from(1)));
  const int spare = ::dup(master_fd_);  // fills the master's side of the pair while the drive reads nothing
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  drive_->pause(true);
  std::this_thread::sleep_for(2ms);
  {
    CanSocket filler = CanSocket::adopt(spare, "filler");
    while (filler.send(Frame{.cob_id = 0x7FF, .dlc = 0}) == TxStatus::sent) {
    }
    EXPECT_EQ(bus.read(hal::Clock::now() + 3ms, fb), hal::IoStatus::send_failed);  // the SYNC: ENOBUFS/EAGAIN
    EXPECT_EQ(bus.io_fault().kind, FaultKind::tx_queue_full);
    EXPECT_FALSE(fb[0].fresh);
    EXPECT_EQ(bus.status(0).missed_syncs, 0u);  // owed nothing: no miss
    drive_->pause(false);
    std::this_thread::sleep_for(50ms);  // the drive reads the filler
  }
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok) << k;
    EXPECT_TRUE(fb[0].fresh);
    EXPECT_EQ(sample_of(fb[0]), drive_->syncs());  // master and drive count the same SYNCs
  }
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
}

TEST_F(MasterAgainstScriptedDrive, WarningsAndEmcysAreCountedAndNeverStopTheRun) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  drive_->send_emcy(0x8110, 0x11);  // CAN overrun, no error reset ever sent
  drive_->set_warning(true);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  drive_->set_warning(false);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  drive_->set_warning(true);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).emcy_count, 1u);
  EXPECT_EQ(bus.status(0).last_emcy_code, 0x8110);
  EXPECT_EQ(bus.status(0).last_emcy_register, 0x11);
  EXPECT_EQ(bus.status(0).warnings, 2u);  // rising edges of bit 7
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  // What status publishes of it: the EMCY with its register and time, the counts.
  std::array<hal::DriveState, 1> published{};
  bus.drive_states(published);
  EXPECT_EQ(published[0].node, 1);
  EXPECT_EQ(published[0].last_emcy_code, 0x8110);
  EXPECT_EQ(published[0].error_register, 0x11);
  EXPECT_GT(published[0].last_emcy_at_ns, 0);
  EXPECT_LE(published[0].last_emcy_at_ns, hal::Clock::now().time_since_epoch().count());
  EXPECT_EQ(published[0].emcys, 1u);
  EXPECT_EQ(published[0].warnings, 2u);
  EXPECT_EQ(published[0].statusword, bus.status(0).statusword);
  bus.deactivate();
  EXPECT_THAT(
      bus.stop_report(),
      HasSubstr("1 EMCY(s), last 0x8110 (monitoring, communication: CAN overrun (objects lost), error register 0x11)"));
  EXPECT_THAT(bus.stop_report(), HasSubstr("2 warning(s)"));
  EXPECT_THAT(bus.stop_report(), Not(HasSubstr("error history")));  // no fault: nothing read
}

TEST_F(MasterAgainstScriptedDrive, ActivateWaitsForBit12AndItsFallIsAFault) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_follows(false);
  Cia402Bus bus = make_bus();
  const auto t0 = std::chrono::steady_clock::now();
  std::jthread later([&] {
    std::this_thread::sleep_for(100ms);
    drive_->set_follows(true);
  });
  bus.activate();
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 100ms);
  EXPECT_TRUE(bus.status(0).statusword & 0x1000);
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  drive_->set_follows(false);  // operation enabled, but the target torque is ignored
  EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::drive_not_following);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
}

TEST_F(MasterAgainstScriptedDrive, ADriveThatNeverSetsBit12DoesNotActivate) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_follows(false);
  Cia402Bus bus = make_bus();
  try {
    bus.activate();
    FAIL() << "activate() succeeded without bit 12";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("stuck in 'operation enabled' (statusword 0x0027)"));
    EXPECT_THAT(e.what(), HasSubstr("bit 12 (drive follows the command value) stays clear"));
  }
}

// A drive whose state keeps changing restarts the per-state timeout at every change: the whole
// transition has a bound of its own, or activate() would wait for ever.
TEST_F(MasterAgainstScriptedDrive, ADriveWhoseStateKeepsChangingDoesNotActivateForEver) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_flapping(true);
  Cia402Bus bus = make_bus();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    bus.activate();
    FAIL() << "activate() succeeded on a drive that never reaches operation enabled";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did not reach 'operation enabled'"));
    EXPECT_THAT(e.what(), HasSubstr("its power state keeps changing"));
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s);
}

TEST_F(MasterAgainstScriptedDrive, WithoutFollowsCommandBitBit12IsNotWatched) {
  start(default_mapping(*NodeId::from(1)), /*follows_command_bit=*/false);
  drive_->set_follows(false);
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
}

TEST_F(MasterAgainstScriptedDrive, AFaultPutsTheErrorRegisterAndHistoryInTheStopReport) {
  start(default_mapping(*NodeId::from(1)));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  drive_->fault(0x2310, 0x03, {0x00002310, 0x12348110});
  hal::IoStatus s = hal::IoStatus::ok;
  for (int k = 0; k < 5 && s == hal::IoStatus::ok; ++k) s = tick(bus, fb, 0.2);
  EXPECT_EQ(s, hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::drive_fault);
  bus.halt(hal::DriveStop::disable);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("last 0x2310 (current, error register 0x03)"));
  EXPECT_THAT(bus.stop_report(),
              HasSubstr("node 1: error register (0x1001) 0x03, error history (0x1003) 2 entries: 0x00002310 "
                        "(current), 0x12348110 (monitoring, communication: CAN overrun (objects lost))"));
}

TEST_F(MasterAgainstScriptedDrive, ADriveWithoutErrorHistoryGetsTheRegisterAndWhyTheRestIsMissing) {
  start(default_mapping(*NodeId::from(1)));
  drive_->set_error_history(false);
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(tick(bus, fb, 0.2), hal::IoStatus::ok);
  drive_->fault(0x2310, 0x03, {});
  hal::IoStatus s = hal::IoStatus::ok;
  for (int k = 0; k < 5 && s == hal::IoStatus::ok; ++k) s = tick(bus, fb, 0.2);
  EXPECT_EQ(s, hal::IoStatus::drive_fault);
  bus.halt(hal::DriveStop::disable);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("node 1: error register (0x1001) 0x03, the rest not read: "));
}

TEST_F(MasterAgainstScriptedDrive, SendsTheSyncCounterWhenConfigured) {
  start(default_mapping(*NodeId::from(1)));
  setup_.sync_counter_overflow = 3;
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok);
  std::vector<int> counters;
  for (const auto& e : drive_->events())
    if (e.kind == test::ScriptedDrive::Event::sync_received) {
      EXPECT_EQ(e.sync_data_bytes, 1);
      counters.push_back(e.sync_counter);
    }
  ASSERT_GE(counters.size(), 6u);
  for (std::size_t i = 0; i < counters.size(); ++i) EXPECT_EQ(counters[i], static_cast<int>(i % 3 + 1)) << i;
}

TEST_F(MasterAgainstScriptedDrive, ATpdoOnEverySecondSyncIsDueOnlyThere) {
  PdoMapping m = default_mapping(*NodeId::from(1));
  m.tpdos[1].transmission_type = 2;  // velocity actual, every second SYNC
  start(m);
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(tick(bus, fb, 0.0), hal::IoStatus::ok) << k;
  EXPECT_EQ(bus.status(0).extra_tpdos, 0u);
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
}

// The compact mapping (pdo_map.hpp): target torque alone in the synchronous RPDO1, the
// controlword in the event-driven RPDO2 (sent on change); the statusword in the event-driven TPDO2.
TEST_F(MasterAgainstScriptedDrive, TheCompactMappingEnablesTracksAndHaltsSendingTheControlwordOnChange) {
  start(compact_mapping(kNode));
  Cia402Bus bus = make_bus();
  bus.activate();
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  JointArray<hal::JointFeedback> fb(1);
  const std::uint64_t controlwords_at_start = drive_->rpdos_received(1);
  ASSERT_EQ(tick(bus, fb, 0.5), hal::IoStatus::ok);
  ASSERT_EQ(bus.read(hal::Clock::now() + 200ms, fb), hal::IoStatus::ok);  // answered: the write was taken
  EXPECT_EQ(drive_->rpdos_received(1), controlwords_at_start + 1);        // the first write after activate()
  EXPECT_EQ(drive_->target_torque_permille(), 500);                       // 0.5 N·m of the rated 1 N·m
  const std::uint64_t torques = drive_->rpdos_received(0);
  JointArray<double> u(1);
  u[0] = 0.25;
  for (int k = 0; k < 100; ++k) {
    bus.write(u);
    EXPECT_EQ(bus.read(hal::Clock::now() + 200ms, fb), hal::IoStatus::ok) << k;  // and taken
  }
  EXPECT_EQ(drive_->rpdos_received(0), torques + 100);              // synchronous: every write
  EXPECT_EQ(drive_->rpdos_received(1), controlwords_at_start + 1);  // unchanged: not sent again
  EXPECT_EQ(drive_->target_torque_permille(), 250);
  EXPECT_NEAR(fb[0].state.velocity_rad_s, 1000 * kRadPerIncrement, 1e-12);
  EXPECT_TRUE(fb[0].fresh);

  bus.halt(hal::DriveStop::quick_stop);  // a changed controlword: sent at once
  tick(bus, fb, 1.0);                    // repeats the halt's torque, not its unchanged controlword
  bus.read(hal::Clock::now() + 200ms, fb);
  EXPECT_EQ(drive_->rpdos_received(1), controlwords_at_start + 2);
  EXPECT_EQ(drive_->controlword(), cia402::controlword::kQuickStop);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::quick_stop_active);  // TPDO2, on change
  EXPECT_EQ(drive_->target_torque_permille(), 0);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
}

// The same against the simulated drive (hal/simdrive), which takes the mapping by SDO itself,
// applies an event-driven RPDO at once and watches SYNC, not RPDOs, for a lost master.
// The compact mapping's statusword is event-driven: the drive repeats it by its event timer (10
// ms). One that stops coming is late feedback once it is older than twice the timer plus a
// period (21 ms): held like a missed answer, counted, and lost by the same bounds.
TEST_F(MasterAgainstScriptedDrive, AnEventDrivenStatuswordOlderThanItsEventTimerIsLateFeedback) {
  start(compact_mapping(kNode));
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  const auto paced_tick = [&] {  // at the period, as the loop ticks
    const auto next = hal::Clock::now() + 1ms;
    const hal::IoStatus s = tick(bus, fb, 0.5);
    std::this_thread::sleep_until(std::chrono::steady_clock::now() + (next - hal::Clock::now()));
    return s;
  };
  for (int k = 0; k < 50; ++k) {  // unchanged, repeated by its timer: every tick fresh
    ASSERT_EQ(paced_tick(), hal::IoStatus::ok) << k;
    EXPECT_TRUE(fb[0].fresh) << k;
  }
  drive_->silence_event_tpdos(true);
  const auto silenced = hal::Clock::now();
  hal::IoStatus s = hal::IoStatus::ok;
  std::optional<hal::Clock::duration> first_late;
  for (int k = 0; k < 1000 && s == hal::IoStatus::ok; ++k) {
    s = paced_tick();
    if (!fb[0].fresh && !first_late) first_late = hal::Clock::now() - silenced;
  }
  EXPECT_EQ(s, hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::feedback_lost);
  ASSERT_TRUE(first_late.has_value());
  EXPECT_GE(*first_late, 11ms);                   // its last repetition at most 10 ms before the silence
  EXPECT_EQ(bus.status(0).late_statuswords, 3u);  // can.max_missed_syncs in a row
  EXPECT_EQ(bus.status(0).missed_syncs, 3u);
}

TEST(EventStatuswordLateAfter, IsTwiceTheEventTimerPlusAPeriodAndOffWithoutATimer) {
  EXPECT_EQ(event_statusword_late_after(10ms, 1ms), 21ms);
  EXPECT_EQ(event_statusword_late_after(10ms, 4ms), 24ms);
  EXPECT_EQ(event_statusword_late_after(0ms, 1ms), 0ms);
}

TEST(MasterAgainstSimDriveCompact, EnablesTracksAndHaltsWithTheCompactMapping) {
  test::SimulatedBus sim(2, {}, std::nullopt, compact_mapping);
  Cia402Bus bus(sim.setup, sim.master_socket("master-end"));
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(2);
  JointArray<double> u(2);
  u[0] = 1.0;
  u[1] = -1.0;
  hal::IoStatus worst = hal::IoStatus::ok;
  double moved_rad = 0.0;
  const double start_rad = [&] {
    bus.read(hal::Clock::now() + 20ms, fb);
    bus.write(u);
    return fb[0].state.position_rad;
  }();
  for (int k = 0; k < 300; ++k) {  // 0.3 s of 1 N·m on the pendulum
    worst = std::max(worst, bus.read(hal::Clock::now() + 20ms, fb));
    bus.write(u);
  }
  moved_rad = fb[0].state.position_rad - start_rad;
  EXPECT_EQ(worst, hal::IoStatus::ok);
  EXPECT_GT(moved_rad, 0.01);  // the torque acts: RPDO1 alone carries it
  EXPECT_GT(fb[0].state.velocity_rad_s, 0.0);
  EXPECT_LT(fb[1].state.velocity_rad_s, 0.0);
  bus.halt(hal::DriveStop::quick_stop);  // the event-driven controlword, sent at once
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
  EXPECT_NE(sim.stopped_drive(0).power_state(), simdrive::PowerState::operation_enabled);
}

TEST(MasterTiming, DerivesTheFeedbackBudgetFromTheBusAndWarnsAboutAShorterOne) {
  Cia402BusSetup setup;
  setup.drives.push_back({});  // node 1, the default mapping
  // SYNC 55 + TPDO1 (8 bytes) 135 + TPDO2 (5 bytes) 105 = 295 bits: 295 µs at 1 Mbit/s.
  EXPECT_EQ(cycle_feedback_bus_time(setup.drives, setup.bitrate_bit_s), 295us);
  EXPECT_EQ(Cia402Bus(setup).feedback_budget(), 295us + 200us);
  EXPECT_EQ(Cia402Bus(setup).budget_warning(), std::nullopt);
  setup.bitrate_bit_s = 500e3;
  EXPECT_EQ(Cia402Bus(setup).feedback_budget(), 590us + 200us);
  setup.feedback_budget = 300us;
  EXPECT_EQ(Cia402Bus(setup).feedback_budget(), 300us);
  const auto warning = Cia402Bus(setup).budget_warning();
  ASSERT_TRUE(warning);
  EXPECT_THAT(*warning, HasSubstr("feedback budget 300 us is shorter than the bus can deliver"));
  EXPECT_THAT(*warning, HasSubstr("SYNC + 2 synchronous TPDO(s) take up to 590 us at 500 kbit/s"));
  setup.feedback_budget = 1ms;
  EXPECT_EQ(Cia402Bus(setup).budget_warning(), std::nullopt);
  // An event-driven TPDO is not waited for.
  setup.drives[0].mapping.tpdos[1].transmission_type = kTransmissionEventProfile;
  EXPECT_EQ(cycle_feedback_bus_time(setup.drives, setup.bitrate_bit_s), 380us);
}

TEST(EmcyText, DecodesTheCodeClassesAndTheCommonCodes) {
  EXPECT_EQ(emcy_text(0x0000), "error reset or no error");
  EXPECT_EQ(emcy_text(0x1000), "generic error");
  EXPECT_EQ(emcy_text(0x2310), "current");
  EXPECT_EQ(emcy_text(0x3210), "voltage");
  EXPECT_EQ(emcy_text(0x4310), "temperature");
  EXPECT_EQ(emcy_text(0x5530), "device hardware");
  EXPECT_EQ(emcy_text(0x6100), "device software");
  EXPECT_EQ(emcy_text(0x7500), "additional modules");
  EXPECT_EQ(emcy_text(0x8110), "monitoring, communication: CAN overrun (objects lost)");
  EXPECT_EQ(emcy_text(0x8120), "monitoring, communication: CAN in error passive mode");
  EXPECT_EQ(emcy_text(0x8130), "monitoring, communication: life guard or heartbeat error");
  EXPECT_EQ(emcy_text(0x8140), "monitoring, communication: recovered from bus off");
  EXPECT_EQ(emcy_text(0x8100), "monitoring, communication");
  EXPECT_EQ(emcy_text(0x8210), "monitoring, protocol: PDO not processed due to length error");
  EXPECT_EQ(emcy_text(0x8611), "monitoring");
  EXPECT_EQ(emcy_text(0x9000), "external error");
  EXPECT_EQ(emcy_text(0xFF01), "device specific");
  EXPECT_EQ(emcy_text(0xA000), "unknown error code class");
}

}  // namespace
}  // namespace jointd::can
