#include "config/simdrive_config.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>

#include "config/arm_config.hpp"
#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"
#include "hal/can/hex_text.hpp"
#include "hal/simdrive/drive_units.hpp"
#include "hal/simdrive/object_dictionary.hpp"
#include "trajectory/trajectory_bounds.hpp"

namespace jointd::simdrive {
namespace {

// Positions are angles of one joint, as in the other configs.
const Range kAngleRange{-kMaxAngleRad, kMaxAngleRad};
constexpr std::int64_t kMaxIncrementsPerRevolution = std::int64_t{1} << 30;
// Long enough for any experiment, short enough that a typo in seconds is caught.
constexpr double kMaxTime_s = kMaxDurationS;
// A late answer is late by less than a second: later, it is a lost one (go_silent, no_answer).
constexpr double kMaxLateAnswer_s = 1.0;

std::vector<std::string> fault_kinds() {
  return {"drive_fault",    "go_silent",          "malformed_frame", "drop_boot_up", "sdo_abort",  "refuse_fault_reset",
          "refuse_mapping", "mode_never_reached", "reboot",          "warning",      "late_answer"};
}

MalformedFrame read_malformed_frame(YamlMap& m) {
  const std::string frame =
      m.choice("frame", {"tpdo1_wrong_dlc", "unsolicited_sdo_response", "foreign_node_tpdo1", "no_answer"});
  if (frame == "tpdo1_wrong_dlc") return MalformedFrame::tpdo1_wrong_dlc;
  if (frame == "unsolicited_sdo_response") return MalformedFrame::unsolicited_sdo_response;
  if (frame == "no_answer") return MalformedFrame::no_answer;
  return MalformedFrame::foreign_node_tpdo1;
}

/// The plan of the node the fault names (node_id may be left out when there is one node).
FaultPlan& plan_for(YamlMap& m, SimDriveConfig& config) {
  if (!m.has("node_id") && config.nodes.size() == 1) return config.faults.front();
  if (!m.has("node_id")) {
    m.fail("node_id", "missing required key 'node_id' (there is more than one node)");
  }
  const auto id = m.integer("node_id", can::NodeId::kMin, can::NodeId::kMax);
  // Node-IDs are unique per interface: with several, `interface` says which node is meant.
  const std::string interface = m.string_or("interface", "");
  std::optional<std::size_t> found;
  for (std::size_t i = 0; i < config.nodes.size(); ++i) {
    if (config.nodes[i].node_id.value() != id) continue;
    if (!interface.empty() && config.interfaces[i] != interface) continue;
    if (found) {
      m.fail("node_id", "node " + std::to_string(id) +
                            " is on more than one interface; allowed: add interface: NAME to say which");
    }
    found = i;
  }
  if (found) return config.faults[*found];
  m.fail("node_id", "node " + std::to_string(id) + (interface.empty() ? "" : " on interface " + interface) +
                        " is not one of the configured nodes");
}

void read_fault(YamlMap m, SimDriveConfig& config) {
  const std::string kind = m.choice("kind", fault_kinds());
  FaultPlan& plan = plan_for(m, config);
  const Range time_range{0.0, kMaxTime_s};
  if (kind == "drive_fault") {
    plan.drive_faults.push_back({.at_s = m.number("at_s", time_range),
                                 .error_code = static_cast<std::uint16_t>(
                                     m.integer_or("error_code", emcy_code::kDefaultDriveFault, 1, 0xFFFF))});
  } else if (kind == "go_silent") {
    plan.go_silent_at_s.push_back(m.number("at_s", time_range));
  } else if (kind == "malformed_frame") {
    FaultPlan::Malformed malformed;
    malformed.at_s = m.number("at_s", time_range);
    malformed.frame = read_malformed_frame(m);
    malformed.count = static_cast<int>(m.integer_or("count", 1, 1, 1'000'000));
    plan.malformed.push_back(malformed);
  } else if (kind == "drop_boot_up") {
    plan.boot_ups_to_drop =
        static_cast<int>(m.integer_or("count", FaultPlan::kEveryBootUp, 1, FaultPlan::kEveryBootUp));
  } else if (kind == "sdo_abort") {
    FaultPlan::SdoAbort abort;
    abort.object.index = static_cast<std::uint16_t>(m.integer("index", 0, 0xFFFF));
    abort.object.sub_index = static_cast<std::uint8_t>(m.integer_or("sub_index", 0, 0, 0xFF));
    abort.code = static_cast<can::SdoAbortCode>(
        m.integer_or("abort_code", static_cast<std::int64_t>(can::SdoAbortCode::general_error), 1, 0xFFFFFFFF));
    plan.sdo_aborts.push_back(abort);
  } else if (kind == "refuse_mapping") {
    FaultPlan::RefusedMapping refused;
    refused.object.index = static_cast<std::uint16_t>(m.integer("index", 0, 0xFFFF));
    refused.object.sub_index = static_cast<std::uint8_t>(m.integer_or("sub_index", 0, 0, 0xFF));
    refused.code = static_cast<can::SdoAbortCode>(
        m.integer_or("abort_code", static_cast<std::int64_t>(can::SdoAbortCode::object_not_mappable), 1, 0xFFFFFFFF));
    plan.refused_mappings.push_back(refused);
  } else if (kind == "mode_never_reached") {
    plan.mode_never_reached = true;
  } else if (kind == "reboot") {
    plan.reboot_at_s.push_back(m.number("at_s", time_range));
  } else if (kind == "warning") {
    plan.warnings.push_back(
        {.at_s = m.number("at_s", time_range),
         .error_code = static_cast<std::uint16_t>(m.integer_or("error_code", emcy_code::kDefaultWarning, 1, 0xFFFF))});
  } else if (kind == "late_answer") {
    plan.late_answers.push_back({.at_s = m.number("at_s", time_range),
                                 .delay_s = m.number("delay_s", Range{0.0, kMaxLateAnswer_s, true, false})});
  } else {
    plan.refuse_fault_reset = true;
  }
  m.finish();
}

/// One PDO of `behaviour.rpdos` / `tpdos`; its entries must be mappable in `direction`.
StoredPdo read_pdo(YamlMap m, PdoDirection direction, bool has_velocity_unit) {
  StoredPdo p;
  p.cob_id = static_cast<std::uint16_t>(m.integer_or("cob_id", 0, 0, 0x7FF));
  p.valid = m.boolean_or("valid", true);
  const auto type = m.integer_or("transmission_type", p.transmission_type, 0, 255);
  if (type > can::kTransmissionMaxSyncDivider && type < can::kTransmissionEventManufacturer) {
    m.fail("transmission_type",
           "transmission type " + std::to_string(type) + " is not supported; allowed: 0..240 (SYNC), 254, 255 (event)");
  }
  p.transmission_type = static_cast<std::uint8_t>(type);
  p.inhibit_100us = static_cast<std::uint16_t>(m.integer_or("inhibit_100us", 0, 0, 0xFFFF));
  p.event_timer_ms = static_cast<std::uint16_t>(m.integer_or("event_timer_ms", 0, 0, 0xFFFF));
  if (m.has("objects")) {
    const YamlList objects = m.list("objects");
    if (objects.size() > can::kMaxMappedObjects) objects.fail("at most 8 mapped objects");
    std::size_t bits = 0;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const auto entry = can::MappedObject::from_entry(static_cast<std::uint32_t>(objects.integer(i, 0, 0xFFFFFFFF)));
      if (check_mappable(entry, direction, has_velocity_unit)) {
        objects.fail("entry " + can::hex(entry.entry(), 8) + " (index << 16 | sub << 8 | bits) cannot be " +
                     "mapped into this PDO; allowed: the objects of hal/simdrive/object_dictionary.hpp "
                     "marked R (RPDO) or T (TPDO), with their width in bits");
      }
      bits += entry.bits;
      p.objects[p.count++] = entry;
    }
    if (bits > 64) objects.fail("the mapped objects are " + std::to_string(bits) + " bits; allowed: 64");
  }
  if (p.valid && p.count == 0) m.fail("valid", "a valid PDO needs at least one mapped object");
  m.finish();
  return p;
}

StoredPdos read_pdos(YamlMap& m, std::string_view key, PdoDirection direction, bool has_velocity_unit) {
  const YamlList list = m.list(key);
  if (list.size() > can::kMaxPdos) list.fail("at most 4 PDOs");
  StoredPdos pdos{};
  for (std::size_t k = 0; k < list.size(); ++k) {
    pdos[k] = read_pdo(list.map(k), direction, has_velocity_unit);
  }
  return pdos;
}

/// The bus imperfections of `behaviour` (docs/hil.md): all off unless asked for.
void read_imperfections(YamlMap& m, DriveProfile& p) {
  const auto count = [&](std::string_view key, std::uint32_t fallback) {
    return static_cast<std::uint32_t>(m.integer_or(key, fallback, 0, 1'000'000));
  };
  const Range seconds{0.0, 10.0};
  p.skip_sync_every_n = count("skip_sync_every_n", p.skip_sync_every_n);
  if (p.skip_sync_every_n == 1) {
    m.fail("skip_sync_every_n",
           "skip_sync_every_n 1 would skip every SYNC; allowed: 0 (none) or "
           "2..1000000");
  }
  p.skip_sync_probability = m.number_or("skip_sync_probability", p.skip_sync_probability, {0.0, 1.0, false, true});
  p.duplicate_tpdo_every_n = count("duplicate_tpdo_every_n", p.duplicate_tpdo_every_n);
  p.pad_tpdos = m.boolean_or("pad_tpdos", p.pad_tpdos);
  p.event_tpdos_on_start = m.boolean_or("event_tpdos_on_start", p.event_tpdos_on_start);
  p.heartbeat_on_state_change = m.boolean_or("heartbeat_on_state_change", p.heartbeat_on_state_change);
  p.strict_sync_watchdog = m.boolean_or("strict_sync_watchdog", p.strict_sync_watchdog);
  p.sync_watchdog_factor = m.number_or("sync_watchdog_factor", p.sync_watchdog_factor, {1.0, 100.0});
  p.sync_error_behaviour =
      m.choice_or("sync_error_behaviour",
                  p.sync_error_behaviour == SyncErrorBehaviour::fault ? "fault" : "pre_operational",
                  {"pre_operational", "fault"}) == "fault"
          ? SyncErrorBehaviour::fault
          : SyncErrorBehaviour::pre_operational;
  p.ignore_syncs_after_start_s = m.number_or("ignore_syncs_after_start_s", p.ignore_syncs_after_start_s, seconds);
  p.sdo_answer_delay_s = m.number_or("sdo_answer_delay_s", p.sdo_answer_delay_s, seconds);
  p.sync_answer_delay_min_s = m.number_or("sync_answer_delay_min_s", p.sync_answer_delay_min_s, {0.0, 1.0});
  p.sync_answer_delay_max_s = m.number_or("sync_answer_delay_max_s", p.sync_answer_delay_max_s, {0.0, 1.0});
  if (p.sync_answer_delay_max_s != 0.0 && p.sync_answer_delay_max_s < p.sync_answer_delay_min_s) {
    m.fail("sync_answer_delay_max_s",
           "sync_answer_delay_max_s is below sync_answer_delay_min_s; "
           "allowed: 0 (a fixed delay of the minimum) or at least it");
  }
  p.random_seed =
      static_cast<std::uint64_t>(m.integer_or("random_seed", static_cast<std::int64_t>(p.random_seed), 0, 0xFFFFFFFF));
}

/// `behaviour`: the profile's values, each key overriding one.
void read_behaviour(YamlMap m, DriveProfile& p) {
  const auto u32 = [&](std::string_view key, std::uint32_t fallback) {
    return static_cast<std::uint32_t>(m.integer_or(key, fallback, 0, 0xFFFFFFFF));
  };
  p.device_type = u32("device_type", p.device_type);
  p.vendor_id = u32("vendor_id", p.vendor_id);
  p.product_code = u32("product_code", p.product_code);
  p.revision = u32("revision", p.revision);
  p.device_name = m.string_or("device_name", p.device_name);
  if (p.device_name.empty() || p.device_name.size() > 64) {
    m.fail("device_name", "device_name must be 1..64 characters");
  }
  p.sdo_size_indicated = m.boolean_or("sdo_size_indicated", p.sdo_size_indicated);
  p.velocity_unit = u32("velocity_unit", p.velocity_unit);
  if (p.velocity_unit != 0 && !valid_velocity_unit(p.velocity_unit)) {
    m.fail("velocity_unit", "velocity_unit " + can::hex(p.velocity_unit, 8) +
                                " is not one this drive reports in; allowed: 0 (increments/s, "
                                "no 0x60A9) or 0xEEB4TT00 with EE a power of ten -9..9, TT 0x47 "
                                "(minute) or 0x03 (second), e.g. 0x00B44700 = 1 rpm");
  }
  p.max_torque_permille =
      static_cast<std::uint16_t>(m.integer_or("max_torque_permille", p.max_torque_permille, 0, 0xFFFF));
  p.rated_torque_written_by_master = m.boolean_or("rated_torque_written_by_master", p.rated_torque_written_by_master);
  p.supported_drive_modes = u32("supported_drive_modes", p.supported_drive_modes);
  if ((p.supported_drive_modes & (1u << 9)) == 0) {
    m.fail("supported_drive_modes",
           "supported_drive_modes must have bit 9 (CST): this is a "
           "torque drive");
  }
  p.mode_switch_delay_s = m.number_or("mode_switch_delay_s", p.mode_switch_delay_s, {0.0, 60.0});
  p.pending_mode_display =
      m.choice_or("pending_mode_display",
                  p.pending_mode_display == PendingModeDisplay::previous ? "previous" : "minus_one",
                  {"previous", "minus_one"}) == "previous"
          ? PendingModeDisplay::previous
          : PendingModeDisplay::minus_one;
  const std::vector<std::string> follow{"never", "always", "needs_timing"};
  const std::string follow_bit = m.choice_or("follow_bit", follow[static_cast<std::size_t>(p.follow_bit)], follow);
  p.follow_bit = follow_bit == "never"    ? FollowBit::never
                 : follow_bit == "always" ? FollowBit::always
                                          : FollowBit::needs_timing;
  p.sync_watchdog = m.boolean_or("sync_watchdog", p.sync_watchdog);
  p.quick_stop_option = static_cast<std::int16_t>(m.integer_or("quick_stop_option", p.quick_stop_option, 0, 6));
  if (p.quick_stop_option == 3 || p.quick_stop_option == 4) {
    m.fail("quick_stop_option",
           "quick_stop_option 3 and 4 (current / voltage limit ramps) are not "
           "supported; allowed: 0, 1, 2, 5, 6");
  }
  p.abort_connection_option =
      static_cast<std::int16_t>(m.integer_or("abort_connection_option", p.abort_connection_option, 0, 3));
  p.slow_down_deceleration_rad_s2 =
      m.number_or("slow_down_deceleration_rad_s2", p.slow_down_deceleration_rad_s2, {0.0, 1e6});
  p.quick_stop_deceleration_rad_s2 =
      m.number_or("quick_stop_deceleration_rad_s2", p.quick_stop_deceleration_rad_s2, {0.0, 1e6});
  p.brake_gain_nm_s_rad = m.number_or("brake_gain_nm_s_rad", p.brake_gain_nm_s_rad, {0.0, 1e6, true, false});
  const std::vector<std::string> exponent{"writable", "read_only", "only_minus_3"};
  const std::string interpolation =
      m.choice_or("interpolation_exponent", exponent[static_cast<std::size_t>(p.interpolation_exponent)], exponent);
  p.interpolation_exponent = interpolation == "writable"    ? InterpolationExponent::writable
                             : interpolation == "read_only" ? InterpolationExponent::read_only
                                                            : InterpolationExponent::only_minus_3;
  read_imperfections(m, p);
  if (m.has("heartbeat_consumers")) {
    const YamlList list = m.list("heartbeat_consumers");
    if (list.size() > kHeartbeatConsumers) list.fail("at most 4 heartbeat consumers");
    p.heartbeat_consumers = {};
    for (std::size_t i = 0; i < list.size(); ++i) {
      YamlMap c = list.map(i);
      const auto node = c.integer("node_id", can::NodeId::kMin, can::NodeId::kMax);
      const auto time_ms = c.integer("time_ms", 1, 0xFFFF);
      for (std::size_t j = 0; j < i; ++j) {
        if (((p.heartbeat_consumers[j] >> 16) & 0xFF) == static_cast<std::uint32_t>(node)) {
          c.fail("node_id", "node " + std::to_string(node) + " is watched twice; allowed: once");
        }
      }
      c.finish();
      p.heartbeat_consumers[i] = static_cast<std::uint32_t>(node << 16 | time_ms);
    }
  }
  if (m.has("boot_warnings")) {
    const YamlList list = m.list("boot_warnings");
    if (list.size() > 4) list.fail("at most 4 boot warnings");
    p.boot_warnings.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      p.boot_warnings.push_back(static_cast<std::uint16_t>(list.integer(i, 1, 0xFFFF)));
    }
  }
  const bool has_unit = p.velocity_unit != 0;
  if (m.has("rpdos")) p.rpdos = read_pdos(m, "rpdos", PdoDirection::receive, has_unit);
  if (m.has("tpdos")) p.tpdos = read_pdos(m, "tpdos", PdoDirection::transmit, has_unit);
  m.finish();
}

/// `arm:` as jointd reads it (config/arm_config.hpp: the same keys, errors and relative paths), without
/// the joints' nodes (checked in load_simdrive_config). The drive's arm is the simulated one:
/// arm.plant_urdf where it is given.
SimArmConfig read_sim_arm(YamlMap& root) {
  const ArmConfig arm = *read_arm(root);
  if (arm.pendulum_controller)
    YamlMap(root).map("arm").fail("controller_model",
                                  "pendulums is for jointsim scenarios (a comparison); allowed: urdf");
  SimArmConfig sim;
  for (const UrdfJoint& j : arm.plant->joints()) sim.joint_names.push_back(j.name);
  sim.model = arm.plant->clone();
  sim.initial_rad.assign(sim.model->dof(), 0.0);
  return sim;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

DriveSettings read_node(YamlMap& m, const DriveProfile& profile) {
  DriveSettings node{.node_id = *can::NodeId::from(
                         static_cast<int>(m.integer_or("node_id", 1, can::NodeId::kMin, can::NodeId::kMax)))};
  node.rated_torque_mnm = static_cast<std::uint32_t>(
      m.integer_or("rated_torque_mnm", node.rated_torque_mnm, 1, std::numeric_limits<std::uint32_t>::max()));
  node.increments_per_revolution = static_cast<std::uint32_t>(
      m.integer_or("increments_per_revolution", node.increments_per_revolution, 1, kMaxIncrementsPerRevolution));
  node.initial_position_rad = m.number_or("initial_position_rad", 0.0, kAngleRange);
  if (m.has("plant")) node.plant = read_pendulum(m.map("plant"));
  node.profile = profile;
  return node;
}

DriveTiming read_timing(YamlMap& m) {
  DriveTiming t;
  t.clock = m.choice_or("mode", "lockstep", {"lockstep", "realtime"}) == "lockstep" ? PlantClock::lockstep
                                                                                    : PlantClock::realtime;
  t.period_s = m.number_or("period_s", t.period_s, {0.0, 1.0, true, false});
  // At least one period: a timeout shorter than the SYNC period would fire every cycle.
  t.sync_timeout_s = m.number_or("sync_timeout_s", t.sync_timeout_s, {t.period_s, 60.0, true, false});
  t.heartbeat_ms = static_cast<std::uint16_t>(m.integer_or("heartbeat_ms", t.heartbeat_ms, 0, 0xFFFF));
  t.plant_substeps = static_cast<int>(m.integer_or("plant_substeps", t.plant_substeps, 1, 1000));
  return t;
}

}  // namespace

SimDriveConfig load_simdrive_config(const std::string& path) {
  YamlMap root = load_yaml_file(path);
  SimDriveConfig config;
  config.timing = read_timing(root);
  DriveProfile profile = root.choice_or("profile", "friendly", {"friendly", "as_shipped"}) == "friendly"
                             ? DriveProfile{}
                             : DriveProfile::as_shipped();
  if (root.has("behaviour")) read_behaviour(root.map("behaviour"), profile);
  if (root.has("arm")) {
    if (config.timing.clock != PlantClock::lockstep) {
      root.fail("arm", "a coupled arm runs in mode lockstep only; allowed: mode: lockstep, or no arm");
    }
    config.arm = read_sim_arm(root);
  }
  const std::vector<std::string> arm_joints = config.arm ? config.arm->joint_names : std::vector<std::string>{};
  std::vector<bool> arm_joint_served(arm_joints.size(), false);
  if (root.has("nodes")) {
    YamlList nodes = root.list("nodes");
    if (nodes.size() == 0) nodes.fail("at least one node is needed");
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      YamlMap node = nodes.map(i);
      DriveSettings settings = read_node(node, profile);
      const std::string interface = node.string_or("interface", "");
      for (std::size_t k = 0; k < config.nodes.size(); ++k) {
        if (config.nodes[k].node_id == settings.node_id && config.interfaces[k] == interface) {
          node.fail("node_id", "node " + std::to_string(settings.node_id.value()) + " is configured twice" +
                                   (interface.empty() ? "" : " on interface " + interface) +
                                   "; allowed: each node-ID once per interface");
        }
      }
      if (config.arm) {
        if (node.has("plant")) node.fail("plant", "with arm: the load is the arm; allowed: no plant");
        if (!node.has("joint")) {
          node.fail("joint", "missing required key 'joint' (with arm: the URDF joint this node drives, one of " +
                                 joined(arm_joints) + ")");
        }
        const std::string joint = node.string("joint");
        const auto at = std::find(arm_joints.begin(), arm_joints.end(), joint);
        if (at == arm_joints.end()) {
          node.fail("joint", "'" + joint + "' is no driven joint of the arm; allowed: " + joined(arm_joints));
        }
        settings.arm_joint = static_cast<std::size_t>(at - arm_joints.begin());
        if (arm_joint_served[settings.arm_joint]) {
          node.fail("joint", "joint '" + joint + "' has a node already; allowed: one node per joint");
        }
        arm_joint_served[settings.arm_joint] = true;
        config.arm->initial_rad[settings.arm_joint] = settings.initial_position_rad;
      }
      node.finish();
      config.nodes.push_back(settings);
      config.interfaces.push_back(interface);
    }
  } else {
    if (config.arm) root.fail("arm", "with arm: every driven joint needs a node in nodes (joint: NAME)");
    config.nodes.push_back(DriveSettings{.node_id = *can::NodeId::from(1), .profile = profile});
    config.interfaces.emplace_back();
  }
  for (std::size_t j = 0; j < arm_joints.size(); ++j) {
    if (!arm_joint_served[j]) {
      root.fail("nodes", "joint '" + arm_joints[j] + "' of the arm has no node; allowed: one node per driven joint (" +
                             joined(arm_joints) + ")");
    }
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
