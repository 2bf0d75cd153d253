// Whatever arrives, the drive neither crashes nor applies a torque nobody commanded: frames of
// every COB-ID and length, and a random stream of them, while operation is enabled.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using ::testing::IsEmpty;

class MalformedInput : public ::testing::Test, protected DriveHarness {};

TEST_F(MalformedInput, RpdoWithWrongDlcIsIgnoredAndCounted) {
  enable();
  rpdo(0x0F, 100);
  sync();
  for (const std::uint8_t dlc : std::initializer_list<std::uint8_t>{0, 1, 2, 3, 5, 8}) {
    Frame f = can::pack_pdo(can::default_rpdo1(kNode), {.controlword = 0x0F, .target_torque_permille = 900});
    f.dlc = dlc;
    receive(f);
    sync();
    EXPECT_EQ(drive().applied_torque_permille(), 100) << int{dlc};
  }
  EXPECT_EQ(drive().counters().rpdo_wrong_dlc, 6u);
  // A short RPDO carrying only a controlword must not change the state either.
  receive(frame(0x201, {0x00, 0x00}));
  sync();
  EXPECT_EQ(drive().power_state(), PowerState::operation_enabled);
}

TEST_F(MalformedInput, UnknownCobIdsAreIgnored) {
  enable();
  for (const std::uint16_t id : std::initializer_list<std::uint16_t>{0x001, 0x07F, 0x081, 0x181, 0x202, 0x281, 0x301,
                                                                     0x581, 0x602, 0x701, 0x7FF}) {
    EXPECT_THAT(receive(frame(id, {0x0F, 0x00, 0xE8, 0x03, 0, 0, 0, 0})), IsEmpty()) << id;
  }
  EXPECT_EQ(drive().counters().foreign, 11u);
  sync();
  EXPECT_EQ(drive().applied_torque_permille(), 0);
}

TEST_F(MalformedInput, MalformedNmtAndSyncAreIgnoredAndCounted) {
  power_on();
  EXPECT_THAT(receive(frame(0x000, {0x01})), IsEmpty());              // too short
  EXPECT_THAT(receive(frame(0x000, {0x01, 0x01, 0x00})), IsEmpty());  // too long
  EXPECT_THAT(receive(frame(0x000, {0x03, 0x01})), IsEmpty());        // unknown command
  EXPECT_THAT(receive(frame(0x000, {0x01, 0x80})), IsEmpty());        // node-ID 128
  EXPECT_EQ(drive().nmt_state(), can::NmtState::pre_operational);
  EXPECT_EQ(drive().counters().nmt_malformed, 4u);

  nmt(can::NmtCommand::start);
  EXPECT_THAT(receive(frame(0x080, {0x01})), IsEmpty());  // a SYNC counter nobody configured
  EXPECT_EQ(drive().counters().sync_malformed, 1u);
}

TEST_F(MalformedInput, ARandomStreamNeverAppliesTorqueThatWasNotCommanded) {
  std::mt19937 random(402);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 8);
  const std::uint16_t ids[] = {0x000, 0x080, 0x201, 0x601, 0x202, 0x181};
  for (int run = 0; run < 20; ++run) {
    enable();
    rpdo(0x0F, 250);  // the one torque the master commands
    sync();
    for (int i = 0; i < 500; ++i) {
      Frame f{.cob_id = ids[static_cast<std::size_t>(byte(random)) % std::size(ids)],
              .dlc = static_cast<std::uint8_t>(length(random))};
      for (std::uint8_t b = 0; b < f.dlc; ++b) f.data[b] = static_cast<std::uint8_t>(byte(random));
      const bool valid_rpdo = f.cob_id == 0x201 && f.dlc == 4;
      if (valid_rpdo)
        f = can::pack_pdo(can::default_rpdo1(kNode),
                          {.controlword = 0x0F, .target_torque_permille = 250});  // the master's, unchanged
      receive(f);
      if (byte(random) < 64) wait(1ms);
      const std::int16_t applied = drive().applied_torque_permille();
      ASSERT_TRUE(applied == 0 || applied == 250) << applied;
      if (applied != 0) {
        ASSERT_EQ(drive().power_state(), PowerState::operation_enabled);
      }
    }
  }
}

}  // namespace
}  // namespace jointd::simdrive::test
