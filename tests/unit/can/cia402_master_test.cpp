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

#include "hal/can/can_error.hpp"
#include "hal/simdrive/drive_bus.hpp"
#include "support/wait.hpp"

namespace jointd::can {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

class MasterAgainstSimDrive : public ::testing::Test {
 protected:
  // Drives with node-IDs 1..count in lock-step at 1 ms, no heartbeat, the given faults.
  void start(int count, simdrive::FaultPlan faults = {}) {
    simdrive::DriveTiming timing;
    timing.heartbeat_ms = 0;
    for (int id = 1; id <= count; ++id) {
      drives_.emplace_back(simdrive::DriveSettings{.node_id = *NodeId::from(id)}, timing, faults);
      setup_.drives.push_back({*NodeId::from(id), 1048576.0, 10.0});
    }
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    injector_fd_ = ::dup(fds[0]);  // frames sent here reach the master as if from the bus
    drive_socket_.emplace(CanSocket::adopt(fds[0], "drive-end"));
    master_socket_fd_ = fds[1];
    loop_ = std::jthread([this] {
      try {
        simdrive::run_drives(*drive_socket_, drives_, stop_);
      } catch (const CanError&) {
        // The master's end closed when its bus was destroyed: the drives' bus is gone.
      }
    });
    // The whole test's bound: a master that waits for ever (for a state it never recognises, say)
    // meets silent drives after test::kWaitLimit and ends in its own timeout error.
    guard_ = std::jthread([this](std::stop_token done) {
      std::mutex m;
      std::unique_lock lock(m);
      std::condition_variable_any().wait_for(lock, done, test::kWaitLimit, [] { return false; });
      if (done.stop_requested()) return;
      ADD_FAILURE() << "the test ran longer than " << test::kWaitLimit.count() << " s: the drives were silenced";
      stop_ = true;
    });
    setup_.interface = "pair";
    setup_.boot_timeout = 500ms;
    setup_.state_timeout = 300ms;
  }
  Cia402Bus make_bus() { return Cia402Bus(setup_, CanSocket::adopt(master_socket_fd_, "master-end")); }
  void TearDown() override {
    stop_ = true;
    if (injector_fd_ >= 0) ::close(injector_fd_);
  }
  // A frame from "another device on the bus", queued for the master before what the drives send
  // next. Unlike a Frame from the codec it may have any DLC and any bytes.
  void inject(std::uint16_t cob_id, std::initializer_list<std::uint8_t> data) {
    can_frame cf{};
    cf.can_id = cob_id;
    cf.len = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), cf.data);
    ASSERT_EQ(::send(injector_fd_, &cf, sizeof cf, 0), static_cast<ssize_t>(sizeof cf));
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
  std::vector<simdrive::SimDrive> drives_;
  std::optional<CanSocket> drive_socket_;
  int master_socket_fd_ = -1;
  int injector_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::jthread loop_;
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
  bus.deactivate();                       // confirms it
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
  EXPECT_NE(drives_[0].power_state(), simdrive::PowerState::operation_enabled);
}

TEST_F(MasterAgainstSimDrive, WithoutAHaltDeactivateDisablesTheDrives) {
  start(1);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("disable voltage confirmed"));
  EXPECT_EQ(drives_[0].power_state(), simdrive::PowerState::switch_on_disabled);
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
  EXPECT_EQ(drives_[0].power_state(), simdrive::PowerState::switch_on_disabled);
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

TEST_F(MasterAgainstSimDrive, ASilentDriveIsLateFeedbackNotABlockedTick) {
  simdrive::FaultPlan faults;
  faults.go_silent_at_s.push_back(0.02);
  start(1, faults);
  Cia402Bus bus = make_bus();
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 30; ++k) tick(bus, fb, 0.0);
  const auto before = hal::Clock::now();
  EXPECT_EQ(bus.read(hal::Clock::now() + 5ms, fb), hal::IoStatus::feedback_late);
  EXPECT_LT(hal::Clock::now() - before, 100ms);  // the budget bounds the wait
  EXPECT_FALSE(fb[0].fresh);
  EXPECT_GT(bus.status(0).feedback_late, 0u);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::feedback_lost);
}

TEST_F(MasterAgainstSimDrive, HeartbeatsThatStopComingAreLostAfterTwiceTheProducerTime) {
  simdrive::FaultPlan faults;
  faults.go_silent_at_s.push_back(0.1);
  start(1, faults);
  setup_.heartbeat_producer_ms = 20;  // the master sets 0x1017; the consumer time is 40 ms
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
  EXPECT_GE(hal::Clock::now() - bus.status(0).heartbeat_at, 40ms);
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
  EXPECT_EQ(bus.status(0).malformed_frames, 5u);
  EXPECT_EQ(bus.status(0).emcy_count, 0u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  EXPECT_NEAR(fb[0].state.position_rad, position, 0.01);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("bad input ignored: node 1: 5 malformed, 0 unexpected frame(s)"));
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

TEST_F(MasterAgainstSimDrive, ASecondTpdoForOneSyncIsCountedAndTheDrivesAnswerWins) {
  start(1);
  JointArray<hal::JointFeedback> fb(1);
  Cia402Bus bus = make_bus();
  enable_holding_one_nm(bus, fb);
  const double position = fb[0].state.position_rad;
  const std::uint64_t before = bus.status(0).extra_tpdos;  // late answers on a loaded machine count too
  // Well-formed, on node 1's COB-IDs, after node 1 already answered the last SYNC: an impostor.
  inject(0x181, {0x08, 0x00, 0xFF, 0xFF, 0xFF, 0x3F, 0x10, 0x27});  // fault, 2^30 increments, 10 N·m
  inject(0x281, {0xFF, 0xFF, 0xFF, 0x3F, 0x0A});
  EXPECT_EQ(tick(bus, fb, 1.0), hal::IoStatus::ok);  // the drive's answer to this SYNC came after it
  EXPECT_GE(bus.status(0).extra_tpdos - before, 2u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
  EXPECT_NEAR(fb[0].state.position_rad, position, 0.01);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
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
  EXPECT_EQ(bus.read(hal::Clock::now(), fb), hal::IoStatus::feedback_late);
  EXPECT_GT(bus.status(0).malformed_frames, 0u);
  EXPECT_LT(bus.status(0).malformed_frames, kBacklog);
  // The next ticks take in the rest; then the drive's answers are on time again, and the command
  // never changed.
  hal::IoStatus s = hal::IoStatus::feedback_late;
  for (int k = 0; k < 10 && s != hal::IoStatus::ok; ++k) s = tick(bus, fb, 1.0);
  EXPECT_EQ(s, hal::IoStatus::ok);
  EXPECT_EQ(bus.status(0).malformed_frames, kBacklog);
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
  ASSERT_TRUE(test::eventually([&] { return sent >= 100; }));
  for (int k = 0; k < 50; ++k) {
    const hal::IoStatus s = tick(bus, fb, 1.0);
    EXPECT_TRUE(s == hal::IoStatus::ok || s == hal::IoStatus::feedback_late) << hal::to_string(s);
    if (fb[0].fresh) {
      EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12) << "tick " << k;
    }
  }
  flooding = false;
  flood.join();
  // What is still queued is taken in; then the ticks are on time again, the command unchanged.
  hal::IoStatus s = hal::IoStatus::feedback_late;
  for (int k = 0; k < 10 && s != hal::IoStatus::ok; ++k) s = tick(bus, fb, 1.0);
  EXPECT_EQ(s, hal::IoStatus::ok);
  tick(bus, fb, 1.0);
  EXPECT_NEAR(fb[0].torque_nm, 1.0, 1e-12);
  EXPECT_GT(bus.status(0).malformed_frames, 0u);
  EXPECT_EQ(bus.status(0).unexpected_frames, 0u);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
}

TEST(CyclicBusLoad, MatchesTheWorstCaseFrameBits) {
  // SYNC 55 + RPDO1 95 + TPDO1 135 + TPDO2 105 = 390 bits per drive-cycle at 1 kHz, 1 Mbit/s.
  EXPECT_NEAR(cyclic_bus_load(1, 1000.0, 1e6), 0.390, 1e-12);
  EXPECT_NEAR(cyclic_bus_load(3, 1000.0, 1e6), (55 + 3 * 335) / 1000.0, 1e-12);
}

}  // namespace
}  // namespace jointd::can
