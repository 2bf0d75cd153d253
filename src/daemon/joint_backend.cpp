#include "daemon/joint_backend.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "hal/sim/sim_bus.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

namespace {

hal::EnableGuard enable_guard(const FaultSettings& f) {
  return {f.max_enable_velocity_rad_s, seconds_to_ns(f.max_enable_wait_s)};
}

}  // namespace

can::Cia402BusSetup cia402_setup(const DaemonConfig& c, std::size_t bus) {
  const CanBusSettings& b = c.can.buses.at(bus);
  can::Cia402BusSetup s;
  s.interface = b.interface;
  s.name = b.name;
  s.period = seconds_to_ns(c.control_period_s);
  s.enable_guard = enable_guard(c.faults);
  if (c.can.feedback_budget_s) s.feedback_budget = seconds_to_ns(*c.can.feedback_budget_s);
  s.drive_latency = seconds_to_ns(c.can.drive_latency_s);
  s.max_missed_syncs = static_cast<std::uint32_t>(c.can.max_missed_syncs);
  s.max_missed_in_window = static_cast<std::uint32_t>(c.can.max_missed_in_window);
  s.missed_window_syncs = static_cast<std::uint32_t>(c.can.missed_window_syncs);
  s.bitrate_bit_s = b.bitrate_bit_s;
  s.boot_timeout = seconds_to_ns(c.can.boot_timeout_s);
  s.sdo_timeout = seconds_to_ns(c.can.sdo_timeout_s);
  s.sdo_retries = static_cast<unsigned>(c.can.sdo_retries);
  s.state_timeout = seconds_to_ns(c.can.state_timeout_s);
  s.heartbeat_producer_ms = static_cast<std::uint16_t>(c.can.heartbeat_producer_ms);
  s.nmt_on_stop = c.can.nmt_on_stop;
  s.master_node = *can::NodeId::from(c.can.master_node_id);
  s.master_heartbeat = std::chrono::milliseconds(c.can.master_heartbeat_ms);
  s.drive_consumer_time_ms = static_cast<std::uint16_t>(c.can.drive_consumer_time_ms);
  s.mode_switch_timeout = seconds_to_ns(c.can.mode_switch_timeout_s);
  if (b.sync_counter_overflow) s.sync_counter_overflow = static_cast<std::uint8_t>(*b.sync_counter_overflow);
  for (const DaemonJoint& j : c.joints)
    if (j.drive.bus == bus) s.drives.push_back(j.drive.setup);
  return s;
}

JointBackend make_backend(const DaemonConfig& c) {
  if (c.backend == Backend::can) {
    std::vector<can::Cia402BusSetup> buses;
    // Each bus's load and timing is in the config's notes and warnings (check_bus_timing),
    // which jointd logs at start-up.
    for (std::size_t b = 0; b < c.can.buses.size(); ++b) buses.push_back(cia402_setup(c, b));
    std::vector<std::size_t> bus_of_joint;
    for (const DaemonJoint& j : c.joints) bus_of_joint.push_back(j.drive.bus);
    auto arm = std::make_unique<can::Cia402Arm>(std::move(buses), std::move(bus_of_joint));
    can::Cia402Arm* raw = arm.get();
    return {std::move(arm), raw};
  }
  std::vector<hal::SimJointSetup> joints;
  for (const DaemonJoint& j : c.joints) joints.push_back({j.plant, j.trajectory.initial_position_rad, j.name});
  return {std::make_unique<hal::SimBus>(std::move(joints), c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps,
                                        enable_guard(c.faults))};
}

std::vector<std::string> drive_locations(const JointBackend& backend) {
  std::vector<std::string> where(backend.bus->joint_count());
  if (!backend.can) return where;
  for (std::size_t j = 0; j < where.size(); ++j) {
    const can::DriveLocation l = backend.can->where(j);
    where[j] = "bus " + std::string(l.bus_name) + ", node " + std::to_string(l.node.value());
  }
  return where;
}

void log_sync_skew(const JointBackend& backend) {
  if (!backend.can || backend.can->bus_count() < 2) return;
  const can::SyncSkew& s = backend.can->sync_skew();
  spdlog::info("SYNC skew between the {} CAN buses: max {:.1f} us, mean {:.1f} us over {} ticks (first to last SYNC sent)",
               backend.can->bus_count(), 1e-3 * static_cast<double>(s.max().count()),
               1e-3 * static_cast<double>(s.mean().count()), s.samples());
}

}  // namespace jointd
