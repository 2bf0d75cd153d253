// The can: and drive: blocks of jointd's config: defaults, every key, hex literals, the mapping,
// and each refusal with its place in the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string config_with(const std::string& drive, const std::string& can = "") {
  return "controller: combined\ncontrol_period_s: 0.001\nbackend: can\n"
         "can:\n  interface: vcan0\n" +
         can +
         "joints:\n"
         "  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
         "    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}\n"
         "    limits: {max_torque_nm: 10.0}\n"
         "    drive:\n      node_id: 3\n      increments_per_revolution: 4096\n" +
         drive;
}

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "can.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "can.yaml"); }

TEST(CanConfig, DefaultsAreDocumented) {
  const DaemonConfig c = load(config_with(""));
  EXPECT_FALSE(c.can.feedback_budget_s);  // not given: derived
  EXPECT_FALSE(c.can.drive_latency_s);    // measured while enabling
  EXPECT_EQ(c.command_delay_ticks(), 1);  // a CiA 402 drive applies an RPDO at the next SYNC
  EXPECT_DOUBLE_EQ(c.can.drive_latency_or_assumed_s(), 0.0002);
  EXPECT_EQ(c.can.master_node_id, 127);
  EXPECT_EQ(c.can.master_heartbeat_ms, 100);
  EXPECT_EQ(c.can.drive_consumer_time_ms, 300);
  EXPECT_DOUBLE_EQ(c.can.mode_switch_timeout_s, 5.0);
  EXPECT_EQ(c.can.sdo_retries, 2);
  EXPECT_EQ(c.can.max_missed_syncs, 3);
  EXPECT_EQ(c.can.max_missed_in_window, 10);
  EXPECT_EQ(c.can.missed_window_syncs, 1000);
  EXPECT_FALSE(c.can.buses.at(0).sync_counter_overflow);
  EXPECT_EQ(c.can.nmt_on_stop, can::NmtOnStop::pre_operational);
  EXPECT_EQ(c.realtime.policy, RealtimePolicy::enforce);
  const can::DriveSetup& d = c.joints[0].drive.setup;
  EXPECT_EQ(d.node.value(), 3);
  EXPECT_EQ(d.increments_per_revolution, 4096.0);
  EXPECT_EQ(d.gear_ratio, 1.0);
  EXPECT_EQ(d.direction, 1);
  EXPECT_EQ(d.velocity_source, can::VelocitySource::read_60a9);
  EXPECT_EQ(d.velocity_unit, can::kVelocityIncrementsPerSecond);
  EXPECT_EQ(d.mapping, can::default_mapping(d.node));
  EXPECT_EQ(d.torque_limit_nm, 10.0);  // from limits.max_torque_nm
  EXPECT_EQ(d.abort_connection, can::AbortConnectionOption::quick_stop);
  EXPECT_TRUE(d.write_max_torque);
  EXPECT_TRUE(d.follows_command_bit);
}

TEST(CanConfig, ReadsEveryCanKey) {
  const DaemonConfig c = load(config_with("",
                                          "  feedback_budget_s: 0.0004\n  drive_latency_s: 0.0001\n"
                                          "  master_node_id: 100\n  master_heartbeat_ms: 50\n"
                                          "  mode_switch_timeout_s: 8\n  sdo_retries: 0\n"
                                          "  sync_counter_overflow: 0\n  nmt_on_stop: stop\n"));
  EXPECT_EQ(c.can.feedback_budget_s, 0.0004);
  EXPECT_EQ(c.can.drive_latency_s, 0.0001);
  EXPECT_EQ(c.can.master_node_id, 100);
  EXPECT_EQ(c.can.drive_consumer_time_ms, 150);  // 3 × the heartbeat when not given
  EXPECT_EQ(c.can.mode_switch_timeout_s, 8.0);
  EXPECT_EQ(c.can.sdo_retries, 0);
  EXPECT_EQ(c.can.buses.at(0).sync_counter_overflow, 0);
  EXPECT_EQ(c.can.nmt_on_stop, can::NmtOnStop::stop);
  EXPECT_EQ(load(config_with("", "  nmt_on_stop: none\n")).can.nmt_on_stop, can::NmtOnStop::none);
}

TEST(CanConfig, ReadsTheMissedSyncBoundsAndRefusesAWindowBoundThatCannotTrip) {
  const DaemonConfig c =
      load(config_with("", "  max_missed_syncs: 5\n  max_missed_in_window: 20\n  missed_window_syncs: 500\n"));
  EXPECT_EQ(c.can.max_missed_syncs, 5);
  EXPECT_EQ(c.can.max_missed_in_window, 20);
  EXPECT_EQ(c.can.missed_window_syncs, 500);
  EXPECT_THAT(error_of(config_with("", "  max_missed_syncs: 0\n")), HasSubstr("can.max_missed_syncs"));
  EXPECT_THAT(error_of(config_with("", "  max_missed_in_window: 100\n  missed_window_syncs: 100\n")),
              HasSubstr("can.max_missed_in_window: value 100 is not below missed_window_syncs (100): the window bound "
                        "could never trip; allowed: 0 to 99"));
}

TEST(CanConfig, RealtimePolicyIsReadAsItsEnum) {
  EXPECT_EQ(load("realtime: {policy: none}\n" + config_with("")).realtime.policy, RealtimePolicy::none);
  EXPECT_EQ(load("realtime: {policy: ignore}\n" + config_with("")).realtime.policy, RealtimePolicy::ignore);
  EXPECT_THAT(error_of("realtime: {policy: ignor}\n" + config_with("")),
              HasSubstr("realtime.policy: value 'ignor' is not allowed; allowed: one of enforce, ignore, none; did you "
                        "mean 'ignore'?"));
}

TEST(CanConfig, RealtimeSpinIsOffByDefaultAndShorterThanHalfThePeriod) {
  EXPECT_EQ(load(config_with("")).realtime.spin_us, 0);
  EXPECT_EQ(load("realtime: {spin_us: 100}\n" + config_with("")).realtime.spin_us, 100);
  EXPECT_THAT(error_of("realtime: {spin_us: -1}\n" + config_with("")),
              HasSubstr("realtime.spin_us: value '-1' is out of range"));
  EXPECT_THAT(error_of("realtime: {spin_us: 501}\n" + config_with("")),
              HasSubstr("realtime.spin_us: value '501' is out of range"));
  // A bus at 4 kHz is refused for its timing: the in-process plant, which has none.
  const std::string sim_at_4_khz =
      "controller: combined\ncontrol_period_s: 0.00025\nbackend: sim\njoints:\n"
      "  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
      "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
      "    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}\n";
  EXPECT_EQ(load("realtime: {spin_us: 124}\n" + sim_at_4_khz).realtime.spin_us, 124);
  EXPECT_THAT(error_of("realtime: {spin_us: 125}\n" + sim_at_4_khz),
              HasSubstr("realtime.spin_us: 125 us is not less than half the control period (125 us); allowed: 0 "
                        "(off) to 124"));
}

TEST(CanConfig, ReadsEveryDriveKeyWithHexLiterals) {
  const DaemonConfig c =
      load(config_with("      gear_ratio: 50\n      direction: -1\n      position_offset_inc: -1000\n"
                       "      velocity_unit: 0xFDB44700\n      rated_torque_mnm: 1500\n"
                       "      expected_vendor_id: 0x0000029C\n      expected_product_code: 0x1234\n"
                       "      follows_command_bit: false\n      quick_stop_option_code: 6\n"
                       "      abort_connection_option: disable_voltage\n      write_max_torque: false\n"));
  const can::DriveSetup& d = c.joints[0].drive.setup;
  EXPECT_EQ(d.gear_ratio, 50.0);
  EXPECT_EQ(d.direction, -1);
  EXPECT_EQ(d.position_offset_inc, -1000);
  EXPECT_EQ(d.velocity_source, can::VelocitySource::configured);
  EXPECT_EQ(d.velocity_unit, 0xFDB44700u);
  EXPECT_EQ(d.rated_torque_mnm, 1500u);
  EXPECT_EQ(d.expected_vendor_id, 0x29Cu);
  EXPECT_EQ(d.expected_product_code, 0x1234u);
  EXPECT_FALSE(d.follows_command_bit);
  EXPECT_EQ(d.quick_stop_option_code, 6);
  EXPECT_EQ(d.abort_connection, can::AbortConnectionOption::disable_voltage);
  EXPECT_FALSE(d.write_max_torque);
}

TEST(CanConfig, VelocityUnitNames) {
  EXPECT_EQ(load(config_with("      velocity_unit: rpm\n")).joints[0].drive.setup.velocity_unit, can::kVelocityRpm);
  const can::DriveSetup inc = load(config_with("      velocity_unit: increments_per_s\n")).joints[0].drive.setup;
  EXPECT_EQ(inc.velocity_source, can::VelocitySource::configured);
  EXPECT_EQ(inc.velocity_unit, can::kVelocityIncrementsPerSecond);
  EXPECT_EQ(load(config_with("      velocity_unit: auto\n")).joints[0].drive.setup.velocity_source,
            can::VelocitySource::read_60a9);
  EXPECT_TRUE(load(config_with("      zero_at_start: true\n")).joints[0].drive.setup.zero_at_start);
}

TEST(CanConfig, AMappingWithEntriesAsNumbersOrMaps) {
  const DaemonConfig c =
      load(config_with("      mapping:\n"
                       "        rpdos:\n"
                       "          - {objects: [0x60400010, 0x60710010]}\n"
                       "        tpdos:\n"
                       "          - cob_id: 0x190\n"
                       "            objects: [0x60410010, {index: 0x6064, sub_index: 0, bits: 32}]\n"));
  const can::PdoMapping& m = c.joints[0].drive.setup.mapping;
  ASSERT_EQ(m.rpdo_count, 1);
  ASSERT_EQ(m.tpdo_count, 1);
  EXPECT_EQ(m.rpdos[0].cob_id, 0x203);  // RPDO1 of node 3 by default
  EXPECT_EQ(m.rpdos[0].transmission_type, 1);
  EXPECT_EQ(m.tpdos[0].cob_id, 0x190);
  ASSERT_EQ(m.tpdos[0].count, 2);
  EXPECT_EQ(m.tpdos[0].objects[1], can::pdo_object::kPositionActual);  // no velocity: estimated
}

TEST(CanConfig, AMappingWithoutStatuswordIsRefusedAtTheMappingKey) {
  const std::string e =
      error_of(config_with("      mapping:\n        rpdos: [{objects: [0x60400010, 0x60710010]}]\n"
                           "        tpdos: [{objects: [0x60640020]}]\n"));
  EXPECT_THAT(e,
              HasSubstr(":14:7: joints[0].drive.mapping: the TPDOs must carry statusword 0x6041 and position actual"));
}

TEST(CanConfig, Refusals) {
  EXPECT_THAT(error_of(config_with("      direction: 0\n")),
              HasSubstr("drive.direction: value '0' is not allowed; allowed: 1 or -1"));
  EXPECT_THAT(error_of(config_with("      velocity_unit: 0x00B44800\n")),
              HasSubstr("drive.velocity_unit: 0x60A9 code 0x00B44800 is not one jointd converts"));
  EXPECT_THAT(error_of(config_with("      velocity_unit: furlongs\n")), HasSubstr("value 'furlongs' is not allowed"));
  EXPECT_THAT(error_of(config_with("      zero_at_start: true\n      position_offset_inc: 5\n")),
              HasSubstr("give either position_offset_inc or zero_at_start: true, not both"));
  EXPECT_THAT(error_of(config_with("      gear_ratio: 0\n")), HasSubstr("drive.gear_ratio: value '0' is out of range"));
  EXPECT_THAT(error_of(config_with("", "  master_node_id: 3\n")),
              HasSubstr("joints[0].drive: node_id 3 is jointd's own (can.master_node_id"));
  EXPECT_THAT(error_of(config_with("", "  master_heartbeat_ms: 100\n  drive_consumer_time_ms: 100\n")),
              HasSubstr("can.drive_consumer_time_ms: value 100 is not above master_heartbeat_ms (100)"));
  EXPECT_THAT(error_of(config_with("", "  master_heartbeat_ms: 0\n  drive_consumer_time_ms: 300\n")),
              HasSubstr("a drive cannot watch a heartbeat jointd does not send"));
  EXPECT_THAT(error_of(config_with("", "  sync_counter_overflow: 1\n")), HasSubstr("value 1 is reserved"));
  EXPECT_THAT(error_of(config_with("      abort_connection_option: explode\n")),
              HasSubstr("allowed: one of none, fault, disable_voltage, quick_stop"));
  EXPECT_THAT(error_of(config_with("      mapping: {rpdos: [{objects: [0x60400010, 0x60710010]}], "
                                   "tpdos: [{objects: [0x60410010, 0x60640020], cob_id: 0x080}]}\n")),
              HasSubstr("cob_id: value '0x080' is out of range"));
}

TEST(CanConfig, TheCommissioningTimersHaveDocumentedDefaults) {
  const DaemonConfig c = load(config_with(""));
  EXPECT_EQ(c.can.heartbeat_producer_ms, 10);  // every drive produces a heartbeat by default
  const can::DriveSetup& d = c.joints[0].drive.setup;
  EXPECT_EQ(d.tpdo_event_timer_ms, 10);
  EXPECT_EQ(d.tpdo_inhibit_time_100us, 0);
  EXPECT_EQ(d.rpdo_deadline_ms, 100);  // 100 periods of 1 ms
  EXPECT_EQ(d.emcy_inhibit_time_100us, 100);
}

TEST(CanConfig, TheCommissioningTimersReachEveryDrive) {
  const DaemonConfig c = load(config_with("",
                                          "  heartbeat_producer_ms: 0\n  tpdo_event_timer_ms: 25\n"
                                          "  tpdo_inhibit_time_100us: 7\n  rpdo_deadline_periods: 0\n"
                                          "  emcy_inhibit_time_100us: 0\n"));
  EXPECT_EQ(c.can.heartbeat_producer_ms, 0);
  const can::DriveSetup& d = c.joints[0].drive.setup;
  EXPECT_EQ(d.tpdo_event_timer_ms, 25);
  EXPECT_EQ(d.tpdo_inhibit_time_100us, 7);
  EXPECT_EQ(d.rpdo_deadline_ms, 0);
  EXPECT_EQ(d.emcy_inhibit_time_100us, 0);
}

TEST(CanConfig, TheRpdoDeadlineIsWholeMillisecondsRoundedUpFromItsPeriods) {
  std::string at_2500us = config_with("", "  rpdo_deadline_periods: 3\n");
  at_2500us.replace(at_2500us.find("0.001"), 5, "0.0025");
  EXPECT_EQ(load(at_2500us).joints[0].drive.setup.rpdo_deadline_ms, 8);  // 7.5 ms
  EXPECT_EQ(load(config_with("", "  rpdo_deadline_periods: 3\n")).joints[0].drive.setup.rpdo_deadline_ms, 3);
}

TEST(CanConfig, TheCommissioningTimersRefuseValuesOutOfRange) {
  EXPECT_THAT(error_of(config_with("", "  tpdo_event_timer_ms: 70000\n")), HasSubstr("can.tpdo_event_timer_ms: value"));
  EXPECT_THAT(error_of(config_with("", "  tpdo_inhibit_time_100us: -1\n")),
              HasSubstr("can.tpdo_inhibit_time_100us: value"));
  EXPECT_THAT(error_of(config_with("", "  rpdo_deadline_periods: 1001\n")),
              HasSubstr("can.rpdo_deadline_periods: value"));
  EXPECT_THAT(error_of(config_with("", "  emcy_inhibit_time_100us: 65536\n")),
              HasSubstr("can.emcy_inhibit_time_100us: value"));
  EXPECT_THAT(error_of(config_with("", "  heartbeat_producer_ms: 65536\n")),
              HasSubstr("can.heartbeat_producer_ms: value"));
}

TEST(CanConfig, NoHeartbeatMeansNoConsumerEntryByDefault) {
  EXPECT_EQ(load(config_with("", "  master_heartbeat_ms: 0\n")).can.drive_consumer_time_ms, 0);
}

}  // namespace
}  // namespace jointd

namespace jointd {
namespace {

// drive.eds (config/drive_eds.hpp): the EDS is read relative to the config file, and a mapping it
// does not take is refused at the eds key; without it nothing is checked.
TEST(CanConfigEds, AnEdsIsResolvedBesideTheConfigFile) {
  const std::string e = error_of(config_with("      eds: no-such-drive.eds\n"));
  EXPECT_THAT(e, HasSubstr("joints[0].drive.eds: "));
  EXPECT_THAT(e, HasSubstr("/no-such-drive.eds: cannot be read (expected the drive's EDS file, CiA 306)"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr(": no-such-drive.eds:")));  // not relative to the working directory
}

TEST(CanConfigEds, AMappingTheEdsDoesNotTakeIsRefused) {
  const std::string eds = std::filesystem::absolute("tests/data/bad-configs/eds/statusword-not-mappable.eds").string();
  EXPECT_THAT(error_of(config_with("      eds: " + eds + "\n")),
              HasSubstr("joints[0].drive.eds: " + eds +
                        ": TPDO1 entry 1 [1A00sub1] maps 0x6041:00 (16 bits): [6041] '6041' is not PDO-mappable"));
}

TEST(CanConfigEds, WithoutAnEdsNothingIsChecked) {
  const DaemonConfig c = load(config_with(""));
  EXPECT_EQ(c.joints[0].drive.eds_path, "");
  for (const std::string& note : c.notes) EXPECT_THAT(note, ::testing::Not(HasSubstr("the EDS's default")));
}

}  // namespace
}  // namespace jointd
