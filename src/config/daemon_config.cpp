#include "config/daemon_config.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <unistd.h>

#include "config/adaptation_config.hpp"
#include "config/arm_config.hpp"
#include "config/arm_trajectory_config.hpp"
#include "config/config_kind.hpp"
#include "config/config_paths.hpp"
#include "config/drive_eds.hpp"
#include "config/joint_config.hpp"
#include "config/yaml_reader.hpp"
#include "hal/can/bus_timing.hpp"
#include "model/command_delay.hpp"
#include "model/joint_array.hpp"
#include "model/pendulum_arm.hpp"
#include "util/identifier.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

namespace {

constexpr std::array<NamedValue<RealtimePolicy>, 3> kRealtimePolicies{
    {{"enforce", RealtimePolicy::enforce}, {"ignore", RealtimePolicy::ignore}, {"none", RealtimePolicy::none}}};
constexpr std::array<NamedValue<can::NmtOnStop>, 3> kNmtOnStop{{{"pre_operational", can::NmtOnStop::pre_operational},
                                                                {"stop", can::NmtOnStop::stop},
                                                                {"none", can::NmtOnStop::none}}};
constexpr std::array<NamedValue<can::AbortConnectionOption>, 4> kAbortConnectionOptions{
    {{"none", can::AbortConnectionOption::none},
     {"fault", can::AbortConnectionOption::fault},
     {"disable_voltage", can::AbortConnectionOption::disable_voltage},
     {"quick_stop", can::AbortConnectionOption::quick_stop}}};
constexpr std::array<NamedValue<DaemonMode>, 2> kModes{
    {{"oneshot", DaemonMode::oneshot}, {"service", DaemonMode::service}}};
constexpr std::array<NamedValue<OnComplete>, 3> kOnComplete{{{"hold", OnComplete::hold},
                                                             {"controlled_stop", OnComplete::controlled_stop},
                                                             {"quick_stop", OnComplete::quick_stop}}};
enum class MappingName { standard, compact };
constexpr std::array<NamedValue<AfterControlledStop>, 2> kAfterControlledStop{
    {{"disable", AfterControlledStop::disable}, {"hold", AfterControlledStop::hold}}};
constexpr std::array<NamedValue<MappingName>, 2> kMappings{
    {{"default", MappingName::standard}, {"compact", MappingName::compact}}};
constexpr std::array<NamedValue<Backend>, 2> kBackends{{{"sim", Backend::sim}, {"can", Backend::can}}};

RealtimeSettings read_realtime(YamlMap m, double control_period_s) {
  RealtimeSettings r;
  r.policy = enum_choice_or(m, "policy", r.policy, kRealtimePolicies);
  r.priority = static_cast<int>(m.integer_or("priority", r.priority, 1, 99));
  r.spin_us = static_cast<int>(m.integer_or("spin_us", r.spin_us, 0, 500));
  // The loop's core is busy for spin_us of every period: at least half of it stays for the rest.
  const long half_period_us = std::lround(control_period_s * 1e6 / 2);
  if (r.spin_us >= half_period_us)
    m.fail("spin_us", std::to_string(r.spin_us) + " us is not less than half the control period (" +
                          std::to_string(half_period_us) + " us); allowed: 0 (off) to " +
                          std::to_string(half_period_us - 1));
  if (m.has("cpu_affinity")) {
    YamlList cpus = m.list("cpu_affinity");
    // A CPU this machine does not have would only fail when the loop thread is pinned: found
    // here, so that --check-config reports it with its position.
    const long machine_cpus = std::max(1L, ::sysconf(_SC_NPROCESSORS_CONF));
    for (std::size_t i = 0; i < cpus.size(); ++i) r.cpu_affinity.push_back(static_cast<int>(cpus.integer(i, 0, 1023)));
    for (std::size_t i = 0; i < cpus.size(); ++i)
      if (r.cpu_affinity[i] >= machine_cpus)
        cpus.fail_at(i, "CPU " + std::to_string(r.cpu_affinity[i]) + " is not on this machine; allowed: 0 to " +
                            std::to_string(machine_cpus - 1) + " (it has " + std::to_string(machine_cpus) + " CPUs)");
  }
  m.finish();
  return r;
}

OverrunSettings read_overrun(YamlMap m) {
  OverrunSettings o;
  // 0 turns a limit off (lock-step simulations, where the wall clock does not matter).
  o.max_consecutive = static_cast<int>(m.integer_or("max_consecutive", o.max_consecutive, 0, 1'000'000));
  o.window_ticks = static_cast<int>(m.integer_or("window_ticks", o.window_ticks, 1, 1024));
  o.max_in_window = static_cast<int>(m.integer_or("max_in_window", o.max_in_window, 0, o.window_ticks));
  m.finish();
  return o;
}

constexpr std::uint64_t kMinTelemetryMaxBytes = std::uint64_t{1} << 20;

TelemetrySettings read_telemetry(YamlMap m) {
  TelemetrySettings t;
  // Relative to the config file, not the working directory (config/config_paths.hpp).
  t.csv_path = resolve_config_path(m.where().file(), m.string_or("csv_path", ""));
  t.ring_capacity_samples =
      static_cast<int>(m.integer_or("ring_capacity_samples", t.ring_capacity_samples, 64, 1 << 20));
  // A cap below a few ticks' rows would rotate at every tick: 0 (none), or 1 MiB up to 1 TiB.
  t.max_bytes = static_cast<std::uint64_t>(m.integer_or("max_bytes", 0, 0, std::int64_t{1} << 40));
  if (t.max_bytes != 0 && t.max_bytes < kMinTelemetryMaxBytes)
    m.fail("max_bytes", "is " + std::to_string(t.max_bytes) + "; allowed: 0 (no cap) or " +
                            std::to_string(kMinTelemetryMaxBytes) + " (1 MiB) to 2^40 bytes");
  t.every_n_ticks = static_cast<std::uint32_t>(m.integer_or("every_n_ticks", t.every_n_ticks, 1, 1'000'000));
  m.finish();
  return t;
}

SimBackendSettings read_sim(YamlMap m) {
  SimBackendSettings s;
  s.delay_ticks = static_cast<int>(m.integer_or("delay_ticks", s.delay_ticks, 0, kMaxDelayTicks));
  s.plant_substeps = static_cast<int>(m.integer_or("plant_substeps", s.plant_substeps, 1, 1000));
  m.finish();
  return s;
}

constexpr std::size_t kMaxBusNameBytes = 15;  // short: it names the bus in every fault and log line

// The keys of one bus: an entry of can.buses, or the can: block itself when there is one bus.
constexpr std::array<std::string_view, 4> kBusKeys = {"interface", "bitrate_bit_s", "sync_counter_overflow", "virtual"};

void read_bus_keys(YamlMap& m, CanBusSettings& b) {
  b.interface = m.string("interface");
  // The kernel's rule for network device names (dev_valid_name), so that a bad name is a config
  // error here rather than "does not exist" at start-up.
  const bool valid_interface = !b.interface.empty() && b.interface.size() <= 15 && b.interface != "." &&
                               b.interface != ".." && std::none_of(b.interface.begin(), b.interface.end(), [](char ch) {
                                 return ch == '/' || ch == ':' || std::isspace(static_cast<unsigned char>(ch));
                               });
  if (!valid_interface)
    m.fail("interface", "value '" + b.interface +
                            "' is not an interface name; allowed: 1 to 15 characters, none of them '/', ':' or "
                            "whitespace, not '.' or '..'");
  b.bitrate_bit_s = m.number_or("bitrate_bit_s", b.bitrate_bit_s, {10e3, 1e6});
  if (m.has("sync_counter_overflow")) {
    b.sync_counter_overflow = static_cast<int>(m.integer("sync_counter_overflow", 0, 240));
    if (*b.sync_counter_overflow == 1)
      m.fail("sync_counter_overflow", "value 1 is reserved; allowed: 0 (SYNC without a counter) or 2 … 240");
  }
  b.is_virtual = m.boolean_or("virtual", b.is_virtual);
}

std::vector<CanBusSettings> read_buses(YamlMap& can) {
  if (!can.has("buses")) {
    CanBusSettings only;
    read_bus_keys(can, only);
    only.name = only.interface;
    return {only};
  }
  for (std::string_view key : kBusKeys)
    if (can.has(key))
      can.fail(key, "with can.buses each bus has its own " + std::string(key) +
                        "; allowed: put it in the buses' entries (can.buses[].interface, bitrate_bit_s, "
                        "sync_counter_overflow, virtual)");
  YamlList list = can.list("buses");
  if (list.size() == 0 || list.size() > kMaxJoints)
    list.fail("expected 1 to " + std::to_string(kMaxJoints) + " buses, got " + std::to_string(list.size()));
  std::vector<CanBusSettings> buses;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YamlMap e = list.map(i);
    CanBusSettings b;
    b.name = e.string("name");
    if (!is_identifier(b.name, kMaxBusNameBytes))
      e.fail("name", "value '" + b.name + "' is not a bus name; allowed: 1 to 15 letters, digits, '_' or '-'");
    read_bus_keys(e, b);
    for (const CanBusSettings& other : buses) {
      if (other.name == b.name) e.fail("name", "duplicate bus name '" + b.name + "'; allowed: a name no other bus has");
      if (other.interface == b.interface)
        e.fail("interface",
               "interface '" + b.interface + "' is already bus '" + other.name + "'s; allowed: one bus per interface");
    }
    e.finish();
    buses.push_back(b);
  }
  return buses;
}

CanBackendSettings read_can(YamlMap m) {
  CanBackendSettings c;
  c.buses = read_buses(m);
  if (m.has("feedback_budget_s")) c.feedback_budget_s = m.number("feedback_budget_s", {1e-5, 1.0});
  if (m.has("drive_latency_s")) c.drive_latency_s = m.number("drive_latency_s", {0.0, 0.1});
  c.boot_timeout_s = m.number_or("boot_timeout_s", c.boot_timeout_s, {0.01, 60.0});
  c.sdo_timeout_s = m.number_or("sdo_timeout_s", c.sdo_timeout_s, {0.001, 10.0});
  c.sdo_retries = static_cast<int>(m.integer_or("sdo_retries", c.sdo_retries, 0, 10));
  c.state_timeout_s = m.number_or("state_timeout_s", c.state_timeout_s, {0.001, 10.0});
  c.mode_switch_timeout_s = m.number_or("mode_switch_timeout_s", c.mode_switch_timeout_s, {0.01, 60.0});
  c.heartbeat_producer_ms = static_cast<int>(m.integer_or("heartbeat_producer_ms", c.heartbeat_producer_ms, 0, 65535));
  c.tpdo_event_timer_ms = static_cast<int>(m.integer_or("tpdo_event_timer_ms", c.tpdo_event_timer_ms, 0, 65535));
  c.tpdo_inhibit_time_100us =
      static_cast<int>(m.integer_or("tpdo_inhibit_time_100us", c.tpdo_inhibit_time_100us, 0, 65535));
  c.rpdo_deadline_periods = static_cast<int>(m.integer_or("rpdo_deadline_periods", c.rpdo_deadline_periods, 0, 1000));
  c.emcy_inhibit_time_100us =
      static_cast<int>(m.integer_or("emcy_inhibit_time_100us", c.emcy_inhibit_time_100us, 0, 65535));
  c.master_node_id = static_cast<int>(m.integer_or("master_node_id", c.master_node_id, 1, 127));
  c.master_heartbeat_ms = static_cast<int>(m.integer_or("master_heartbeat_ms", c.master_heartbeat_ms, 0, 10000));
  // Three periods: two heartbeats may be lost or late (a non-real-time thread on a loaded
  // machine) before the drive stops; CiA 301 wants the consumer time above the producer's.
  const int consumer_default = c.master_heartbeat_ms > 0 ? 3 * c.master_heartbeat_ms : 0;
  c.drive_consumer_time_ms = static_cast<int>(m.integer_or("drive_consumer_time_ms", consumer_default, 0, 65535));
  if (c.master_heartbeat_ms == 0 && c.drive_consumer_time_ms > 0)
    m.fail("drive_consumer_time_ms",
           "a drive cannot watch a heartbeat jointd does not send (master_heartbeat_ms: 0); "
           "allowed: 0, or set master_heartbeat_ms");
  if (c.master_heartbeat_ms > 0 && c.drive_consumer_time_ms > 0 && c.drive_consumer_time_ms <= c.master_heartbeat_ms)
    m.fail("drive_consumer_time_ms", "value " + std::to_string(c.drive_consumer_time_ms) +
                                         " is not above master_heartbeat_ms (" + std::to_string(c.master_heartbeat_ms) +
                                         "): every drive would stop between two heartbeats; allowed: 0 (off) or > " +
                                         std::to_string(c.master_heartbeat_ms) + " (3 × is the default)");
  c.max_bad_io_ticks = static_cast<int>(m.integer_or("max_bad_io_ticks", c.max_bad_io_ticks, 1, 1000));
  c.max_missed_syncs = static_cast<int>(m.integer_or("max_missed_syncs", c.max_missed_syncs, 1, 1000));
  c.missed_window_syncs = static_cast<int>(m.integer_or("missed_window_syncs", c.missed_window_syncs, 1, 100000));
  c.max_missed_in_window = static_cast<int>(m.integer_or("max_missed_in_window", c.max_missed_in_window, 0, 100000));
  if (c.max_missed_in_window >= c.missed_window_syncs)
    m.fail("max_missed_in_window", "value " + std::to_string(c.max_missed_in_window) +
                                       " is not below missed_window_syncs (" + std::to_string(c.missed_window_syncs) +
                                       "): the window bound could never trip; allowed: 0 to " +
                                       std::to_string(c.missed_window_syncs - 1));
  c.nmt_on_stop = enum_choice_or(m, "nmt_on_stop", c.nmt_on_stop, kNmtOnStop);
  m.finish();
  return c;
}

// A u32 that is usually given in hex (0x00B44700); YAML integers (decimal, 0x…) are taken.
std::uint32_t read_u32(YamlMap& m, std::string_view key) {
  return static_cast<std::uint32_t>(m.integer(key, 0, 0xFFFFFFFFLL));
}

// velocity_unit: auto | increments_per_s | rpm | a 0x60A9 code.
void read_velocity_unit(YamlMap& m, can::DriveSetup& d) {
  if (!m.has("velocity_unit")) return;  // auto: 0x60A9, or increments per second without it
  std::string text;
  {
    YamlMap copy = m;  // a code is an integer, a name a string: look before reading
    text = copy.string("velocity_unit");
  }
  if (text == "auto") {
    m.string("velocity_unit");
    return;
  }
  d.velocity_source = can::VelocitySource::configured;
  if (text == "increments_per_s" || text == "rpm") {
    m.string("velocity_unit");
    d.velocity_unit = text == "rpm" ? can::kVelocityRpm : can::kVelocityIncrementsPerSecond;
    return;
  }
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])))
    m.fail("velocity_unit", "value '" + text +
                                "' is not allowed; allowed: auto, increments_per_s, rpm or a 0x60A9 code "
                                "such as 0x00B44700");
  d.velocity_unit = read_u32(m, "velocity_unit");
  if (!can::velocity_unit_rad_s(d.velocity_unit, d.increments_per_revolution)) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%08X", static_cast<unsigned>(d.velocity_unit));
    m.fail("velocity_unit", std::string("0x60A9 code ") + code +
                                " is not one jointd converts; allowed: revolutions (0xB4) per second (0x03) or minute "
                                "(0x47) times 10^-9 … 10^9 (0xFDB44700 = 0.001 rpm), increments_per_s, rpm");
  }
}

can::MappedObject read_mapped_object(YamlList& objects, std::size_t i) {
  if (objects.is_map(i)) {
    YamlMap o = objects.map(i);
    can::MappedObject e;
    e.index = static_cast<std::uint16_t>(o.integer("index", 0, 0xFFFF));
    e.sub_index = static_cast<std::uint8_t>(o.integer("sub_index", 0, 0xFF));
    e.bits = static_cast<std::uint8_t>(o.integer("bits", 8, 32));
    o.finish();
    return e;
  }
  return can::MappedObject::from_entry(static_cast<std::uint32_t>(objects.integer(i, 0, 0xFFFFFFFFLL)));
}

// One list of PDOs; the COB-ID defaults to the predefined connection set's (base + 0x100 k + n).
std::uint8_t read_pdos(YamlMap& m, std::string_view key, std::uint16_t base, can::NodeId node,
                       std::array<can::PdoLayout, can::kMaxPdos>& out) {
  YamlList pdos = m.list(key);
  if (pdos.size() == 0 || pdos.size() > can::kMaxPdos)
    pdos.fail("expected 1 to 4 PDOs, got " + std::to_string(pdos.size()));
  for (std::size_t k = 0; k < pdos.size(); ++k) {
    YamlMap p = pdos.map(k);
    can::PdoLayout& l = out[k];
    l = {};
    l.cob_id = static_cast<std::uint16_t>(p.integer_or("cob_id", base + 0x100 * k + node.value(), 0x181, 0x57F));
    l.transmission_type =
        static_cast<std::uint8_t>(p.integer_or("transmission_type", can::kTransmissionEverySync, 0, 255));
    YamlList objects = p.list("objects");
    if (objects.size() == 0 || objects.size() > can::kMaxMappedObjects)
      objects.fail("expected 1 to 8 objects, got " + std::to_string(objects.size()));
    for (std::size_t i = 0; i < objects.size(); ++i) l.add(read_mapped_object(objects, i));
    p.finish();
  }
  return static_cast<std::uint8_t>(pdos.size());
}

can::PdoMapping read_mapping(YamlMap m, can::NodeId node) {
  can::PdoMapping mapping;
  mapping.rpdo_count = read_pdos(m, "rpdos", 0x200, node, mapping.rpdos);
  mapping.tpdo_count = read_pdos(m, "tpdos", 0x180, node, mapping.tpdos);
  m.finish();
  return mapping;
}

// drive.bus: required with several buses, optional (and then checked) with one.
std::size_t read_drive_bus(YamlMap& m, const std::vector<CanBusSettings>& buses) {
  std::vector<std::string> names;
  for (const CanBusSettings& b : buses) names.push_back(b.name);
  if (!m.has("bus")) {
    if (buses.size() == 1) return 0;
    std::string allowed;
    for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    m.fail("bus", "missing; allowed: " + allowed + " (with several can.buses each drive names its own)");
  }
  const std::string name = m.choice("bus", names);
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

DriveSettings read_drive(YamlMap m, const std::vector<CanBusSettings>& buses) {
  DriveSettings out;
  can::DriveSetup& d = out.setup;
  out.bus = read_drive_bus(m, buses);
  out.node_id = static_cast<int>(m.integer("node_id", 1, 127));
  if (m.has("eds")) {
    std::filesystem::path eds = m.string("eds");
    if (eds.is_relative()) eds = std::filesystem::path(m.where().file()).parent_path() / eds;
    out.eds_path = eds.string();
  }
  d.node = *can::NodeId::from(out.node_id);
  d.increments_per_revolution = static_cast<double>(m.integer("increments_per_revolution", 1, 1LL << 31));
  d.gear_ratio = m.number_or("gear_ratio", 1.0, {0.0, 1e6, true, false});
  d.direction = static_cast<int>(m.integer_or("direction", 1, -1, 1));
  if (d.direction == 0) m.fail("direction", "value '0' is not allowed; allowed: 1 or -1");
  d.zero_at_start = m.boolean_or("zero_at_start", false);
  if (m.has("position_offset_inc")) {
    if (d.zero_at_start)
      m.fail("position_offset_inc", "give either position_offset_inc or zero_at_start: true, not both");
    d.position_offset_inc = static_cast<std::int32_t>(m.integer("position_offset_inc", INT32_MIN, INT32_MAX));
  }
  read_velocity_unit(m, d);
  d.rated_torque_mnm = static_cast<std::uint32_t>(m.integer_or("rated_torque_mnm", 0, 0, 0xFFFFFFFFLL));
  if (m.has("expected_vendor_id")) d.expected_vendor_id = read_u32(m, "expected_vendor_id");
  if (m.has("expected_product_code")) d.expected_product_code = read_u32(m, "expected_product_code");
  d.follows_command_bit = m.boolean_or("follows_command_bit", d.follows_command_bit);
  if (m.has("quick_stop_option_code"))
    d.quick_stop_option_code = static_cast<std::int16_t>(m.integer("quick_stop_option_code", INT16_MIN, INT16_MAX));
  d.abort_connection =
      enum_choice_or(m, "abort_connection_option", can::AbortConnectionOption::quick_stop, kAbortConnectionOptions);
  d.write_max_torque = m.boolean_or("write_max_torque", d.write_max_torque);
  if (!m.has("mapping"))
    d.mapping = can::default_mapping(d.node);
  else if (m.is_map("mapping"))
    d.mapping = read_mapping(m.map("mapping"), d.node);
  else  // a name: one of the documented mappings (docs/drives.md)
    d.mapping = enum_choice(m, "mapping", kMappings) == MappingName::compact ? can::compact_mapping(d.node)
                                                                             : can::default_mapping(d.node);
  if (const auto e = can::check_mapping(d.mapping)) m.fail("mapping", *e + " (docs/drives.md, \"PDO mapping\")");
  m.finish();
  return out;
}

// The can.* timers every drive gets (docs/drives.md, "Timers"): the RPDO deadline in whole
// milliseconds, rounded up from its periods.
void set_drive_timers(const CanBackendSettings& can, double control_period_s, can::DriveSetup& d) {
  d.tpdo_event_timer_ms = static_cast<std::uint16_t>(can.tpdo_event_timer_ms);
  d.tpdo_inhibit_time_100us = static_cast<std::uint16_t>(can.tpdo_inhibit_time_100us);
  d.rpdo_deadline_ms =
      static_cast<std::uint16_t>(std::ceil(can.rpdo_deadline_periods * control_period_s * 1000.0 - 1e-9));
  d.emcy_inhibit_time_100us = static_cast<std::uint16_t>(can.emcy_inhibit_time_100us);
}

// Each bus's timing budget at load (hal/can/bus_timing.hpp), so that --check-config finds an
// over-full bus without one: refused on a real bus is an error at the bus's entry (or at can:
// with one bus); a virtual bus has no bitrate, so there it is a note of what a real one would do.
void check_buses_timing(DaemonConfig& c, const YamlMap& root) {
  for (std::size_t b = 0; b < c.can.buses.size(); ++b) {
    const CanBusSettings& bus = c.can.buses[b];
    std::vector<can::DriveSetup> drives;
    for (const DaemonJoint& j : c.joints)
      if (j.drive.bus == b) drives.push_back(j.drive.setup);
    const can::BusTimingReport report =
        can::check_bus_timing(bus.name, drives, seconds_to_ns(c.control_period_s), bus.bitrate_bit_s,
                              static_cast<std::uint8_t>(bus.sync_counter_overflow.value_or(0)),
                              seconds_to_ns(c.can.drive_latency_or_assumed_s()));
    if (bus.is_virtual) {
      c.notes.push_back("virtual bus, not enforced: " +
                        (report.refusal ? "a real bus at this bitrate would refuse it: " + *report.refusal
                                        : report.warning.value_or(report.summary)));
    } else if (report.refusal) {
      YamlMap copy = root;  // map() marks keys as read; root stays as it is
      if (c.can.buses.size() == 1 && !copy.map("can").has("buses")) root.fail("can", *report.refusal);
      copy.map("can").list("buses").fail_at(b, *report.refusal);
    } else if (report.warning) {
      c.warnings.push_back(*report.warning);
    } else {
      c.notes.push_back(report.summary);
    }
  }
}

FaultSettings read_faults(YamlMap m) {
  FaultSettings f;
  if (m.has("reactions")) {
    YamlMap r = m.map("reactions");
    const std::vector<std::string> reaction_names(kFaultReactionNames.begin(), kFaultReactionNames.end());
    for (std::size_t i = 0; i < kFaultKindCount; ++i) {
      const auto kind = static_cast<FaultKind>(i);
      const std::string name(to_string(kind));
      if (!r.has(name)) continue;
      const FaultReaction reaction = *fault_reaction_from_string(r.choice(name, reaction_names));
      if (reaction == FaultReaction::controlled_stop && !allows_controlled_stop(kind))
        r.fail(name, "controlled_stop needs working feedback and commands, which " + name +
                         " takes away: use quick_stop or disable");
      f.reactions[i] = reaction;
    }
    r.finish();
  }
  f.controlled_stop_s = m.number_or("controlled_stop_s", f.controlled_stop_s, {0.0, 10.0, true, false});
  f.after_controlled_stop = enum_choice_or(m, "after_controlled_stop", f.after_controlled_stop, kAfterControlledStop);
  f.max_enable_velocity_rad_s = m.number_or("max_enable_velocity_rad_s", f.max_enable_velocity_rad_s, {0.0, 10.0});
  f.max_enable_wait_s = m.number_or("max_enable_wait_s", f.max_enable_wait_s, {0.0, 60.0});
  f.stale_feedback_ticks = static_cast<std::uint32_t>(m.integer_or("stale_feedback_ticks", 0, 0, 100000));
  f.stale_feedback_min_torque_nm =
      m.number_or("stale_feedback_min_torque_nm", f.stale_feedback_min_torque_nm, Range::positive());
  f.auto_retries = static_cast<std::uint32_t>(m.integer_or("auto_retries", 0, 0, 100));
  m.finish();
  return f;
}

}  // namespace

std::size_t DaemonConfig::total_ticks() const {
  std::size_t longest = 0;
  for (const DaemonJoint& j : joints) longest = std::max(longest, trajectory_ticks(j.trajectory, control_period_s));
  return longest + static_cast<std::size_t>(std::llround(hold_s / control_period_s));
}

int DaemonConfig::command_delay_ticks() const noexcept { return backend == Backend::can ? 1 : sim.delay_ticks; }

std::unique_ptr<ArmDynamics> DaemonConfig::controller_dynamics() const {
  if (arm_model) return arm_model->clone();
  std::vector<PendulumParams> models;
  for (const DaemonJoint& j : joints) models.push_back(j.model);
  return std::make_unique<PendulumArm>(std::move(models));
}

DaemonConfig load_daemon_config(const std::string& path) {
  YamlMap root = load_yaml_file(path);
  expect_config_kind(path, ConfigKind::jointd);  // a jointsim or simdrive config says so
  DaemonConfig c;
  c.path = path;
  root.ignore("anchors");
  c.controller = read_controller_mode(root, "controller");
  c.control_period_s = root.number("control_period_s", {1e-4, 0.1});
  c.hold_s = root.number_or("hold_s", 0.0, {0.0, kMaxDurationS});
  c.mode = enum_choice_or(root, "mode", DaemonMode::oneshot, kModes);
  if (c.mode == DaemonMode::service && root.has("on_complete"))
    root.fail("on_complete", "only for mode: oneshot (service mode holds after every move until the next command)");
  c.on_complete = enum_choice_or(root, "on_complete", OnComplete::hold, kOnComplete);
  if (root.has("realtime")) c.realtime = read_realtime(root.map("realtime"), c.control_period_s);
  if (root.has("overrun")) c.overrun = read_overrun(root.map("overrun"));
  if (root.has("telemetry")) c.telemetry = read_telemetry(root.map("telemetry"));
  if (root.has("flight_recorder")) c.flight_recorder = read_flight_recorder_settings(root.map("flight_recorder"));
  c.backend = enum_choice(root, "backend", kBackends);
  if (c.backend == Backend::sim && root.has("sim")) c.sim = read_sim(root.map("sim"));
  if (c.backend == Backend::can) c.can = read_can(root.map("can"));
  if (root.has("faults")) c.faults = read_faults(root.map("faults"));
  c.compensation = read_compensation(root, c.command_delay_ticks());
  const char* other = c.backend == Backend::can ? "sim" : "can";
  if (root.has(other)) root.fail(other, std::string("only for backend ") + other);

  const std::optional<ArmConfig> arm = read_arm(root);
  YamlList joints = root.list("joints");
  if (joints.size() == 0 || joints.size() > kMaxJoints)
    joints.fail("expected 1 to " + std::to_string(kMaxJoints) + " joints, got " + std::to_string(joints.size()));
  std::set<std::string> names;
  const bool arm_trajectory = has_arm_trajectory(root);
  if (arm_trajectory && c.mode == DaemonMode::service)
    root.fail(root.has("arm_moves") ? "arm_moves" : "waypoints",
              "only for mode: oneshot; allowed in mode service: the move and trajectory commands (docs/operating.md)");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    YamlMap j = joints.map(i);
    DaemonJoint joint;
    joint.name = arm ? j.string("name") : j.string_or("name", "joint" + std::to_string(i));
    if (!names.insert(joint.name).second)
      j.fail("name", "duplicate joint name '" + joint.name + "'; allowed: a name no other joint has");
    if (arm) check_arm_joint(j, i, joint.name, *arm);
    const bool oneshot = c.mode == DaemonMode::oneshot;
    if (!oneshot && j.has("trajectory"))
      j.fail("trajectory",
             "mode service holds the measured position and moves on command; allowed: "
             "service.trajectories (named) or move commands");
    if (arm_trajectory && j.has("trajectory"))
      j.fail("trajectory", std::string("the arm's trajectory is the config's ") +
                               (root.has("arm_moves") ? "arm_moves" : "waypoints") +
                               "; allowed: a joint's own trajectory, or arm_moves or waypoints for all");
    const bool own_trajectory = oneshot && !arm_trajectory;
    const CommonJoint common = read_common_joint(j, i,
                                                 {.control_period_s = c.control_period_s,
                                                  .compensation = c.compensation,
                                                  .has_trajectory = own_trajectory,
                                                  // service mode's moves are checked when asked
                                                  // for, the arm's trajectory below
                                                  .check_state_limits = own_trajectory,
                                                  .needs_max_torque = c.backend == Backend::can,
                                                  .has_plant = c.backend == Backend::sim,
                                                  .arm_joint = arm ? &arm->model->joints()[i] : nullptr});
    joint.model = common.model;
    joint.gains = common.gains;
    joint.trajectory = common.trajectory;
    joint.limits = common.limits;
    joint.feasibility = common.feasibility;
    joint.plant = common.plant;
    if (c.backend == Backend::sim) {
      if (j.has("drive")) j.fail("drive", "only for backend can");
    } else {
      joint.drive = read_drive(j.map("drive"), c.can.buses);
      joint.drive.setup.torque_limit_nm = joint.limits.max_torque_nm;
      set_drive_timers(c.can, c.control_period_s, joint.drive.setup);
      if (!joint.drive.eds_path.empty()) check_drive_eds(j.map("drive"), joint.drive, c.can, joint.name, c.notes);
      if (joint.drive.node_id == c.can.master_node_id)
        j.fail("drive", "node_id " + std::to_string(joint.drive.node_id) +
                            " is jointd's own (can.master_node_id, its heartbeat's); allowed: any other node-ID, or "
                            "set can.master_node_id");
      if (j.has("plant")) j.fail("plant", "only for backend sim (the plant is the real arm)");
      // One joint per (bus, node-ID): the same node-ID on two buses is two drives.
      const auto clash = std::find_if(c.joints.begin(), c.joints.end(), [&](const DaemonJoint& earlier) {
        return earlier.drive.bus == joint.drive.bus && earlier.drive.node_id == joint.drive.node_id;
      });
      if (clash != c.joints.end())
        j.fail("drive", "node_id " + std::to_string(joint.drive.node_id) + " is already the drive of joint '" +
                            clash->name + "' (joints[" + std::to_string(clash - c.joints.begin()) + "])" +
                            (c.can.buses.size() > 1 ? " on bus " + c.can.buses[joint.drive.bus].name : "") +
                            "; allowed: one joint per drive");
    }
    j.finish();
    c.joints.push_back(joint);
  }
  if (c.backend == Backend::can)
    for (std::size_t b = 0; b < c.can.buses.size(); ++b)
      if (std::none_of(c.joints.begin(), c.joints.end(), [&](const DaemonJoint& j) { return j.drive.bus == b; })) {
        YamlMap copy = root;  // map() marks keys as read; root stays as it is
        copy.map("can").list("buses").fail_at(b, "no joint's drive.bus is '" + c.can.buses[b].name +
                                                     "'; allowed: a bus with at least one drive (or remove it)");
      }
  if (c.backend == Backend::can) check_buses_timing(c, root);
  std::vector<std::string> joint_names;
  for (const DaemonJoint& j : c.joints) joint_names.push_back(j.name);
  read_arm_joints(root, arm ? &*arm : nullptr, joint_names, c.joints, c.control_period_s, c.compensation);
  if (arm) {
    if (arm->pendulum_controller)
      YamlMap(root).map("arm").fail("controller_model",
                                    "pendulums is for jointsim scenarios (a comparison); allowed: urdf");
    c.arm_model = arm->model;
    c.arm_plant = arm->plant;
  }
  std::vector<PendulumParams> models;
  for (const DaemonJoint& j : c.joints) models.push_back(j.model);
  read_adaptation_and_learning(root, models, c.control_period_s, c.adaptation, c.learning);
  if (c.controller == ControllerMode::feedback && (c.adaptation.enabled || c.learning.enabled()))
    root.fail(c.adaptation.enabled ? "adaptation" : "learning",
              std::string("with controller feedback: ") + kAdaptationNeedsFeedforward);
  // jointsim's learning run starts every repetition at rest at the move's start; a running arm
  // cannot be put back there between the repetitions of a oneshot run.
  if (c.mode == DaemonMode::oneshot && c.learning.enabled())
    root.fail("learning",
              "only for mode: service, where every run of a named trajectory of service.trajectories "
              "is a repetition (docs/operating.md); a oneshot run moves once and cannot bring the arm "
              "back to rest at the move's start for the next repetition; allowed: mode: service, or "
              "learning in a jointsim scenario config (config/adaptive.yaml)");
  check_run_size(c.total_ticks(), c.joints.size(), c.control_period_s, root, "joints");
  if (c.mode == DaemonMode::service) {
    if (root.has("service")) c.service = read_service_settings(root.map("service"), joint_names, c.control_period_s);
  } else if (root.has("service")) {
    root.fail("service", "only for mode: service");
  }
  root.finish();
  return c;
}

}  // namespace jointd
