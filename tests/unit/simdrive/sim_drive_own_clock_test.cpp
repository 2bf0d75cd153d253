// The plant outside tracking: on the drive's own clock it keeps moving with the torque the drive
// applies (zero, or the quick stop's braking), so a released arm falls as a real one does; while
// tracking (lockstep, operation enabled) it moves with SYNC only, as before.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/pendulum.hpp"
#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

class SimDriveOwnClock : public ::testing::Test, protected DriveHarness {
 protected:
  SimDriveOwnClock() {
    settings.plant = {.inertia_kgm2 = 1.0, .damping_nms = 0.5, .gravity_torque_nm = 2.0};
    settings.initial_position_rad = 1.0;
  }
  /// The pendulum released at rest at θ0 with zero torque, `periods` own-clock steps on.
  JointState released(int periods, JointState x) const {
    for (int i = 0; i < periods; ++i) {
      x = integrate_rk4(settings.plant, x, 0.0, timing.period_s, timing.plant_substeps);
    }
    return x;
  }
};

TEST_F(SimDriveOwnClock, AReleasedArmFallsFromPowerOnWithoutAnySync) {
  for (const PlantClock clock : {PlantClock::lockstep, PlantClock::realtime}) {
    timing.clock = clock;
    const SimDrive::Time start = now;
    power_on();
    EXPECT_EQ(drive().next_deadline(), start + period());  // the plant's next step is due
    wait(500ms);
    const JointState expected = released(500, {1.0, 0.0});
    EXPECT_EQ(drive().plant_state().position_rad, expected.position_rad);
    EXPECT_EQ(drive().plant_state().velocity_rad_s, expected.velocity_rad_s);
    EXPECT_LT(drive().plant_state().position_rad, 0.9);  // it did fall
  }
}

TEST_F(SimDriveOwnClock, SyncsOutsideTrackingDoNotAddPeriods) {
  power_on();
  nmt(can::NmtCommand::start);
  for (const auto gap : {1ms, 5ms, 0ms, 30ms, 4ms}) {  // irregular SYNCs, 40 ms in all
    now += gap;
    receive(can::encode_sync());
  }
  const JointState expected = released(40, {1.0, 0.0});
  EXPECT_EQ(drive().plant_state().position_rad, expected.position_rad);
}

TEST_F(SimDriveOwnClock, TrackingMovesWithSyncOnly) {
  settings.profile.sync_watchdog = false;
  enable();
  const JointState at_enable = drive().plant_state();
  wait(1s);  // no SYNC: a lockstep plant waits for it while the master commands the torque
  EXPECT_EQ(drive().plant_state().position_rad, at_enable.position_rad);
  EXPECT_EQ(drive().plant_state().velocity_rad_s, at_enable.velocity_rad_s);
  sync();
  EXPECT_NE(drive().plant_state().position_rad, at_enable.position_rad);  // one period
}

TEST_F(SimDriveOwnClock, ADisabledFaultedOrPreOperationalArmFalls) {
  enum class Release { disable, fault, pre_operational };
  for (const Release release : {Release::disable, Release::fault, Release::pre_operational}) {
    faults = {};
    if (release == Release::fault) faults.drive_faults.push_back({.at_s = 0.004});
    enable();
    rpdo(0x0F, 168);  // about the gravity torque at 1 rad: 2 sin(1) = 1.68 N·m, so it holds
    for (int i = 0; i < 50; ++i) sync();
    const double held_rad = drive().plant_state().position_rad;
    if (release == Release::disable) rpdo(0x00);
    if (release == Release::pre_operational) nmt(can::NmtCommand::enter_pre_operational);
    sync();  // applies the disable (the fault fired at SYNC 4)
    EXPECT_EQ(drive().applied_torque_permille(), 0);
    wait(1s);  // no more SYNC
    EXPECT_LT(drive().plant_state().position_rad, held_rad - 0.2) << static_cast<int>(release);
    EXPECT_LT(drive().plant_state().velocity_rad_s, -0.5);
  }
}

TEST_F(SimDriveOwnClock, TheQuickStopRampBrakesOnTheOwnClockWithoutSync) {
  settings.plant = {.inertia_kgm2 = 1.0, .damping_nms = 0.0, .gravity_torque_nm = 0.0};
  settings.initial_position_rad = 0.0;
  settings.profile.quick_stop_deceleration_rad_s2 = 20.0;
  enable();
  rpdo(0x0F, 200);  // 2 N·m for 0.5 s: 1 rad/s
  for (int i = 0; i < 501; ++i) sync();
  ASSERT_NEAR(drive().plant_state().velocity_rad_s, 1.0, 0.01);
  sdo_write(can::cia402::kControlword, can::SdoData::of(std::uint16_t{0x02}));  // no SYNC from here
  ASSERT_EQ(drive().power_state(), PowerState::quick_stop_active);
  wait(40ms);
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  EXPECT_LT(drive().applied_torque_permille(), 0);  // braking
  EXPECT_LT(drive().plant_state().velocity_rad_s, 0.4);
  wait(40ms);  // 1 rad/s at 20 rad/s²: 50 ms and the velocity loop's lag
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  EXPECT_LT(std::abs(drive().plant_state().velocity_rad_s), 0.05);
}

TEST_F(SimDriveOwnClock, AnArmAtRestInItsEquilibriumAsksForNoTime) {
  settings.initial_position_rad = 0.0;
  power_on();
  EXPECT_EQ(drive().next_deadline(), SimDrive::Time::max());
  wait(10s);
  EXPECT_EQ(drive().plant_state().position_rad, 0.0);
  EXPECT_EQ(drive().plant_state().velocity_rad_s, 0.0);
}

}  // namespace
}  // namespace jointd::simdrive::test
