// config/simdrive.yaml and its validation, and --inject.

#include "config/simdrive_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/config_error.hpp"
#include "support/config_error_of.hpp"

namespace jointd::simdrive {
namespace {

using ::testing::HasSubstr;

/// A YAML file with this text, deleted at the end of the test.
class TempYaml {
 public:
  explicit TempYaml(const std::string& text)
      : path_(std::filesystem::temp_directory_path() /
              ("simdrive_config_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".yaml")) {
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
  return test::config_error_of([&] { load_simdrive_config(file.path()); });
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
  EXPECT_THAT(error_of("mode: fast\n"),
              HasSubstr(":1:7: mode: value 'fast' is not allowed; allowed: one of lockstep, realtime"));
  EXPECT_THAT(error_of("periode_s: 0.001\n"), HasSubstr(":1:1: periode_s: unknown key 'periode_s'"));
  EXPECT_THAT(error_of("period_s: 0\n"), HasSubstr("period_s: value '0' is out of range"));
  EXPECT_THAT(error_of("period_s: 0.01\nsync_timeout_s: 0.01\n"),
              HasSubstr("sync_timeout_s: value '0.01' is out of range; allowed: a finite number in (0.01, 60]"));
  EXPECT_THAT(error_of("heartbeat_ms: 70000\n"), HasSubstr("heartbeat_ms: value '70000' is out of range"));
  EXPECT_THAT(error_of("nodes: []\n"), HasSubstr("nodes: at least one node is needed"));
  EXPECT_THAT(error_of("nodes: [{node_id: 0}]\n"),
              HasSubstr("nodes[0].node_id: value '0' is out of range; allowed: an integer in [1, 127]"));
  EXPECT_THAT(error_of("nodes: [{node_id: 2}, {node_id: 2}]\n"),
              HasSubstr(":1:24: nodes[1].node_id: node 2 is configured twice"));
  EXPECT_THAT(error_of("nodes: [{rated_torque_mnm: 0}]\n"),
              HasSubstr("nodes[0].rated_torque_mnm: value '0' is out of range"));
  EXPECT_THAT(error_of("nodes: [{plant: {inertia_kgm2: 1}}]\n"),
              HasSubstr("nodes[0].plant: missing required key 'damping_nms'"));
  EXPECT_THAT(error_of("nodes: [{plant: {inertia_kgm2: 0, damping_nms: 1, gravity_torque_nm: 1}}]\n"),
              HasSubstr("nodes[0].plant.inertia_kgm2: value '0' is out of range"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1, colour: red}]\n"), HasSubstr("nodes[0].colour: unknown key 'colour'"));
  EXPECT_THAT(error_of("faults: [{kind: explode}]\n"), HasSubstr("faults[0].kind: value 'explode' is not allowed"));
  EXPECT_THAT(error_of("faults: [{kind: drive_fault}]\n"), HasSubstr("faults[0]: missing required key 'at_s'"));
  EXPECT_THAT(error_of("faults: [{kind: go_silent, at_s: -1}]\n"),
              HasSubstr("faults[0].at_s: value '-1' is out of range"));
  EXPECT_THAT(error_of("faults: [{kind: go_silent, at_s: 1, count: 2}]\n"),
              HasSubstr("faults[0].count: unknown key 'count'"));
  EXPECT_THAT(error_of("faults: [{kind: malformed_frame, at_s: 1, frame: garbage}]\n"),
              HasSubstr("faults[0].frame: value 'garbage' is not allowed; allowed: one of tpdo1_wrong_dlc, "
                        "unsolicited_sdo_response, foreign_node_tpdo1"));
  EXPECT_THAT(error_of("faults: [{kind: sdo_abort, index: 0x10000}]\n"),
              HasSubstr("faults[0].index: value '0x10000' is out of range"));
  EXPECT_THAT(error_of("faults: [{kind: refuse_fault_reset, node_id: 2}]\n"),
              HasSubstr("faults[0].node_id: node 2 is not one of the configured nodes"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1}, {node_id: 2}]\nfaults: [{kind: refuse_fault_reset}]\n"),
              HasSubstr("faults[0].node_id: missing required key 'node_id' (there is more than one node)"));
}

// The two-link arm by absolute path: the temporary files are not beside config/.
std::string two_link_arm() {
  return "arm: {urdf: " + std::filesystem::absolute("config/two-link.urdf").string() +
         ", base_link: base_link, tip_link: tool}\n";
}

TEST(SimDriveConfig, AnArmGivesEachNodeItsJointAndInterface) {
  const TempYaml file(two_link_arm() +
                      "nodes:\n"
                      "  - {interface: vcan1, node_id: 1, joint: elbow, initial_position_rad: 0.25}\n"
                      "  - {interface: vcan0, node_id: 1, joint: shoulder}\n");
  const SimDriveConfig c = load_simdrive_config(file.path());
  ASSERT_TRUE(c.arm.has_value());
  EXPECT_EQ(c.arm->model->dof(), 2u);
  EXPECT_EQ(c.arm->joint_names, (std::vector<std::string>{"shoulder", "elbow"}));
  EXPECT_EQ(c.arm->initial_rad, (std::vector<double>{0.0, 0.25}));
  ASSERT_EQ(c.nodes.size(), 2u);
  EXPECT_EQ(c.nodes[0].arm_joint, 1u);
  EXPECT_EQ(c.nodes[1].arm_joint, 0u);
  EXPECT_EQ(c.interfaces, (std::vector<std::string>{"vcan1", "vcan0"}));
}

// The drive simulates the arm: arm.plant_urdf where a config gives one (jointd's meaning of it).
TEST(SimDriveConfig, AnArmsPlantUrdfIsTheDrivesArm) {
  const TempYaml file("arm: {urdf: " + std::filesystem::absolute("config/pendulum.urdf").string() +
                      ", plant_urdf: " + std::filesystem::absolute("config/pendulum-heavy.urdf").string() +
                      ", base_link: base_link, tip_link: pendulum}\n"
                      "nodes: [{node_id: 1, joint: joint1}]\n");
  const SimDriveConfig c = load_simdrive_config(file.path());
  ASSERT_TRUE(c.arm.has_value());
  const std::array<double, 1> q{0.0}, qd{0.0}, tau{1.0};
  std::array<double, 1> qdd{};
  c.arm->model->forward_dynamics(q, qd, tau, qdd);
  EXPECT_NEAR(qdd[0], 1.0 / 1.2, 1e-9);  // pendulum-heavy.urdf: I = 1.2 kg·m²
}

TEST(SimDriveConfig, AnArmsErrorsNameTheKeyAndWhatIsAllowed) {
  const std::string arm = two_link_arm();
  EXPECT_THAT(error_of(arm + "nodes: [{node_id: 1, joint: shoulder}, {node_id: 2}]\n"),
              HasSubstr("nodes[1].joint: missing required key 'joint' (with arm: the URDF joint this node drives, "
                        "one of shoulder, elbow)"));
  EXPECT_THAT(error_of(arm + "nodes: [{node_id: 1, joint: wrist}]\n"),
              HasSubstr("nodes[0].joint: 'wrist' is no driven joint of the arm; allowed: shoulder, elbow"));
  EXPECT_THAT(error_of(arm + "nodes: [{node_id: 1, joint: elbow}, {node_id: 2, joint: elbow}]\n"),
              HasSubstr("nodes[1].joint: joint 'elbow' has a node already; allowed: one node per joint"));
  EXPECT_THAT(error_of(arm + "nodes: [{node_id: 1, joint: elbow}]\n"),
              HasSubstr("nodes: joint 'shoulder' of the arm has no node; allowed: one node per driven joint"));
  EXPECT_THAT(error_of(arm), HasSubstr("arm: with arm: every driven joint needs a node in nodes"));
  EXPECT_THAT(error_of(arm + "nodes: [{node_id: 1, joint: shoulder, plant: {inertia_kgm2: 1, damping_nms: 1, "
                             "gravity_torque_nm: 1}}, {node_id: 2, joint: elbow}]\n"),
              HasSubstr("nodes[0].plant: with arm: the load is the arm; allowed: no plant"));
  EXPECT_THAT(error_of("mode: realtime\n" + arm), HasSubstr("arm: a coupled arm runs in mode lockstep only"));
  EXPECT_THAT(error_of("arm: {urdf: no-such.urdf, base_link: base_link, tip_link: tool}\n"),
              HasSubstr("arm.urdf: cannot read URDF file"));
  EXPECT_THAT(error_of("arm: {urdf: " + std::filesystem::absolute("config/two-link.urdf").string() +
                       ", base_link: base_link, tip_link: hand}\n"),
              HasSubstr("arm.urdf: " + std::filesystem::absolute("config/two-link.urdf").string() +
                        ": tip_link 'hand' is no link of robot 'two_link'"));
  // jointd's reader of arm: (config/arm_config.hpp), so jointd's messages.
  EXPECT_THAT(error_of("arm: {urdf: x.urdf, base_link: b, tip_link: t, gravity_m_s2: [0, -9.81]}\n"),
              HasSubstr("arm.gravity_m_s2: expected [x, y, z] in m/s² (the base link's frame), got 2 numbers"));
  EXPECT_THAT(error_of("arm: {urdf: " + std::filesystem::absolute("config/two-link.urdf").string() +
                       ", base_link: base_link, tip_link: tool, controller_model: pendulums}\n"
                       "nodes: [{node_id: 1, joint: shoulder}, {node_id: 2, joint: elbow}]\n"),
              HasSubstr("arm.controller_model: pendulums is for jointsim scenarios (a comparison); allowed: urdf"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1, joint: shoulder}]\n"), HasSubstr("nodes[0].joint: unknown key 'joint'"));
}

TEST(SimDriveConfig, NodeIdsAreUniquePerInterface) {
  EXPECT_THAT(error_of("nodes: [{interface: vcan0, node_id: 2}, {interface: vcan0, node_id: 2}]\n"),
              HasSubstr("nodes[1].node_id: node 2 is configured twice on interface vcan0; allowed: each node-ID "
                        "once per interface"));
  const TempYaml file(
      "nodes: [{interface: vcan0, node_id: 2}, {interface: vcan1, node_id: 2}]\n"
      "faults: [{kind: refuse_fault_reset, node_id: 2, interface: vcan1}]\n");
  const SimDriveConfig c = load_simdrive_config(file.path());
  EXPECT_EQ(c.faults[0].refuse_fault_reset, false);
  EXPECT_EQ(c.faults[1].refuse_fault_reset, true);
  EXPECT_THAT(error_of("nodes: [{interface: vcan0, node_id: 2}, {interface: vcan1, node_id: 2}]\n"
                       "faults: [{kind: refuse_fault_reset, node_id: 2}]\n"),
              HasSubstr("faults[0].node_id: node 2 is on more than one interface; allowed: add interface: NAME"));
}

TEST(SimDriveConfig, TheShippedFileSpellsTheFriendlyProfile) {
  const SimDriveConfig c = load_simdrive_config("config/simdrive.yaml");
  EXPECT_TRUE(c.nodes[0].profile == DriveProfile{});
}

TEST(SimDriveConfig, TheAsShippedFileSpellsTheAsShippedProfile) {
  const SimDriveConfig c = load_simdrive_config("config/simdrive-as-shipped.yaml");
  ASSERT_EQ(c.nodes.size(), 1u);
  EXPECT_TRUE(c.nodes[0].profile == DriveProfile::as_shipped());
  // And the profile alone gives the same.
  const TempYaml bare("profile: as_shipped\n");
  EXPECT_TRUE(load_simdrive_config(bare.path()).nodes[0].profile == DriveProfile::as_shipped());
}

TEST(SimDriveConfig, BehaviourKeysOverrideTheProfileForEveryNode) {
  const TempYaml file(
      "profile: as_shipped\n"
      "behaviour:\n"
      "  sync_watchdog: true\n"
      "  velocity_unit: 0x00B44700\n"
      "  heartbeat_consumers: [{node_id: 127, time_ms: 300}]\n"
      "  tpdos: [{transmission_type: 2, objects: [0x60410010]}]\n"
      "nodes: [{node_id: 3}, {node_id: 4}]\n"
      "faults: [{kind: refuse_mapping, node_id: 3, index: 0x6077}, "
      "{kind: mode_never_reached, node_id: 4}]\n");
  const SimDriveConfig c = load_simdrive_config(file.path());
  for (const DriveSettings& node : c.nodes) {
    EXPECT_TRUE(node.profile.sync_watchdog);
    EXPECT_EQ(node.profile.velocity_unit, 0x00B44700u);
    EXPECT_EQ(node.profile.heartbeat_consumers[0], 0x007F012Cu);
    EXPECT_EQ(node.profile.tpdos[0].transmission_type, 2);
    EXPECT_EQ(node.profile.tpdos[0].count, 1);
    EXPECT_FALSE(node.profile.tpdos[1].valid);
    EXPECT_EQ(node.profile.boot_warnings, std::vector<std::uint16_t>{0x8110});  // from the profile
  }
  ASSERT_EQ(c.faults[0].refused_mappings.size(), 1u);
  EXPECT_EQ(c.faults[0].refused_mappings[0].object, (can::ObjectAddress{0x6077, 0}));
  EXPECT_EQ(c.faults[0].refused_mappings[0].code, can::SdoAbortCode::object_not_mappable);
  EXPECT_TRUE(c.faults[1].mode_never_reached);
  EXPECT_FALSE(c.faults[0].mode_never_reached);
}

TEST(SimDriveConfig, ReadsAWarningAndALateAnswer) {
  const TempYaml file(
      "nodes: [{node_id: 1}]\n"
      "faults: [{kind: warning, at_s: 2.0}, {kind: warning, at_s: 3.0, error_code: 0x3210}, "
      "{kind: late_answer, at_s: 4.0, delay_s: 0.015}]\n");
  const SimDriveConfig config = load_simdrive_config(file.path());
  const FaultPlan& plan = config.faults[0];
  ASSERT_EQ(plan.warnings.size(), 2u);
  EXPECT_EQ(plan.warnings[0].at_s, 2.0);
  EXPECT_EQ(plan.warnings[0].error_code, 0x4310);  // drive temperature
  EXPECT_EQ(plan.warnings[1].error_code, 0x3210);
  ASSERT_EQ(plan.late_answers.size(), 1u);
  EXPECT_EQ(plan.late_answers[0].at_s, 4.0);
  EXPECT_EQ(plan.late_answers[0].delay_s, 0.015);
  EXPECT_THAT(error_of("nodes: [{node_id: 1}]\nfaults: [{kind: late_answer, at_s: 1.0, delay_s: 2.0}]\n"),
              HasSubstr("faults[0].delay_s"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1}]\nfaults: [{kind: late_answer, at_s: 1.0}]\n"), HasSubstr("delay_s"));
  EXPECT_THAT(error_of("nodes: [{node_id: 1}]\nfaults: [{kind: warning, at_s: 1.0, error_code: 0}]\n"),
              HasSubstr("faults[0].error_code"));
}

TEST(SimDriveConfig, RejectsBehaviourItCannotBe) {
  EXPECT_THAT(error_of("profile: real\n"), HasSubstr("profile: value 'real' is not allowed"));
  EXPECT_THAT(error_of("behaviour: {velocity_unit: 0x00B54700}\n"),
              HasSubstr("behaviour.velocity_unit: velocity_unit 0x00B54700 is not one this drive"));
  EXPECT_THAT(error_of("behaviour: {quick_stop_option: 3}\n"),
              HasSubstr("behaviour.quick_stop_option: quick_stop_option 3 and 4"));
  EXPECT_THAT(error_of("behaviour: {supported_drive_modes: 0x80}\n"), HasSubstr("must have bit 9 (CST)"));
  EXPECT_THAT(error_of("behaviour: {follow_bit: sometimes}\n"),
              HasSubstr("behaviour.follow_bit: value 'sometimes' is not allowed"));
  EXPECT_THAT(error_of("behaviour: {tpdos: [{objects: [0x60400010]}]}\n"),
              HasSubstr("entry 0x60400010 (index << 16 | sub << 8 | bits) cannot be mapped"));
  EXPECT_THAT(error_of("behaviour: {rpdos: [{objects: [0x60410010]}]}\n"), HasSubstr("cannot be mapped"));
  EXPECT_THAT(error_of("behaviour: {tpdos: [{objects: [0x60640020, 0x60640020, 0x60410010]}]}\n"),
              HasSubstr("the mapped objects are 80 bits; allowed: 64"));
  EXPECT_THAT(error_of("behaviour: {tpdos: [{transmission_type: 250, objects: [0x60410010]}]}\n"),
              HasSubstr("transmission type 250 is not supported"));
  EXPECT_THAT(error_of("behaviour: {tpdos: [{objects: []}]}\n"),
              HasSubstr("a valid PDO needs at least one mapped object"));
  EXPECT_THAT(error_of("behaviour: {heartbeat_consumers: [{node_id: 5, time_ms: 10}, "
                       "{node_id: 5, time_ms: 20}]}\n"),
              HasSubstr("node 5 is watched twice"));
  EXPECT_THAT(error_of("behaviour: {boot_warning: [0x8110]}\n"),
              HasSubstr("behaviour.boot_warning: unknown key 'boot_warning'"));
}

TEST(SimDriveConfig, ReadsTheBusImperfectionsAndTheReboot) {
  const TempYaml file(
      "behaviour:\n"
      "  skip_sync_every_n: 50\n"
      "  skip_sync_probability: 0.01\n"
      "  duplicate_tpdo_every_n: 70\n"
      "  pad_tpdos: true\n"
      "  event_tpdos_on_start: false\n"
      "  heartbeat_on_state_change: false\n"
      "  strict_sync_watchdog: true\n"
      "  sync_watchdog_factor: 2\n"
      "  sync_error_behaviour: fault\n"
      "  ignore_syncs_after_start_s: 0.05\n"
      "  sdo_answer_delay_s: 0.02\n"
      "  sync_answer_delay_min_s: 0.0003\n"
      "  sync_answer_delay_max_s: 0.001\n"
      "  random_seed: 7\n"
      "  interpolation_exponent: only_minus_3\n"
      "faults: [{kind: reboot, at_s: 1.5}]\n");
  const SimDriveConfig c = load_simdrive_config(file.path());
  const DriveProfile& p = c.nodes[0].profile;
  EXPECT_EQ(p.skip_sync_every_n, 50u);
  EXPECT_EQ(p.skip_sync_probability, 0.01);
  EXPECT_EQ(p.duplicate_tpdo_every_n, 70u);
  EXPECT_TRUE(p.pad_tpdos);
  EXPECT_FALSE(p.event_tpdos_on_start);
  EXPECT_FALSE(p.heartbeat_on_state_change);
  EXPECT_TRUE(p.strict_sync_watchdog);
  EXPECT_EQ(p.sync_watchdog_factor, 2.0);
  EXPECT_EQ(p.sync_error_behaviour, SyncErrorBehaviour::fault);
  EXPECT_EQ(p.ignore_syncs_after_start_s, 0.05);
  EXPECT_EQ(p.sdo_answer_delay_s, 0.02);
  EXPECT_EQ(p.sync_answer_delay_min_s, 0.0003);
  EXPECT_EQ(p.sync_answer_delay_max_s, 0.001);
  EXPECT_EQ(p.random_seed, 7u);
  EXPECT_EQ(p.interpolation_exponent, InterpolationExponent::only_minus_3);
  EXPECT_EQ(c.faults[0].reboot_at_s, std::vector<double>{1.5});

  EXPECT_THAT(error_of("behaviour: {skip_sync_every_n: 1}\n"),
              HasSubstr("behaviour.skip_sync_every_n: skip_sync_every_n 1 would skip every SYNC"));
  EXPECT_THAT(error_of("behaviour: {skip_sync_probability: 1}\n"), HasSubstr("behaviour.skip_sync_probability"));
  EXPECT_THAT(error_of("behaviour: {sync_error_behaviour: stopped}\n"),
              HasSubstr("value 'stopped' is not allowed; allowed: one of pre_operational, fault"));
  EXPECT_THAT(error_of("behaviour: {sync_answer_delay_min_s: 0.002, sync_answer_delay_max_s: 0.001}\n"),
              HasSubstr("sync_answer_delay_max_s is below sync_answer_delay_min_s"));
  EXPECT_THAT(error_of("behaviour: {interpolation_exponent: fixed}\n"),
              HasSubstr("behaviour.interpolation_exponent: value 'fixed' is not allowed"));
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
    EXPECT_THAT(e.what(), HasSubstr("at: unknown key 'at'; did you mean 'at_s'? (a required key, not given)"));
  }
  EXPECT_THROW(add_injected_fault(c, "{kind: go_silent, at_s: [1"), ConfigError);
  EXPECT_THROW(add_injected_fault(c, "drive_fault"), ConfigError);  // not a mapping
}

}  // namespace
}  // namespace jointd::simdrive
