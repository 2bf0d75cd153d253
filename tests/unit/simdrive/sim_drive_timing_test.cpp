// When torque acts: the one-tick delay of a synchronous RPDO, lockstep equal bit for bit to
// LockstepPlant with delay 1, realtime following the measured time, and the SYNC watchdog.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hal/simdrive/drive_units.hpp"
#include "model/lockstep_plant.hpp"
#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

class SimDriveTiming : public ::testing::Test, protected DriveHarness {
 protected:
  /// A load without gravity or friction: at rest it stays exactly at rest, and under a constant
  /// torque of 1 N·m (100 ‰ of 10 N·m) its velocity equals the time the torque acted, which RK4
  /// integrates exactly.
  void free_unit_inertia() {
    settings.plant = {.inertia_kgm2 = 1.0, .damping_nms = 0.0, .gravity_torque_nm = 0.0};
    settings.rated_torque_mnm = 10000;
  }
};

TEST_F(SimDriveTiming, ATorqueSentAfterSyncKActsFromSyncKPlusOne) {
  free_unit_inertia();
  enable();
  rpdo(0x0F, 100);           // sent after SYNC k
  const Frames k1 = sync();  // SYNC k+1: the state has not felt it, torque actual still 0
  EXPECT_EQ(drive().plant_state().velocity_rad_s, 0.0);
  EXPECT_EQ(process_data(k1[0]).torque_actual_permille, 0);
  EXPECT_EQ(drive().applied_torque_permille(), 100);  // latched after the sample

  const Frames k2 = sync();  // SYNC k+2: one period of 1 N·m
  EXPECT_NEAR(drive().plant_state().velocity_rad_s, timing.period_s, 1e-15);
  EXPECT_EQ(process_data(k2[0]).torque_actual_permille, 100);
}

TEST_F(SimDriveTiming, OnlyTheLatestRpdoBeforeASyncCounts) {
  free_unit_inertia();
  enable();
  rpdo(0x0F, 500);
  rpdo(0x0F, -200);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), -200);
  sync();  // no new RPDO: the torque is held
  EXPECT_EQ(drive().applied_torque_permille(), -200);
}

TEST_F(SimDriveTiming, LockstepEqualsLockstepPlantWithOneTickOfDelayBitForBit) {
  settings.plant = {.inertia_kgm2 = 1.2, .damping_nms = 1.0, .gravity_torque_nm = 1.0};
  settings.initial_position_rad = 0.3;
  settings.rated_torque_mnm = 10000;
  timing.plant_substeps = 7;
  enable();
  Frames sampled = sync();
  LockstepPlant reference(settings.plant, drive().plant_state(), timing.period_s, 1, timing.plant_substeps);

  const double rad_per_increment = 2.0 * std::numbers::pi / settings.increments_per_revolution;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(drive().plant_state().position_rad, reference.state().position_rad) << k;
    ASSERT_EQ(drive().plant_state().velocity_rad_s, reference.state().velocity_rad_s) << k;
    // A P law on the TPDO's quantised position towards 1 rad, plus a ripple: a realistic command.
    const double theta_rad = process_data(sampled.at(0)).position_actual_inc * rad_per_increment;
    const auto permille =
        static_cast<std::int16_t>(std::lround(1000.0 * (1.0 - theta_rad) + 50.0 * std::sin(0.01 * k)));
    rpdo(0x0F, permille);
    reference.step(torque_nm(permille, settings.rated_torque_mnm));
    sampled = sync();
  }
  EXPECT_GT(drive().plant_state().position_rad, 0.5);  // it did move
}

TEST_F(SimDriveTiming, LockstepIgnoresTheWallClock) {
  free_unit_inertia();
  enable();
  rpdo(0x0F, 100);
  sync();
  for (const auto gap : {1ms, 5ms, 0ms, 30ms}) {
    now += gap;  // SYNCs at irregular times
    receive(can::encode_sync());
  }
  EXPECT_NEAR(drive().plant_state().velocity_rad_s, 4 * timing.period_s, 1e-15);
}

TEST_F(SimDriveTiming, RealtimeAdvancesByTheMeasuredTime) {
  free_unit_inertia();
  timing.clock = PlantClock::realtime;
  enable();
  rpdo(0x0F, 100);
  sync();  // torque from here
  double elapsed_s = 0.0;
  for (const auto gap : {1ms, 5ms, 0ms, 3ms}) {
    now += gap;
    elapsed_s += std::chrono::duration<double>(gap).count();
    receive(can::encode_sync());
    EXPECT_NEAR(drive().plant_state().velocity_rad_s, elapsed_s, 1e-12);
  }
}

TEST_F(SimDriveTiming, RealtimeRemovesTorqueAtTheMomentOfAQuickStop) {
  free_unit_inertia();
  timing.clock = PlantClock::realtime;
  enable();
  rpdo(0x0F, 100);
  sync();
  now += 400us;
  sdo_write(can::cia402::kControlword, can::SdoData::of(std::uint16_t{0x02}));
  sync();
  EXPECT_NEAR(drive().plant_state().velocity_rad_s, 0.0004, 1e-12);
}

class SimDriveWatchdog : public SimDriveTiming {};

TEST_F(SimDriveWatchdog, NoSyncForTheTimeoutIsAQuickStopWithEmcy8100) {
  enable();
  rpdo(0x0F, 400);
  sync();
  ASSERT_EQ(drive().applied_torque_permille(), 400);
  EXPECT_EQ(drive().next_deadline(), now + sync_timeout());
  EXPECT_THAT(wait(sync_timeout() - 1ns), IsEmpty());
  EXPECT_THAT(wait(1ns), ElementsAre(frame(0x081, {0x00, 0x81, 0x11, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  EXPECT_EQ(drive().applied_torque_permille(), 0);
  EXPECT_EQ(drive().error_register(), 0x11);  // generic + communication

  wait(sync_timeout());  // no SYNC to report it: the quick stop ends by itself
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);

  // SYNC back: the communication error is gone.
  EXPECT_THAT(sync(), Contains(frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().error_register(), 0);
  rpdo(0x0F, 400);  // and the drive does not re-enable by itself
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveWatchdog, ReportedInTheNextSyncWhenSyncComesBackDuringTheQuickStop) {
  enable();
  wait(sync_timeout());
  ASSERT_EQ(drive().power_state(), PowerState::quick_stop_active);
  const Frames back = sync();
  EXPECT_TRUE(is(*tpdo1_statusword(back), kQuickStopActive));
  EXPECT_THAT(back, Contains(frame(0x081, {0, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
}

TEST_F(SimDriveWatchdog, EachSyncRearmsIt) {
  enable();
  for (int i = 0; i < 10; ++i) {
    EXPECT_THAT(wait(sync_timeout() - 1ns), IsEmpty());
    receive(can::encode_sync());
  }
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
}

TEST_F(SimDriveWatchdog, OnlyArmedInOperationEnabled) {
  power_on();
  sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
  nmt(can::NmtCommand::start);
  rpdo(0x06);
  sync();
  rpdo(0x07);
  sync();
  EXPECT_THAT(wait(10 * sync_timeout()), IsEmpty());
  EXPECT_EQ(drive().power_state(), PowerState::switched_on);
  EXPECT_EQ(drive().next_deadline(), SimDrive::Time::max());
}

TEST_F(SimDriveWatchdog, EnablingBySdoWithoutSyncTimesOut) {
  power_on();
  sdo_write(can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10}));
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x0F}}) {
    sdo_write(can::cia402::kControlword, can::SdoData::of(cw));
  }
  ASSERT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_THAT(wait(sync_timeout()), ElementsAre(frame(0x081, {0x00, 0x81, 0x11, 0, 0, 0, 0, 0})));
}

}  // namespace
}  // namespace jointd::simdrive::test
