// The master's unit conversions, each both ways: gear, direction, offset, velocity units, ‰.
#include "hal/can/drive_units.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace jointd::can {
namespace {

constexpr double kPi = std::numbers::pi;

DriveUnits geared() {
  DriveUnits u;
  u.increments_per_revolution = 4096.0;
  u.rated_torque_nm = 2.0;
  u.gear_ratio = 50.0;
  u.direction = -1;
  u.position_offset_inc = 1000;
  return u;
}

TEST(DriveUnits, DefaultsAreTheSimulatedDrives) {
  const DriveUnits u{1048576.0, 10.0};
  EXPECT_DOUBLE_EQ(u.position_rad(1048576), 2 * kPi);
  EXPECT_DOUBLE_EQ(u.velocity_rad_s(524288), kPi);  // increments per second
  EXPECT_DOUBLE_EQ(u.torque_nm(123), 1.23);
  EXPECT_EQ(u.torque_permille(1.234, 5.0), 123);
}

TEST(DriveUnits, PositionThroughGearDirectionAndOffset) {
  const DriveUnits u = geared();
  // One motor turn forward from the offset is 1/50 joint turn backward.
  EXPECT_NEAR(u.position_rad(1000 + 4096), -2 * kPi / 50.0, 1e-15);
  EXPECT_DOUBLE_EQ(u.position_rad(1000), 0.0);
  EXPECT_EQ(u.position_increments(-2 * kPi / 50.0), 1000 + 4096);
  EXPECT_EQ(u.position_increments(0.0), 1000);
  for (double theta : {-1.3, -0.01, 0.0, 0.5, 2.0})
    EXPECT_NEAR(u.position_rad(u.position_increments(theta)), theta, 2 * kPi / (4096 * 50.0));
}

TEST(DriveUnits, PositionAcrossTheI32WrapOfTheCounter) {
  DriveUnits u;
  u.increments_per_revolution = 1 << 20;
  u.position_offset_inc = 0x7FFFFF00;  // a drive parked near the top of its counter
  // 0x100 increments past the offset, the counter has wrapped to negative: still a small angle.
  const std::int32_t wrapped = static_cast<std::int32_t>(0x80000000u);
  EXPECT_NEAR(u.position_rad(wrapped), 0x100 * 2 * kPi / (1 << 20), 1e-12);
  EXPECT_EQ(u.position_increments(0x100 * 2 * kPi / (1 << 20)), wrapped);
  // Below the offset: no wrap, a negative angle.
  EXPECT_NEAR(u.position_rad(0x7FFFFE00), -0x100 * 2 * kPi / (1 << 20), 1e-12);
}

TEST(DriveUnits, VelocityIncrementsPerSecondThroughGearAndDirection) {
  const DriveUnits u = geared();
  EXPECT_NEAR(u.velocity_rad_s(4096), -2 * kPi / 50.0, 1e-15);
  EXPECT_EQ(u.velocity_raw(-2 * kPi / 50.0), 4096);
  EXPECT_EQ(u.velocity_raw(1e30), std::numeric_limits<std::int32_t>::min());  // saturates (direction −1)
}

TEST(DriveUnits, VelocityInRpmAndItsPowersOfTen) {
  DriveUnits u;
  u.gear_ratio = 10.0;
  u.velocity_unit_rad_s = *velocity_unit_rad_s(kVelocityRpm, u.increments_per_revolution);
  EXPECT_NEAR(u.velocity_rad_s(600), 2 * kPi, 1e-12);  // 600 rpm at the motor, 60 rpm at the joint
  EXPECT_EQ(u.velocity_raw(2 * kPi), 600);
  u.velocity_unit_rad_s = *velocity_unit_rad_s(0xFDB44700u, u.increments_per_revolution);  // 0.001 rpm
  EXPECT_NEAR(u.velocity_rad_s(600'000), 2 * kPi, 1e-12);
  EXPECT_EQ(u.velocity_raw(2 * kPi), 600'000);
  EXPECT_NEAR(*velocity_unit_rad_s(0x00B40300u, 1.0), 2 * kPi, 1e-15);         // rev/s
  EXPECT_NEAR(*velocity_unit_rad_s(0x09B40300u, 1.0), 2 * kPi * 1e9, 1e-3);    // 10^9 rev/s
  EXPECT_NEAR(*velocity_unit_rad_s(0xF7B40300u, 1.0), 2 * kPi * 1e-9, 1e-21);  // 10^-9 rev/s
  EXPECT_NEAR(*velocity_unit_rad_s(kVelocityIncrementsPerSecond, 4096.0), 2 * kPi / 4096.0, 1e-18);
}

TEST(DriveUnits, UnknownVelocityCodesAreRefused) {
  EXPECT_FALSE(velocity_unit_rad_s(0x00000000u, 4096.0));  // a drive that ships with 0
  EXPECT_FALSE(velocity_unit_rad_s(0x00014700u, 4096.0));  // metres per minute: not an angle
  EXPECT_FALSE(velocity_unit_rad_s(0x00B44800u, 4096.0));  // a time unit jointd does not know
  EXPECT_FALSE(velocity_unit_rad_s(0x0AB44700u, 4096.0));  // 10^10
  EXPECT_FALSE(velocity_unit_rad_s(0xF6B44700u, 4096.0));  // 10^-10
  EXPECT_FALSE(velocity_unit_rad_s(0x00B44701u, 4096.0));  // reserved byte set
}

TEST(DriveUnits, TorqueThroughGearAndDirection) {
  const DriveUnits u = geared();              // 2 N·m rated at the motor, ×50, reversed
  EXPECT_DOUBLE_EQ(u.torque_nm(100), -10.0);  // 10 % of 2 N·m × 50, reversed
  EXPECT_EQ(u.torque_permille(-10.0, 100.0), 100);
  EXPECT_EQ(u.torque_permille(10.0, 100.0), -100);
  EXPECT_EQ(u.torque_permille(200.0, 50.0), -500);  // the limit is at the joint
  EXPECT_EQ(u.torque_permille(1e9, 1e12), std::numeric_limits<std::int16_t>::min());
  EXPECT_EQ(u.torque_permille(std::nan(""), 50.0), 0);
  for (int p : {-32768, -1, 0, 1, 999, 32767})
    EXPECT_EQ(u.torque_permille(u.torque_nm(static_cast<std::int16_t>(p)), 1e9), p);
}

}  // namespace
}  // namespace jointd::can
