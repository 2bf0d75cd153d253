// jointd --commission against a scripted drive as it ships, over a socketpair: a drive that
// acknowledges the mapping's writes but answers the read-back with another entry fails the
// commissioning (exit 1), the object named, before any SYNC.
#include "daemon/commission.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "can/scripted_dictionary.hpp"
#include "safety/exit_code.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

TEST(Commission, ADriveThatHoldsAnotherMappingThanWrittenIsExit1NamingTheObject) {
  const can::NodeId node = *can::NodeId::from(1);
  can::test::ScriptedDictionary drive = can::test::ScriptedDictionary::as_shipped(node);
  drive.read_overrides[can::test::ScriptedDictionary::key({0x1A00, 2})] = can::SdoData::of(std::uint32_t{0x60770010});
  can::test::DictionaryBus bus(std::vector{std::move(drive)});

  DaemonConfig config;
  config.backend = Backend::can;
  config.joints.resize(1);
  config.joints[0].name = "shoulder";
  can::Cia402BusSetup setup;
  setup.interface = "pair";
  setup.drives.push_back(config.joints[0].drive.setup);
  setup.boot_timeout = 200ms;
  std::vector<std::unique_ptr<can::Cia402Bus>> buses;
  buses.push_back(std::make_unique<can::Cia402Bus>(setup, can::CanSocket::adopt(bus.master_fd(), "master-end")));
  can::Cia402Arm arm(std::move(buses), {0});

  std::ostringstream out;
  EXPECT_EQ(run_commission(config, arm, out), kExitStartupFailure);
  const std::string text = out.str();
  EXPECT_THAT(text,
              HasSubstr("  device           'AB12' (0x1008); identity (0x1018) vendor-ID 0x0000029C, product code "
                        "0x00001234, revision number absent, serial number absent\n"));
  EXPECT_THAT(text, HasSubstr("  mapping held     TPDO1 0x181 type 1: 0x6041:00/16 0x6077:00/16 0x6077:00/16\n"));
  EXPECT_THAT(text, HasSubstr("  not as written   0x1A00:02 reads 0x60770010 (0x6077:00/16), written 0x60640020 "
                              "(0x6064:00/32)\n"));
  EXPECT_THAT(text, HasSubstr("commissioning failed: node 1 on pair holds another PDO mapping than written: 0x1A00:02 "
                              "reads 0x60770010 (0x6077:00/16), written 0x60640020 (0x6064:00/32)\n"));
  EXPECT_THAT(text, HasSubstr("result: the config cannot drive these drives (nothing was enabled)\n"));
  // No SYNC looked at it: no NMT start was sent.
  const auto lock = bus.lock();
  EXPECT_THAT(bus.drive(0).nmt_commands, ::testing::Not(::testing::Contains(can::NmtCommand::start)));
}

}  // namespace
}  // namespace jointd
