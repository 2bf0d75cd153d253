// Several CAN buses in jointd's config: `can.buses`, each joint's `drive.bus`, node-IDs
// unique per bus, the one-bus form every existing config has, and each refusal with its place.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/daemon_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

constexpr const char* kTwoBuses =
    "  buses:\n"
    "    - {name: left, interface: vcan0}\n"
    "    - {name: right, interface: vcan1, bitrate_bit_s: 500000, sync_counter_overflow: 10, virtual: true}\n";

std::string joint(int node_id, const std::string& bus) {
  return "  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
         "    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}\n"
         "    limits: {max_torque_nm: 10.0}\n"
         "    drive:\n      node_id: " +
         std::to_string(node_id) + "\n      increments_per_revolution: 4096\n" +
         (bus.empty() ? "" : "      bus: " + bus + "\n");
}

std::string config(const std::string& can, const std::string& joints) {
  return "controller: combined\ncontrol_period_s: 0.001\nbackend: can\ncan:\n" + can + "joints:\n" + joints;
}

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "buses.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "buses.yaml"); }

TEST(BusesConfig, WithoutTheListTheCanBlockIsTheOnlyBusNamedAfterItsInterface) {
  const DaemonConfig c =
      load(config("  interface: vcan0\n  bitrate_bit_s: 800000\n  sync_counter_overflow: 5\n", joint(1, "")));
  ASSERT_EQ(c.can.buses.size(), 1u);
  EXPECT_EQ(c.can.buses[0].name, "vcan0");
  EXPECT_EQ(c.can.buses[0].interface, "vcan0");
  EXPECT_EQ(c.can.buses[0].bitrate_bit_s, 800e3);
  EXPECT_EQ(c.can.buses[0].sync_counter_overflow, 5);
  EXPECT_FALSE(c.can.buses[0].is_virtual);  // a real bus unless said otherwise
  EXPECT_EQ(c.joints[0].drive.bus, 0u);
  EXPECT_EQ(load(config("  interface: vcan0\n", joint(1, "") + joint(2, ""))).joints[1].drive.bus, 0u);
}

TEST(BusesConfig, OneBusTakesVirtualAndAMatchingDriveBus) {
  const DaemonConfig c = load(config("  interface: vcan0\n  virtual: true\n", joint(1, "vcan0")));
  EXPECT_TRUE(c.can.buses[0].is_virtual);
  EXPECT_EQ(c.joints[0].drive.bus, 0u);
}

TEST(BusesConfig, ReadsEveryBusKeyAndEachJointsBus) {
  const DaemonConfig c = load(config(kTwoBuses, joint(1, "right") + joint(1, "left") + joint(2, "right")));
  ASSERT_EQ(c.can.buses.size(), 2u);
  const CanBusSettings& left = c.can.buses[0];
  EXPECT_EQ(left.name, "left");
  EXPECT_EQ(left.interface, "vcan0");
  EXPECT_EQ(left.bitrate_bit_s, 1e6);
  EXPECT_FALSE(left.sync_counter_overflow);
  EXPECT_FALSE(left.is_virtual);
  const CanBusSettings& right = c.can.buses[1];
  EXPECT_EQ(right.name, "right");
  EXPECT_EQ(right.interface, "vcan1");
  EXPECT_EQ(right.bitrate_bit_s, 500e3);
  EXPECT_EQ(right.sync_counter_overflow, 10);
  EXPECT_TRUE(right.is_virtual);
  // Node-ID 1 twice: unique per bus, not across buses.
  EXPECT_EQ(c.joints[0].drive.bus, 1u);
  EXPECT_EQ(c.joints[1].drive.bus, 0u);
  EXPECT_EQ(c.joints[2].drive.bus, 1u);
  EXPECT_EQ(c.joints[1].drive.setup.node.value(), 1);
}

TEST(BusesConfig, WithSeveralBusesEachDriveNamesItsBus) {
  EXPECT_THAT(error_of(config(kTwoBuses, joint(1, "left") + joint(2, ""))),
              HasSubstr("buses.yaml:22:7: joints[1].drive.bus: missing; allowed: left, right"));
}

TEST(BusesConfig, AnUnknownBusIsRefusedWithTheNamesAndAGuess) {
  EXPECT_THAT(error_of(config(kTwoBuses, joint(1, "lefft") + joint(2, "right"))),
              HasSubstr("joints[0].drive.bus: value 'lefft' is not allowed; allowed: one of left, right; did you "
                        "mean 'left'?"));
  EXPECT_THAT(error_of(config("  interface: vcan0\n", joint(1, "vcan1"))),
              HasSubstr("joints[0].drive.bus: value 'vcan1' is not allowed; allowed: one of vcan0"));
}

TEST(BusesConfig, TheBusKeysAtTheCanLevelAreRefusedWithTheList) {
  for (const std::string key :
       {"interface: vcan2", "bitrate_bit_s: 500000", "sync_counter_overflow: 0", "virtual: true"}) {
    const std::string name = key.substr(0, key.find(':'));
    EXPECT_THAT(error_of(config("  " + key + "\n" + kTwoBuses, joint(1, "left") + joint(2, "right"))),
                HasSubstr("buses.yaml:5:3: can." + name + ": with can.buses each bus has its own " + name +
                          "; allowed: put it in the buses' entries"))
        << key;
  }
}

TEST(BusesConfig, NodeIdsAreUniquePerBus) {
  EXPECT_THAT(error_of(config(kTwoBuses, joint(1, "left") + joint(1, "left") + joint(2, "right"))),
              HasSubstr("joints[1].drive: node_id 1 is already the drive of joint 'joint0' (joints[0]) on bus left; "
                        "allowed: one joint per drive"));
}

TEST(BusesConfig, TheMasterNodeIdIsRefusedOnEveryBus) {
  EXPECT_THAT(error_of(config(std::string(kTwoBuses) + "  master_node_id: 5\n", joint(1, "left") + joint(5, "right"))),
              HasSubstr("joints[1].drive: node_id 5 is jointd's own (can.master_node_id"));
}

TEST(BusesConfig, NamesAndInterfacesAreUnique) {
  EXPECT_THAT(error_of(config("  buses:\n    - {name: a, interface: vcan0}\n    - {name: a, interface: vcan1}\n",
                              joint(1, "a"))),
              HasSubstr("buses.yaml:7:8: can.buses[1].name: duplicate bus name 'a'; allowed: a name no other bus has"));
  EXPECT_THAT(
      error_of(config("  buses:\n    - {name: a, interface: vcan0}\n    - {name: b, interface: vcan0}\n",
                      joint(1, "a") + joint(1, "b"))),
      HasSubstr("can.buses[1].interface: interface 'vcan0' is already bus 'a's; allowed: one bus per interface"));
}

TEST(BusesConfig, EntryRefusals) {
  const std::string joints = joint(1, "left");
  EXPECT_THAT(error_of(config("  buses: []\n", joints)), HasSubstr("can.buses: expected 1 to 8 buses, got 0"));
  EXPECT_THAT(
      error_of(config("  buses:\n    - {name: 'le ft', interface: vcan0}\n", joints)),
      HasSubstr("can.buses[0].name: value 'le ft' is not a bus name; allowed: 1 to 15 letters, digits, '_' or '-'"));
  EXPECT_THAT(error_of(config("  buses:\n    - {interface: vcan0}\n", joints)),
              HasSubstr("can.buses[0]: missing required key 'name'"));
  EXPECT_THAT(error_of(config("  buses:\n    - {name: left, interface: 'a/b'}\n", joints)),
              HasSubstr("can.buses[0].interface: value 'a/b' is not an interface name"));
  EXPECT_THAT(error_of(config("  buses:\n    - {name: left, interface: vcan0, sync_counter_overflow: 1}\n", joints)),
              HasSubstr("can.buses[0].sync_counter_overflow: value 1 is reserved"));
  EXPECT_THAT(error_of(config("  buses:\n    - {name: left, interface: vcan0, bitrate: 5}\n", joints)),
              HasSubstr("can.buses[0].bitrate: unknown key 'bitrate'"));
  EXPECT_THAT(error_of(config("  buses:\n    - {name: left, interface: vcan0, virtual: maybe}\n", joints)),
              HasSubstr("can.buses[0].virtual: expected true or false, got 'maybe'"));
}

TEST(BusesConfig, ABusWithoutJointsIsRefused) {
  EXPECT_THAT(error_of(config(kTwoBuses, joint(1, "left"))),
              HasSubstr("buses.yaml:7:7: can.buses[1]: no joint's drive.bus is 'right'; allowed: a bus with at least "
                        "one drive (or remove it)"));
}

std::string joints_on(const std::string& bus, int count, const std::string& mapping = "") {
  std::string out;
  for (int n = 1; n <= count; ++n) out += joint(n, bus) + (mapping.empty() ? "" : "      mapping: " + mapping + "\n");
  return out;
}

TEST(BusTimingAtLoad, OneDriveOnARealBusIsANoteWithTheFigures) {
  const DaemonConfig c = load(config("  interface: can0\n", joints_on("", 1)));
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_THAT(c.notes[0], HasSubstr("bus can0: 1 drive at 1000 Hz"));
  EXPECT_TRUE(c.warnings.empty());
}

TEST(BusTimingAtLoad, TwoDefaultMappedDrivesAreAWarning) {
  const DaemonConfig c = load(config("  interface: can0\n", joints_on("", 2)));
  EXPECT_TRUE(c.notes.empty());
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_THAT(c.warnings[0], HasSubstr("bus can0: 2 drives at 1000 Hz"));
}

TEST(BusTimingAtLoad, ThreeDefaultMappedDrivesOnARealBusAreRefusedAtTheCanKey) {
  EXPECT_THAT(error_of(config("  interface: can0\n", joints_on("", 3))),
              HasSubstr("buses.yaml:4:1: can: bus can0: 3 drives at 1000 Hz"));
  EXPECT_THAT(error_of(config("  interface: can0\n", joints_on("", 3))), HasSubstr("refused"));
}

TEST(BusTimingAtLoad, OnAVirtualBusARefusalIsANote) {
  const DaemonConfig c = load(config("  interface: vcan0\n  virtual: true\n", joints_on("", 3)));
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_THAT(c.notes[0], HasSubstr("virtual bus, not enforced: a real bus at this bitrate would refuse it: bus vcan0: "
                                    "3 drives at 1000 Hz"));
  EXPECT_TRUE(c.warnings.empty());
  const DaemonConfig one = load(config("  interface: vcan0\n  virtual: true\n", joints_on("", 1)));
  ASSERT_EQ(one.notes.size(), 1u);
  EXPECT_THAT(one.notes[0], HasSubstr("virtual bus, not enforced: bus vcan0: 1 drive"));
}

TEST(BusTimingAtLoad, EachBusIsCheckedOnItsOwnAndARefusalNamesItsEntry) {
  const DaemonConfig c = load(config(kTwoBuses, joints_on("left", 1) + joints_on("right", 3)));
  ASSERT_EQ(c.notes.size(), 2u);  // right is virtual
  EXPECT_THAT(c.notes[0], HasSubstr("bus left: 1 drive"));
  EXPECT_THAT(c.notes[1],
              HasSubstr("virtual bus, not enforced: a real bus at this bitrate would refuse it: bus right"));
  EXPECT_THAT(error_of(config(kTwoBuses, joints_on("left", 3) + joints_on("right", 1))),
              HasSubstr("buses.yaml:6:7: can.buses[0]: bus left: 3 drives at 1000 Hz"));
}

TEST(MappingByName, CompactAndDefaultSelectTheDocumentedMappings) {
  const DaemonConfig c = load(config("  interface: can0\n", joints_on("", 3, "compact")));
  for (const DaemonJoint& j : c.joints) EXPECT_EQ(j.drive.setup.mapping, can::compact_mapping(j.drive.setup.node));
  EXPECT_TRUE(c.warnings.empty());  // three compact drives fit a 1 Mbit/s bus at 1 kHz under 70 %
  const DaemonConfig d = load(config("  interface: can0\n", joints_on("", 1, "default")));
  EXPECT_EQ(d.joints[0].drive.setup.mapping, can::default_mapping(d.joints[0].drive.setup.node));
  EXPECT_THAT(error_of(config("  interface: can0\n", joints_on("", 1, "compakt"))),
              HasSubstr("joints[0].drive.mapping: value 'compakt' is not allowed; allowed: one of default, compact; "
                        "did you mean 'compact'?"));
}

}  // namespace
}  // namespace jointd
