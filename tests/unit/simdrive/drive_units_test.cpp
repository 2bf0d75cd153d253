// Unit conversions between the plant and the CiA 402 objects, alone and in the TPDOs.

#include "hal/simdrive/drive_units.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

constexpr std::uint32_t k20Bit = 1u << 20;
constexpr double kPi = std::numbers::pi;

TEST(DriveUnits, PositionIsRoundedIncrements) {
  EXPECT_EQ(position_increments(0.0, k20Bit), 0);
  EXPECT_EQ(position_increments(2 * kPi, k20Bit), 1 << 20);
  EXPECT_EQ(position_increments(-kPi / 2, k20Bit), -(1 << 18));
  EXPECT_EQ(position_increments(1.0, k20Bit), 166886);            // 2^20 / 2π = 166886.05
  EXPECT_EQ(position_increments(2 * kPi * 0.6 / 1000, 1000), 1);  // 0.6 increments round up
  EXPECT_EQ(position_increments(2 * kPi * 0.4 / 1000, 1000), 0);
}

TEST(DriveUnits, PositionWrapsLikeAMultiTurnCounter) {
  // 2048 turns of 2^20 increments are 2^31: one past the i32 maximum.
  EXPECT_EQ(position_increments(2 * kPi * 2048, k20Bit), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(position_increments(-2 * kPi * 2048, k20Bit), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(position_increments(2 * kPi * 4096, k20Bit), 0);
  EXPECT_EQ(position_increments(2 * kPi * (4096 + 1), k20Bit), 1 << 20);
}

TEST(DriveUnits, VelocityIsRoundedIncrementsPerSecondAndSaturates) {
  EXPECT_EQ(velocity_increments_s(2 * kPi, k20Bit), 1 << 20);
  EXPECT_EQ(velocity_increments_s(-1.0, k20Bit), -166886);
  EXPECT_EQ(velocity_increments_s(1e9, k20Bit), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(velocity_increments_s(-1e9, k20Bit), std::numeric_limits<std::int32_t>::min());
}

TEST(DriveUnits, TorqueIsPerMilleOfRatedTorque) {
  EXPECT_DOUBLE_EQ(torque_nm(1000, 10000), 10.0);
  EXPECT_DOUBLE_EQ(torque_nm(1, 10000), 0.01);
  EXPECT_DOUBLE_EQ(torque_nm(-3000, 10000), -30.0);  // the paper's fast-move peak
  EXPECT_DOUBLE_EQ(torque_nm(std::numeric_limits<std::int16_t>::max(), 10000), 327.67);
  EXPECT_DOUBLE_EQ(torque_nm(500, 2500), 1.25);
}

class DriveUnitsOnTheBus : public ::testing::Test, protected DriveHarness {};

TEST_F(DriveUnitsOnTheBus, TpdosCarryThePlantStateInObjectUnits) {
  settings.plant = {.inertia_kgm2 = 1.0, .damping_nms = 0.0, .gravity_torque_nm = 0.0};
  settings.initial_position_rad = 1.0;
  power_on();
  nmt(can::NmtCommand::start);
  // 166886 = 0x00028BE6 increments.
  EXPECT_THAT(sync(), ::testing::ElementsAre(frame(0x181, {0x70, 0x02, 0xE6, 0x8B, 0x02, 0x00, 0, 0}),
                                             frame(0x281, {0, 0, 0, 0, 0})));
  EXPECT_THAT(sdo_read(can::cia402::kPositionActual),
              ::testing::ElementsAre(frame(0x581, {0x43, 0x64, 0x60, 0x00, 0xE6, 0x8B, 0x02, 0x00})));
}

TEST_F(DriveUnitsOnTheBus, TargetTorquePerMilleBecomesNewtonMetresOnThePlant) {
  settings.plant = {.inertia_kgm2 = 2.0, .damping_nms = 0.0, .gravity_torque_nm = 0.0};
  settings.rated_torque_mnm = 5000;
  settings.increments_per_revolution = 1000;
  timing.period_s = 0.01;
  timing.sync_timeout_s = 1.0;
  enable();
  rpdo(0x0F, 400);  // 400 ‰ of 5 N·m = 2 N·m on 2 kg·m²: 1 rad/s²
  sync();
  for (int k = 0; k < 100; ++k) sync();  // 1 s
  const Frames last = sync();
  EXPECT_NEAR(drive().plant_state().velocity_rad_s, 1.01, 1e-12);
  // 1.01 rad/s · 1000 / 2π = 160.75 increments/s.
  EXPECT_EQ(process_data(last.at(1)).velocity_actual, 161);
  EXPECT_EQ(process_data(last.at(0)).torque_actual_permille, 400);
}

TEST(VelocityUnit, OnlyRevolutionsPerMinuteOrSecondWithAPowerOfTen) {
  EXPECT_TRUE(valid_velocity_unit(0x00B44700));   // 1 rpm
  EXPECT_TRUE(valid_velocity_unit(0xFDB44700));   // 0.001 rpm
  EXPECT_TRUE(valid_velocity_unit(0x00B40300));   // 1 rev/s
  EXPECT_FALSE(valid_velocity_unit(0x00B54700));  // not revolutions
  EXPECT_FALSE(valid_velocity_unit(0x00B44800));  // not minute or second
  EXPECT_FALSE(valid_velocity_unit(0x00B44701));  // low byte set
  EXPECT_FALSE(valid_velocity_unit(0xF6B44700));  // 10^-10
}

TEST(VelocityUnit, ConvertsRoundsAndSaturates) {
  const double one_rev_s = 2 * std::numbers::pi;
  EXPECT_EQ(velocity_in_unit(one_rev_s, 0x00B44700), 60);
  EXPECT_EQ(velocity_in_unit(one_rev_s, 0xFDB44700), 60000);
  EXPECT_EQ(velocity_in_unit(-one_rev_s, 0x00B40300), -1);
  EXPECT_EQ(velocity_in_unit(one_rev_s, 0x01B44700), 6);  // 10 rpm
  EXPECT_EQ(velocity_in_unit(1e9, 0xF7B44700), std::numeric_limits<std::int32_t>::max());
}

}  // namespace
}  // namespace jointd::simdrive::test
