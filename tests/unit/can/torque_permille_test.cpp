// can::DriveUnits' torque conversion on its own: per mille of the rated torque (0x6076) both
// ways, rounding to the nearest per mille, the limit and i16 saturation, non-finite commands.
// The master-against-drive tests notice an off-by-one only through a whole CAN round trip.
#include "hal/can/drive_units.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace jointd::can {
namespace {

// A drive with a 10 N·m rated torque (0x6076 = 10000 mN·m): 1 ‰ is 0.01 N·m.
DriveUnits ten_nm_drive() {
  DriveUnits u;
  u.rated_torque_nm = 10.0;
  return u;
}

constexpr double kNoLimit = 1e9;

TEST(TorquePermille, ActualTorqueIsPerMilleOfTheRatedTorque) {
  const DriveUnits u = ten_nm_drive();
  EXPECT_DOUBLE_EQ(u.torque_nm(0), 0.0);
  EXPECT_DOUBLE_EQ(u.torque_nm(1), 0.01);
  EXPECT_DOUBLE_EQ(u.torque_nm(-1), -0.01);
  EXPECT_DOUBLE_EQ(u.torque_nm(1000), 10.0);  // 1000 ‰ is the rated torque itself
  EXPECT_DOUBLE_EQ(u.torque_nm(123), 1.23);
  EXPECT_DOUBLE_EQ(u.torque_nm(std::numeric_limits<std::int16_t>::max()), 327.67);
  EXPECT_DOUBLE_EQ(u.torque_nm(std::numeric_limits<std::int16_t>::min()), -327.68);
  DriveUnits half;
  half.rated_torque_nm = 0.5;
  EXPECT_DOUBLE_EQ(half.torque_nm(1000), 0.5);
  EXPECT_DOUBLE_EQ(half.torque_nm(2), 0.001);
}

TEST(TorquePermille, CommandIsRoundedToTheNearestPerMille) {
  const DriveUnits u = ten_nm_drive();
  EXPECT_EQ(u.torque_permille(0.0, kNoLimit), 0);
  EXPECT_EQ(u.torque_permille(10.0, kNoLimit), 1000);
  EXPECT_EQ(u.torque_permille(-10.0, kNoLimit), -1000);
  EXPECT_EQ(u.torque_permille(1.234, kNoLimit), 123);
  EXPECT_EQ(u.torque_permille(1.236, kNoLimit), 124);
  EXPECT_EQ(u.torque_permille(-1.236, kNoLimit), -124);
  EXPECT_EQ(u.torque_permille(0.0149, kNoLimit), 1);
  EXPECT_EQ(u.torque_permille(0.0151, kNoLimit), 2);
  EXPECT_EQ(u.torque_permille(0.004, kNoLimit), 0);
  EXPECT_EQ(u.torque_permille(-0.004, kNoLimit), 0);
}

TEST(TorquePermille, ACommandReadBackIsTheSameTorque) {
  const DriveUnits u = ten_nm_drive();
  for (int permille = -2000; permille <= 2000; permille += 7) {
    const auto p = static_cast<std::int16_t>(permille);
    EXPECT_EQ(u.torque_permille(u.torque_nm(p), kNoLimit), p);
  }
}

TEST(TorquePermille, CommandIsSaturatedToTheLimitAndTheI16Range) {
  const DriveUnits u = ten_nm_drive();
  EXPECT_EQ(u.torque_permille(5.0, 2.5), 250);
  EXPECT_EQ(u.torque_permille(-5.0, 2.5), -250);
  EXPECT_EQ(u.torque_permille(2.5, 2.5), 250);
  EXPECT_EQ(u.torque_permille(1e6, kNoLimit), std::numeric_limits<std::int16_t>::max());
  EXPECT_EQ(u.torque_permille(-1e6, kNoLimit), std::numeric_limits<std::int16_t>::min());
}

TEST(TorquePermille, ANonFiniteCommandIsZero) {
  const DriveUnits u = ten_nm_drive();
  EXPECT_EQ(u.torque_permille(std::numeric_limits<double>::quiet_NaN(), kNoLimit), 0);
  EXPECT_EQ(u.torque_permille(std::numeric_limits<double>::infinity(), kNoLimit), 0);
  EXPECT_EQ(u.torque_permille(-std::numeric_limits<double>::infinity(), kNoLimit), 0);
}

}  // namespace
}  // namespace jointd::can
