// The behaviours of a real drive "as shipped", each switched on in DriveProfile: velocity in the
// unit of 0x60A9, a mode switch that takes time, SDO answers without size and the segmented
// device name, warnings at boot, statusword bit 12 and the timing objects, no SYNC watchdog, the
// heartbeat consumer with 0x6007's reactions, quick stop ramps per 0x605A, 0x6072, 0x6076 zero
// until written, identity, 0x1019 and 0x1003.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hal/can/emcy.hpp"
#include "hal/can/little_endian.hpp"
#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using can::SdoData;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::IsEmpty;
using ::testing::Not;

class SimDriveRealDrive : public ::testing::Test, protected DriveHarness {
 protected:
  std::uint32_t read_u32(can::ObjectAddress object) {
    const Frames answer = sdo_read(object);
    EXPECT_EQ(answer.size(), 1u);
    if (answer.empty()) return 0;
    return can::load_le<std::uint32_t>(answer[0].data, 4);
  }
  std::int8_t mode_display() { return static_cast<std::int8_t>(read_u32(can::cia402::kModesOfOperationDisplay)); }
  /// The EMCY codes among `frames`.
  static std::vector<std::uint16_t> emcys(const Frames& frames) {
    std::vector<std::uint16_t> codes;
    for (const Frame& f : frames) {
      if (const auto e = can::decode_emcy(kNode, f)) codes.push_back(e->error_code);
    }
    return codes;
  }
};

TEST_F(SimDriveRealDrive, VelocityActualIsInTheUnitOf60A9) {
  settings.profile.velocity_unit = 0xFDB44700;  // 0.001 rpm
  settings.plant.gravity_torque_nm = 0.0;
  settings.plant.damping_nms = 0.0;
  enable();
  // 1 N·m on I = 1 kg·m² for 100 SYNCs of 1 ms: 0.1 rad/s ≈ 954.93 rpm·10⁻³.
  rpdo(0x0F, 100);  // 100 ‰ of 10 N·m
  for (int i = 0; i < 101; ++i) sync();
  const double v = drive().plant_state().velocity_rad_s;
  EXPECT_NEAR(v, 0.1, 1e-3);
  EXPECT_EQ(static_cast<std::int32_t>(read_u32(can::cia402::kVelocityActual)),
            static_cast<std::int32_t>(std::round(v / (2 * std::numbers::pi) * 60.0 * 1000.0)));
  EXPECT_EQ(read_u32({0x60A9, 0}), 0xFDB44700u);
  // Writable with a unit the drive knows: 1 rev/s.
  EXPECT_THAT(sdo_write({0x60A9, 0}, SdoData::of(std::uint32_t{0x00B40300})), ElementsAre(write_ok(0x60A9, 0)));
  EXPECT_EQ(static_cast<std::int32_t>(read_u32(can::cia402::kVelocityActual)),
            static_cast<std::int32_t>(std::round(v / (2 * std::numbers::pi))));
  EXPECT_THAT(sdo_write({0x60A9, 0}, SdoData::of(std::uint32_t{0x00B50300})),
              ElementsAre(abort_frame(0x60A9, 0, 0x06090030)));
}

TEST_F(SimDriveRealDrive, TheModeDisplayLagsAndOperationIsNotEnabledBeforeIt) {
  settings.profile.mode_switch_delay_s = 0.5;
  settings.profile.pending_mode_display = PendingModeDisplay::minus_one;
  power_on();
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  EXPECT_EQ(mode_display(), -1);
  nmt(can::NmtCommand::start);
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    rpdo(cw);
    sync();
  }
  EXPECT_EQ(drive().power_state(), PowerState::switched_on);  // refused: the mode is not active
  EXPECT_EQ(drive().statusword() & 0x80, 0x80);               // with the warning bit
  wait(500ms - 3 * period() - 1ns);
  EXPECT_EQ(mode_display(), -1);
  wait(1ns);
  EXPECT_EQ(mode_display(), 10);
  rpdo(0x0F);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
}

TEST_F(SimDriveRealDrive, TheModeCanNeverBeReached) {
  faults.mode_never_reached = true;
  power_on();
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  wait(100s);
  EXPECT_EQ(mode_display(), 0);  // the previous mode
  sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{0x06}));
  sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{0x0F}));
  EXPECT_EQ(drive().power_state(), PowerState::switched_on);
}

TEST_F(SimDriveRealDrive, ExpeditedAnswersWithoutSizeAndTheSegmentedDeviceName) {
  settings.profile.sdo_size_indicated = false;
  settings.profile.device_name = "SimServo 402";  // 12 bytes: two segments
  power_on();
  EXPECT_THAT(sdo_read(can::cia402::kStatusword),
              ElementsAre(frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x70, 0x02, 0, 0})));
  EXPECT_THAT(sdo_read({0x1008, 0}), ElementsAre(frame(0x581, {0x41, 0x08, 0x10, 0x00, 12, 0, 0, 0})));
  EXPECT_THAT(receive(frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0})),
              ElementsAre(frame(0x581, {0x00, 'S', 'i', 'm', 'S', 'e', 'r', 'v'})));
  // The last segment: t = 1, n = 2 unused bytes, c = 1.
  EXPECT_THAT(receive(frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0})),
              ElementsAre(frame(0x581, {0x15, 'o', ' ', '4', '0', '2', 0, 0})));
  // A toggle out of step aborts the transfer.
  sdo_read({0x1008, 0});
  EXPECT_THAT(receive(frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0})), ElementsAre(abort_frame(0x1008, 0, 0x05030000)));
}

TEST_F(SimDriveRealDrive, BootWarningsAreSentOnceAndStay) {
  settings.profile.boot_warnings = {0x8110};
  const Frames boot = power_on();
  ASSERT_EQ(boot.size(), 2u);
  EXPECT_EQ(boot[0], frame(0x701, {0x00}));
  EXPECT_EQ(boot[1], frame(0x081, {0x10, 0x81, 0x11, 0, 0, 0, 0, 0}));
  EXPECT_EQ(read_u32({0x1001, 0}), 0x11u);
  EXPECT_EQ(read_u32({0x1003, 0}), 1u);
  EXPECT_EQ(read_u32({0x1003, 1}), 0x8110u);
  // A warning, not a fault: the drive enables, with the warning bit, and no error reset comes.
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  nmt(can::NmtCommand::start);
  Frames all;
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    rpdo(cw);
    for (const Frame& f : sync()) all.push_back(f);
  }
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_EQ(drive().statusword(), 0x12B7);  // warning bit 7, and bit 12: follows the command
  EXPECT_THAT(emcys(all), IsEmpty());
  // 0x1003 is cleared by writing 0, and only 0.
  EXPECT_THAT(sdo_write({0x1003, 0}, SdoData::of(std::uint8_t{1})), ElementsAre(abort_frame(0x1003, 0, 0x06090030)));
  sdo_write({0x1003, 0}, SdoData::of(std::uint8_t{0}));
  EXPECT_EQ(read_u32({0x1003, 0}), 0u);
}

TEST_F(SimDriveRealDrive, Bit12AndTheTorqueNeedTheTimingObjects) {
  settings.profile.follow_bit = FollowBit::needs_timing;
  enable();
  rpdo(0x0F, 500);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_EQ(drive().statusword() & 0x1000, 0);
  EXPECT_EQ(drive().applied_torque_permille(), 0);  // ignored
  // 0x1006 = 1000 µs and 0x60C2 = 1 · 10⁻³ s: the SYNC period.
  sdo_write({0x1006, 0}, SdoData::of(std::uint32_t{1000}));
  EXPECT_EQ(drive().statusword() & 0x1000, 0);  // 0x60C2 still unwritten
  sdo_write({0x60C2, 1}, SdoData::of(std::uint8_t{2}));
  sdo_write({0x60C2, 2}, SdoData::of(std::int8_t{-3}));
  EXPECT_EQ(drive().statusword() & 0x1000, 0);  // 2 ms ≠ the period
  sdo_write({0x60C2, 1}, SdoData::of(std::uint8_t{1}));
  EXPECT_EQ(drive().statusword(), 0x1237);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 500);
}

TEST_F(SimDriveRealDrive, WithoutTheSyncWatchdogTheDriveStaysEnabled) {
  settings.profile.sync_watchdog = false;
  enable();
  EXPECT_EQ(drive().next_deadline(), SimDrive::Time::max());
  EXPECT_THAT(wait(10s), IsEmpty());
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
}

class HeartbeatConsumer : public SimDriveRealDrive, public ::testing::WithParamInterface<std::int16_t> {};

TEST_P(HeartbeatConsumer, ATimeoutSendsEmcy8130AndReactsPer6007) {
  const std::int16_t option = GetParam();
  settings.profile.sync_watchdog = false;  // the master's SYNC stops too; only 0x1016 acts here
  enable();
  sdo_write({0x6007, 0}, SdoData::of(option));
  // Master node 0x7F, 50 ms.
  EXPECT_THAT(sdo_write({0x1016, 1}, SdoData::of(std::uint32_t{0x007F0032})), ElementsAre(write_ok(0x1016, 1)));
  // A second entry for the same producer is refused.
  EXPECT_THAT(sdo_write({0x1016, 2}, SdoData::of(std::uint32_t{0x007F0064})),
              ElementsAre(abort_frame(0x1016, 2, 0x06040043)));
  EXPECT_THAT(wait(1s), IsEmpty());  // not watching before the first heartbeat
  EXPECT_THAT(receive(frame(0x77F, {0x05})), IsEmpty());
  EXPECT_EQ(drive().counters().foreign, 0u);
  wait(49ms);
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  const Frames lost = wait(1ms);
  EXPECT_THAT(emcys(lost), ElementsAre(0x8130));
  switch (option) {
    case 0: EXPECT_EQ(drive().power_state(), PowerState::operation_enabled); break;
    case 1: EXPECT_EQ(drive().power_state(), PowerState::fault_reaction_active); break;
    case 2: EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled); break;
    default: EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active); break;
  }
  EXPECT_EQ(drive().error_register() & 0x10, 0x10);
  EXPECT_THAT(wait(1s), Not(Contains(frame(0x081, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0}))));
}

INSTANTIATE_TEST_SUITE_P(AbortConnectionOptions, HeartbeatConsumer,
                         ::testing::Values(std::int16_t{0}, std::int16_t{1}, std::int16_t{2}, std::int16_t{3}));

TEST_F(SimDriveRealDrive, TheQuickStopRampBrakesTheMotorThenDisables) {
  settings.profile.quick_stop_deceleration_rad_s2 = 20.0;
  settings.plant.gravity_torque_nm = 0.0;
  settings.plant.damping_nms = 0.0;
  enable();
  rpdo(0x0F, 200);  // 2 N·m
  for (int i = 0; i < 501; ++i) sync();
  const double v0 = drive().plant_state().velocity_rad_s;
  ASSERT_NEAR(v0, 1.0, 0.01);
  rpdo(0x02);  // quick stop
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  int syncs = 0;
  while (drive().power_state() == PowerState::quick_stop_active && syncs < 1000) {
    sync();
    ++syncs;
    EXPECT_LE(drive().applied_torque_permille(), 0);  // braking, never driving
  }
  // 1 rad/s at 20 rad/s²: 50 ms, plus the velocity loop's lag (20 / (200 / 1) = 0.1 rad/s)
  // settling within a few of its 5 ms time constants; and the motor has stopped.
  EXPECT_GE(syncs, 50);
  EXPECT_LE(syncs, 65);
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
  EXPECT_LT(std::abs(drive().plant_state().velocity_rad_s), 0.05);
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(SimDriveRealDrive, QuickStopOption6HoldsInQuickStopActiveAndReEnables) {
  settings.profile.quick_stop_deceleration_rad_s2 = 50.0;
  enable();
  sdo_write({0x605A, 0}, SdoData::of(std::int16_t{6}));
  rpdo(0x02);
  for (int i = 0; i < 200; ++i) sync();
  EXPECT_EQ(drive().power_state(), PowerState::quick_stop_active);
  // Holding is no transition to time out: nothing is pending without SYNC.
  EXPECT_EQ(drive().next_deadline(), SimDrive::Time::max());
  rpdo(0x0F);  // transition 16
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
}

TEST_F(SimDriveRealDrive, QuickStopOption0DisablesAtOnce) {
  enable();
  sdo_write({0x605A, 0}, SdoData::of(std::int16_t{0}));
  rpdo(0x02);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::switch_on_disabled);
}

TEST_F(SimDriveRealDrive, MaxTorqueLimitsTheAppliedTorqueAndSetsBit11) {
  settings.profile.max_torque_permille = 300;
  enable();
  rpdo(0x0F, 1000);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 300);
  EXPECT_EQ(drive().statusword() & 0x0800, 0x0800);
  sdo_write({0x6072, 0}, SdoData::of(std::uint16_t{2000}));
  rpdo(0x0F, -1000);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), -1000);
  EXPECT_EQ(drive().statusword() & 0x0800, 0);
}

TEST_F(SimDriveRealDrive, RatedTorqueIsZeroUntilWritten) {
  settings.profile.rated_torque_written_by_master = true;
  power_on();
  EXPECT_EQ(read_u32(can::cia402::kMotorRatedTorque), 0u);
  EXPECT_THAT(sdo_write(can::cia402::kMotorRatedTorque, SdoData::of(std::uint32_t{0})),
              ElementsAre(abort_frame(0x6076, 0, 0x06090030)));
  EXPECT_THAT(sdo_write(can::cia402::kMotorRatedTorque, SdoData::of(std::uint32_t{2500})),
              ElementsAre(write_ok(0x6076, 0)));
  EXPECT_EQ(read_u32(can::cia402::kMotorRatedTorque), 2500u);
  nmt(can::NmtCommand::reset_communication);
  EXPECT_EQ(read_u32(can::cia402::kMotorRatedTorque), 2500u);  // an application object
  nmt(can::NmtCommand::reset_node);
  EXPECT_EQ(read_u32(can::cia402::kMotorRatedTorque), 0u);
}

TEST_F(SimDriveRealDrive, IdentityDeviceTypeAndSupportedModesAreConfigured) {
  settings.profile.device_type = 0x00000191;  // CiA 401: not a drive
  settings.profile.vendor_id = 0x12345678;
  settings.profile.product_code = 0x9ABC;
  settings.profile.supported_drive_modes = (1u << 7) | (1u << 9);
  power_on();
  EXPECT_EQ(read_u32({0x1000, 0}), 0x191u);
  EXPECT_EQ(read_u32({0x1018, 1}), 0x12345678u);
  EXPECT_EQ(read_u32({0x1018, 2}), 0x9ABCu);
  EXPECT_EQ(read_u32({0x6502, 0}), 0x280u);
  // CSP (8) is accepted now, but the drive enables only in CST.
  EXPECT_THAT(sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{8})), ElementsAre(write_ok(0x6060, 0)));
  sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{0x06}));
  sdo_write(can::cia402::kControlword, SdoData::of(std::uint16_t{0x0F}));
  EXPECT_EQ(drive().power_state(), PowerState::switched_on);
}

TEST_F(SimDriveRealDrive, SyncWithACounterOnce1019IsSet) {
  power_on();
  EXPECT_THAT(sdo_write({0x1019, 0}, SdoData::of(std::uint8_t{1})), ElementsAre(abort_frame(0x1019, 0, 0x06090030)));
  EXPECT_THAT(sdo_write({0x1019, 0}, SdoData::of(std::uint8_t{16})), ElementsAre(write_ok(0x1019, 0)));
  nmt(can::NmtCommand::start);
  now += period();
  EXPECT_THAT(receive(frame(0x080, {0x01})), Not(IsEmpty()));  // TPDOs
  EXPECT_THAT(receive(frame(0x080, {})), IsEmpty());
  EXPECT_EQ(drive().counters().sync_malformed, 1u);
  // Only while 0x1006 is 0.
  nmt(can::NmtCommand::enter_pre_operational);
  sdo_write({0x1006, 0}, SdoData::of(std::uint32_t{1000}));
  EXPECT_THAT(sdo_write({0x1019, 0}, SdoData::of(std::uint8_t{0})), ElementsAre(abort_frame(0x1019, 0, 0x08000022)));
  // Reset communication restores both.
  nmt(can::NmtCommand::reset_communication);
  EXPECT_EQ(read_u32({0x1019, 0}) & 0xFF, 0u);
  EXPECT_EQ(read_u32({0x1006, 0}), 0u);
}

TEST_F(SimDriveRealDrive, AsShippedStillEnablesOnceConfiguredLikeARealMasterWould) {
  settings.profile = DriveProfile::as_shipped();
  power_on();
  sdo_write(can::cia402::kMotorRatedTorque, SdoData::of(std::uint32_t{10000}));
  sdo_write({0x1006, 0}, SdoData::of(std::uint32_t{1000}));
  sdo_write({0x60C2, 1}, SdoData::of(std::uint8_t{1}));
  sdo_write({0x60C2, 2}, SdoData::of(std::int8_t{-3}));
  // RPDO1 as shipped carries only the controlword: map the target torque too, every SYNC.
  sdo_write({0x1400, 1}, SdoData::of(std::uint32_t{0x80000201}));
  sdo_write({0x1600, 0}, SdoData::of(std::uint8_t{0}));
  sdo_write({0x1600, 2}, SdoData::of(std::uint32_t{0x60710010}));
  sdo_write({0x1600, 0}, SdoData::of(std::uint8_t{2}));
  sdo_write({0x1400, 2}, SdoData::of(std::uint8_t{1}));
  EXPECT_THAT(sdo_write({0x1400, 1}, SdoData::of(std::uint32_t{0x201})), ElementsAre(write_ok(0x1400, 1)));
  sdo_write(can::cia402::kModesOfOperation, SdoData::of(std::int8_t{10}));
  wait(500ms);
  EXPECT_EQ(mode_display(), 10);
  nmt(can::NmtCommand::start);
  for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
    rpdo(cw, 0);
    sync();
  }
  rpdo(0x0F, 100);
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
  EXPECT_EQ(drive().statusword() & 0x1000, 0x1000);
  EXPECT_EQ(drive().applied_torque_permille(), 100);
}

}  // namespace
}  // namespace jointd::simdrive::test
