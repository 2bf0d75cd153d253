// The CiA 402 master against the simulated drive's own loop over a socketpair that carries
// struct can_frame records: the whole protocol, no CAN needed (over vcan: tests/hil).
#include "hal/can/cia402_master.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <atomic>
#include <thread>

#include "hal/can/can_error.hpp"
#include "hal/simdrive/drive_bus.hpp"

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
    drive_socket_.emplace(CanSocket::adopt(fds[0], "drive-end"));
    master_socket_fd_ = fds[1];
    loop_ = std::jthread([this] {
      try {
        simdrive::run_drives(*drive_socket_, drives_, stop_);
      } catch (const CanError&) {
        // The master's end closed when its bus was destroyed: the drives' bus is gone.
      }
    });
    setup_.interface = "pair";
    setup_.boot_timeout = 500ms;
    setup_.state_timeout = 300ms;
  }
  Cia402Bus make_bus() { return Cia402Bus(setup_, CanSocket::adopt(master_socket_fd_, "master-end")); }
  void TearDown() override {
    stop_ = true;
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
  std::atomic<bool> stop_{false};
  std::jthread loop_;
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

TEST(CyclicBusLoad, MatchesTheWorstCaseFrameBits) {
  // SYNC 55 + RPDO1 95 + TPDO1 135 + TPDO2 105 = 390 bits per drive-cycle at 1 kHz, 1 Mbit/s.
  EXPECT_NEAR(cyclic_bus_load(1, 1000.0, 1e6), 0.390, 1e-12);
  EXPECT_NEAR(cyclic_bus_load(3, 1000.0, 1e6), (55 + 3 * 335) / 1000.0, 1e-12);
}

}  // namespace
}  // namespace jointd::can
