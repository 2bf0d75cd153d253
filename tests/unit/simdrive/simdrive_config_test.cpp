// config/simdrive.yaml and its validation, and --inject.

#include "hal/simdrive/simdrive_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/config_error.hpp"

namespace jointd::simdrive {
namespace {

using ::testing::HasSubstr;

/// A YAML file with this text, deleted at the end of the test.
class TempYaml {
 public:
  explicit TempYaml(const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("simdrive_config_test_" + std::to_string(::getpid()) + "_" +
               std::to_string(counter_++) + ".yaml")) {
    std::ofstream(path_) << text;
  }
  ~TempYaml() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

std::string error_of(const std::string& text) {
  const TempYaml file(text);
  try {
    load_simdrive_config(file.path());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SimDriveConfig, TheShippedFileIsValidAndHoldsTheDefaults) {
  const SimDriveConfig c = load_simdrive_config("config/simdrive.yaml");
  EXPECT_EQ(c.timing.clock, PlantClock::lockstep);
  EXPECT_EQ(c.timing.period_s, 0.001);
  EXPECT_EQ(c.timing.sync_timeout_s, 0.1);
  EXPECT_EQ(c.timing.heartbeat_ms, 100);
  EXPECT_EQ(c.timing.plant_substeps, 10);
  ASSERT_EQ(c.nodes.size(), 1u);
  EXPECT_EQ(c.nodes[0].node_id.value(), 1);
  EXPECT_EQ(c.nodes[0].rated_torque_mnm, 10000u);
  EXPECT_EQ(c.nodes[0].increments_per_revolution, 1u << 20);
  EXPECT_EQ(c.nodes[0].plant.inertia_kgm2, 1.0);
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_TRUE(c.faults[0].drive_faults.empty());

  // An empty mapping gives the same.
  const TempYaml empty("{}\n");
  const SimDriveConfig d = load_simdrive_config(empty.path());
  EXPECT_EQ(d.nodes[0].rated_torque_mnm, c.nodes[0].rated_torque_mnm);
  EXPECT_EQ(d.timing.sync_timeout_s, c.timing.sync_timeout_s);
}

TEST(SimDriveConfig, ReadsEveryKey) {
  const TempYaml file(R"(mode: realtime
period_s: 0.002
sync_timeout_s: 0.05
heartbeat_ms: 0
plant_substeps: 4
nodes:
  - {node_id: 3, rated_torque_mnm: 2500, increments_per_revolution: 4096, initial_position_rad: 0.5,
     plant: {inertia_kgm2: 1.2, damping_nms: 0.5, gravity_torque_nm: 2}}
  - {node_id: 4}
faults:
  - {kind: drive_fault, node_id: 3, at_s: 1.5, error_code: 0x4310}
  - {kind: go_silent, node_id: 4, at_s: 2}
  - {kind: malformed_frame, node_id: 3, at_s: 0.1, frame: foreign_node_tpdo1, count: 3}
  - {kind: drop_boot_up, node_id: 4, count: 2}
  - {kind: sdo_abort, node_id: 3, index: 0x6076, sub_index: 0, abort_code: 0x06060000}
  - {kind: refuse_fault_reset, node_id: 4}
)");
  const SimDriveConfig c = load_simdrive_config(file.path());
  EXPECT_EQ(c.timing.clock, PlantClock::realtime);
  EXPECT_EQ(c.timing.period_s, 0.002);
  EXPECT_EQ(c.timing.sync_timeout_s, 0.05);
  EXPECT_EQ(c.timing.heartbeat_ms, 0);
  EXPECT_EQ(c.timing.plant_substeps, 4);
  ASSERT_EQ(c.nodes.size(), 2u);
  EXPECT_EQ(c.nodes[0].node_id.value(), 3);
  EXPECT_EQ(c.nodes[0].rated_torque_mnm, 2500u);
  EXPECT_EQ(c.nodes[0].increments_per_revolution, 4096u);
  EXPECT_EQ(c.nodes[0].initial_position_rad, 0.5);
  EXPECT_EQ(c.nodes[0].plant.inertia_kgm2, 1.2);
  EXPECT_EQ(c.nodes[0].plant.damping_nms, 0.5);
  EXPECT_EQ(c.nodes[0].plant.gravity_torque_nm, 2.0);
  EXPECT_EQ(c.nodes[1].rated_torque_mnm, 10000u);

  const FaultPlan& three = c.faults[0];
  ASSERT_EQ(three.drive_faults.size(), 1u);
  EXPECT_EQ(three.drive_faults[0].at_s, 1.5);
  EXPECT_EQ(three.drive_faults[0].error_code, 0x4310);
  ASSERT_EQ(three.malformed.size(), 1u);
  EXPECT_EQ(three.malformed[0].frame, MalformedFrame::foreign_node_tpdo1);
  EXPECT_EQ(three.malformed[0].count, 3);
  ASSERT_EQ(three.sdo_aborts.size(), 1u);
  EXPECT_EQ(three.sdo_aborts[0].object, (can::ObjectAddress{0x6076, 0}));
  EXPECT_EQ(three.sdo_aborts[0].code, can::SdoAbortCode::hardware_error);
  EXPECT_FALSE(three.refuse_fault_reset);

  const FaultPlan& four = c.faults[1];
  EXPECT_EQ(four.go_silent_at_s, std::vector<double>{2.0});
  EXPECT_EQ(four.boot_ups_to_drop, 2);
  EXPECT_TRUE(four.refuse_fault_reset);
}

TEST(SimDriveConfig, RejectsWithFileLineKeyAndWhatIsAllowed) {
  EXPECT_THAT(
      error_of("mode: fast\n"),
      HasSubstr(":1:7: mode: value 'fast' is not allowed; allowed: one of lockstep, realtime"));
  EXPECT_THAT(error_of("periode_s: 0.001\n"),
              HasSubstr(":1:1: periode_s: unknown key 'periode_s'"));
  EXPECT_THAT(error_of("period_s: 0\n"), HasSubstr("period_s: value '0' is out of range"));
  EXPECT_THAT(
      error_of("period_s: 0.01\nsync_timeout_s: 0.01\n"),
      HasSubstr(
          "sync_timeout_s: value '0.01' is out of range; allowed: a finite number in (0.01, 60]"));
  EXPECT_THAT(error_of("heartbeat_ms: 70000\n"),
              HasSubstr("heartbeat_ms: value '70000' is out of range"));
  EXPECT_THAT(error_of("nodes: []\n"), HasSubstr("nodes: at least one node is needed"));
  EXPECT_THAT(
      error_of("nodes: [{node_id: 0}]\n"),
      HasSubstr("nodes[0].node_id: value '0' is out of range; allowed: an integer in [1, 127]"));
  EXPECT_THAT(error_of("nodes: [{node_id: 2}, {node_id: 2}]\n"),
              HasSubstr(":1:24: nodes[1].node_id: node 2 is configured twice"));
  EXPECT_THAT(error_of("nodes: [{rated_torque_mnm: 0}]\n"),
              HasSubstr("nodes[0].rated_torque_mnm: value '0' is out of range"));
  EXPECT_THAT(error_of("nodes: [{plant: {inertia_kgm2: 1}}]\n"),
              HasSubstr("nodes[0].plant: missing required key 'damping_nms'"));
  EXPECT_THAT(
      error_of("nodes: [{plant: {inertia_kgm2: 0, damping_nms: 1, gravity_torque_nm: 1}}]\n"),
      HasSubstr("nodes[0].plant.inertia_kgm2: value '0' is out of range"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1, colour: red}]\n"),
              HasSubstr("nodes[0].colour: unknown key 'colour'"));
  EXPECT_THAT(error_of("faults: [{kind: explode}]\n"),
              HasSubstr("faults[0].kind: value 'explode' is not allowed"));
  EXPECT_THAT(error_of("faults: [{kind: drive_fault}]\n"),
              HasSubstr("faults[0]: missing required key 'at_s'"));
  EXPECT_THAT(error_of("faults: [{kind: go_silent, at_s: -1}]\n"),
              HasSubstr("faults[0].at_s: value '-1' is out of range"));
  EXPECT_THAT(error_of("faults: [{kind: go_silent, at_s: 1, count: 2}]\n"),
              HasSubstr("faults[0].count: unknown key 'count'"));
  EXPECT_THAT(
      error_of("faults: [{kind: malformed_frame, at_s: 1, frame: garbage}]\n"),
      HasSubstr("faults[0].frame: value 'garbage' is not allowed; allowed: one of tpdo1_wrong_dlc, "
                "unsolicited_sdo_response, foreign_node_tpdo1"));
  EXPECT_THAT(error_of("faults: [{kind: sdo_abort, index: 0x10000}]\n"),
              HasSubstr("faults[0].index: value '0x10000' is out of range"));
  EXPECT_THAT(error_of("faults: [{kind: refuse_fault_reset, node_id: 2}]\n"),
              HasSubstr("faults[0].node_id: node 2 is not one of the configured nodes"));
  EXPECT_THAT(
      error_of("nodes: [{node_id: 1}, {node_id: 2}]\nfaults: [{kind: refuse_fault_reset}]\n"),
      HasSubstr("faults[0].node_id: missing required key 'node_id' (there is more than one node)"));
}

TEST(SimDriveConfig, InjectTakesTheKeysOfAFaultsEntry) {
  SimDriveConfig c = load_simdrive_config("config/simdrive.yaml");
  add_injected_fault(c, "{kind: drive_fault, at_s: 2.5, error_code: 0x4310}");
  add_injected_fault(c, "{kind: drop_boot_up}");
  ASSERT_EQ(c.faults[0].drive_faults.size(), 1u);
  EXPECT_EQ(c.faults[0].drive_faults[0].at_s, 2.5);
  EXPECT_EQ(c.faults[0].drive_faults[0].error_code, 0x4310);
  EXPECT_EQ(c.faults[0].boot_ups_to_drop, FaultPlan::kEveryBootUp);

  try {
    add_injected_fault(c, "{kind: go_silent, at: 1}");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--inject '{kind: go_silent, at: 1}'"));
    EXPECT_THAT(e.what(), HasSubstr("missing required key 'at_s'"));
  }
  EXPECT_THROW(add_injected_fault(c, "{kind: go_silent, at_s: [1"), ConfigError);
  EXPECT_THROW(add_injected_fault(c, "drive_fault"), ConfigError);  // not a mapping
}

}  // namespace
}  // namespace jointd::simdrive
