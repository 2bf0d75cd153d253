#include "hal/simdrive/simdrive_config.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>

#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"

namespace jointd::simdrive {
namespace {

// Positions are angles of one joint, as in the other configs.
const Range kAngleRange{-100.0, 100.0};
constexpr std::int64_t kMaxIncrementsPerRevolution = std::int64_t{1} << 30;
// Long enough for any experiment, short enough that a typo in seconds is caught.
constexpr double kMaxTime_s = 1e6;

std::vector<std::string> fault_kinds() {
  return {"drive_fault",  "go_silent", "malformed_frame",
          "drop_boot_up", "sdo_abort", "refuse_fault_reset"};
}

MalformedFrame read_malformed_frame(YamlMap& m) {
  const std::string frame =
      m.choice("frame", {"tpdo1_wrong_dlc", "unsolicited_sdo_response", "foreign_node_tpdo1"});
  if (frame == "tpdo1_wrong_dlc") return MalformedFrame::tpdo1_wrong_dlc;
  if (frame == "unsolicited_sdo_response") return MalformedFrame::unsolicited_sdo_response;
  return MalformedFrame::foreign_node_tpdo1;
}

/// The plan of the node the fault names (node_id may be left out when there is one node).
FaultPlan& plan_for(YamlMap& m, SimDriveConfig& config) {
  if (!m.has("node_id") && config.nodes.size() == 1) return config.faults.front();
  if (!m.has("node_id")) {
    m.fail("node_id", "missing required key 'node_id' (there is more than one node)");
  }
  const auto id = m.integer("node_id", can::NodeId::kMin, can::NodeId::kMax);
  for (std::size_t i = 0; i < config.nodes.size(); ++i) {
    if (config.nodes[i].node_id.value() == id) return config.faults[i];
  }
  m.fail("node_id", "node " + std::to_string(id) + " is not one of the configured nodes");
}

void read_fault(YamlMap m, SimDriveConfig& config) {
  const std::string kind = m.choice("kind", fault_kinds());
  FaultPlan& plan = plan_for(m, config);
  const Range time_range{0.0, kMaxTime_s};
  if (kind == "drive_fault") {
    plan.drive_faults.push_back({.at_s = m.number("at_s", time_range),
                                 .error_code = static_cast<std::uint16_t>(m.integer_or(
                                     "error_code", emcy_code::kDefaultDriveFault, 1, 0xFFFF))});
  } else if (kind == "go_silent") {
    plan.go_silent_at_s.push_back(m.number("at_s", time_range));
  } else if (kind == "malformed_frame") {
    FaultPlan::Malformed malformed;
    malformed.at_s = m.number("at_s", time_range);
    malformed.frame = read_malformed_frame(m);
    malformed.count = static_cast<int>(m.integer_or("count", 1, 1, 1'000'000));
    plan.malformed.push_back(malformed);
  } else if (kind == "drop_boot_up") {
    plan.boot_ups_to_drop = static_cast<int>(
        m.integer_or("count", FaultPlan::kEveryBootUp, 1, FaultPlan::kEveryBootUp));
  } else if (kind == "sdo_abort") {
    FaultPlan::SdoAbort abort;
    abort.object.index = static_cast<std::uint16_t>(m.integer("index", 0, 0xFFFF));
    abort.object.sub_index = static_cast<std::uint8_t>(m.integer_or("sub_index", 0, 0, 0xFF));
    abort.code = static_cast<can::SdoAbortCode>(m.integer_or(
        "abort_code", static_cast<std::int64_t>(can::SdoAbortCode::general_error), 1, 0xFFFFFFFF));
    plan.sdo_aborts.push_back(abort);
  } else {
    plan.refuse_fault_reset = true;
  }
  m.finish();
}

DriveSettings read_node(YamlMap m) {
  DriveSettings node{.node_id = *can::NodeId::from(static_cast<int>(
                         m.integer_or("node_id", 1, can::NodeId::kMin, can::NodeId::kMax)))};
  node.rated_torque_mnm = static_cast<std::uint32_t>(m.integer_or(
      "rated_torque_mnm", node.rated_torque_mnm, 1, std::numeric_limits<std::uint32_t>::max()));
  node.increments_per_revolution = static_cast<std::uint32_t>(m.integer_or(
      "increments_per_revolution", node.increments_per_revolution, 1, kMaxIncrementsPerRevolution));
  node.initial_position_rad = m.number_or("initial_position_rad", 0.0, kAngleRange);
  if (m.has("plant")) node.plant = read_pendulum(m.map("plant"));
  m.finish();
  return node;
}

DriveTiming read_timing(YamlMap& m) {
  DriveTiming t;
  t.clock = m.choice_or("mode", "lockstep", {"lockstep", "realtime"}) == "lockstep"
                ? PlantClock::lockstep
                : PlantClock::realtime;
  t.period_s = m.number_or("period_s", t.period_s, {0.0, 1.0, true, false});
  // At least one period: a timeout shorter than the SYNC period would fire every cycle.
  t.sync_timeout_s =
      m.number_or("sync_timeout_s", t.sync_timeout_s, {t.period_s, 60.0, true, false});
  t.heartbeat_ms =
      static_cast<std::uint16_t>(m.integer_or("heartbeat_ms", t.heartbeat_ms, 0, 0xFFFF));
  t.plant_substeps = static_cast<int>(m.integer_or("plant_substeps", t.plant_substeps, 1, 1000));
  return t;
}

}  // namespace

SimDriveConfig load_simdrive_config(const std::string& path) {
  YamlMap root = load_yaml_file(path);
  SimDriveConfig config;
  config.timing = read_timing(root);
  if (root.has("nodes")) {
    YamlList nodes = root.list("nodes");
    if (nodes.size() == 0) nodes.fail("at least one node is needed");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      YamlMap node = nodes.map(i);
      const DriveSettings settings = read_node(node);
      const bool duplicate =
          std::any_of(config.nodes.begin(), config.nodes.end(),
                      [&](const DriveSettings& s) { return s.node_id == settings.node_id; });
      if (duplicate) {
        node.fail("node_id",
                  "node " + std::to_string(settings.node_id.value()) +
                      " is configured twice; allowed: each node-ID once");
      }
      config.nodes.push_back(settings);
    }
  } else {
    config.nodes.push_back(DriveSettings{.node_id = *can::NodeId::from(1)});
  }
  config.faults.resize(config.nodes.size());
  if (root.has("faults")) {
    const YamlList faults = root.list("faults");
    for (std::size_t i = 0; i < faults.size(); ++i) read_fault(faults.map(i), config);
  }
  root.finish();
  return config;
}

void add_injected_fault(SimDriveConfig& config, const std::string& yaml_mapping) {
  const auto source = std::make_shared<const std::string>("--inject '" + yaml_mapping + "'");
  YAML::Node node;
  try {
    node = YAML::Load(yaml_mapping);
  } catch (const YAML::Exception& e) {
    YamlLocation(source, "").fail(e.mark, "not valid YAML: " + e.msg);
  }
  read_fault(YamlMap(node, YamlLocation(source, "")), config);
}

}  // namespace jointd::simdrive
