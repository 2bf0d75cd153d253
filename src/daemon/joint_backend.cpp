#include "daemon/joint_backend.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "daemon/feedback_budget.hpp"
#include "hal/sim/sim_bus.hpp"
#include "util/time_conversion.hpp"

namespace jointd {

namespace {

hal::EnableGuard enable_guard(const FaultSettings& f) {
  return {f.max_enable_velocity_rad_s, seconds_to_ns(f.max_enable_wait_s)};
}

class SimBackend final : public JointBackend {
 public:
  explicit SimBackend(const DaemonConfig& c)
      : bus_(joints(c), c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps, enable_guard(c.faults),
             c.arm_plant) {}
  hal::JointBus& bus() noexcept override { return bus_; }

 private:
  static std::vector<hal::SimJointSetup> joints(const DaemonConfig& c) {
    std::vector<hal::SimJointSetup> joints;
    for (const DaemonJoint& j : c.joints) joints.push_back({j.plant, j.trajectory.initial_position_rad, j.name});
    return joints;
  }
  hal::SimBus bus_;
};

class CanBackend final : public JointBackend {
 public:
  explicit CanBackend(const DaemonConfig& c) : config_(c), arm_(cia402_buses(c), bus_of_joints(c)) {
    // Each bus's load and timing is in the config's notes and warnings (check_bus_timing),
    // which jointd logs at start-up.
  }
  hal::JointBus& bus() noexcept override { return arm_; }

  void log_configured() const override {
    spdlog::info("drives configured: {}", arm_.setup_report());
    for (std::size_t j = 0; j < config_.joints.size(); ++j)
      spdlog::info("joint {}: drive node {} ready, rated torque {:.3f} N·m, torque limit {:.3f} N·m",
                   config_.joints[j].name, config_.joints[j].drive.node_id, arm_.rated_torque_nm(j),
                   config_.joints[j].limits.max_torque_nm);
  }

  std::chrono::nanoseconds fix_feedback_budget() override {
    budget_ = can_feedback_budget(config_, arm_);
    return budget_.budget;
  }

  void log_enabled() const override {
    if (const auto warning = arm_.budget_warning()) spdlog::warn("CAN: {}", *warning);
    spdlog::info("CAN feedback budget {:.0f} us after SYNC ({})", 1e-3 * static_cast<double>(budget_.budget.count()),
                 budget_.how);
    if (budget_.warning) spdlog::warn("CAN: {}", *budget_.warning);
    spdlog::info("CAN drive latency: {}", arm_.latency_report(budget_.budget));
  }

  void log_stopped() const override { spdlog::info("drives stopped: {}", arm_.stop_report()); }

  void log_run_end() const override {
    if (arm_.bus_count() < 2) return;
    const can::SyncSkew& s = arm_.sync_skew();
    spdlog::info(
        "SYNC skew between the {} CAN buses: max {:.1f} us, mean {:.1f} us over {} ticks (first to last SYNC sent)",
        arm_.bus_count(), 1e-3 * static_cast<double>(s.max().count()), 1e-3 * static_cast<double>(s.mean().count()),
        s.samples());
  }

  std::vector<std::string> drive_locations() const override {
    std::vector<std::string> where(arm_.joint_count());
    for (std::size_t j = 0; j < where.size(); ++j) {
      const can::DriveLocation l = arm_.where(j);
      where[j] = "bus " + std::string(l.bus_name) + ", node " + std::to_string(l.node.value());
    }
    return where;
  }

  std::optional<BusSummary> bus_summary() const override {
    const can::MatchingCounts m = arm_.matching_counts();
    return BusSummary{m.missed_syncs, m.late_answers, m.duplicate_tpdos, m.pdo_length_exceeded,
                      m.short_tpdos,  m.rx_dropped,   m.rx_drop_ticks};
  }

 private:
  const DaemonConfig& config_;
  can::Cia402Arm arm_;
  FeedbackBudget budget_;
};

}  // namespace

can::Cia402BusSetup cia402_setup(const DaemonConfig& c, std::size_t bus) {
  const CanBusSettings& b = c.can.buses.at(bus);
  can::Cia402BusSetup s;
  s.interface = b.interface;
  s.name = b.name;
  s.period = seconds_to_ns(c.control_period_s);
  s.enable_guard = enable_guard(c.faults);
  if (c.can.feedback_budget_s) s.feedback_budget = seconds_to_ns(*c.can.feedback_budget_s);
  s.drive_latency = seconds_to_ns(c.can.drive_latency_or_assumed_s());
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

std::vector<can::Cia402BusSetup> cia402_buses(const DaemonConfig& c) {
  std::vector<can::Cia402BusSetup> buses;
  for (std::size_t b = 0; b < c.can.buses.size(); ++b) buses.push_back(cia402_setup(c, b));
  return buses;
}

std::vector<std::size_t> bus_of_joints(const DaemonConfig& c) {
  std::vector<std::size_t> bus_of_joint;
  for (const DaemonJoint& j : c.joints) bus_of_joint.push_back(j.drive.bus);
  return bus_of_joint;
}

FeedbackBudget can_feedback_budget(const DaemonConfig& c, const can::Cia402Arm& arm) {
  BudgetRule rule;
  rule.period = seconds_to_ns(c.control_period_s);
  // The master's budget: the configured one, or the mapping's bus time + can.drive_latency_s
  // (without it, + the assumed latency: the floor of the derived budget).
  if (c.can.feedback_budget_s || c.can.drive_latency_s) {
    rule.configured = arm.feedback_budget();
    rule.configured_by =
        c.can.feedback_budget_s ? "can.feedback_budget_s" : "the mapping's bus time and can.drive_latency_s";
  } else {
    rule.floor = arm.feedback_budget();
  }
  rule.virtual_buses =
      std::all_of(c.can.buses.begin(), c.can.buses.end(), [](const CanBusSettings& b) { return b.is_virtual; });
  std::vector<MeasuredLatency> measured;
  for (std::size_t j = 0; j < arm.joint_count(); ++j) {
    const can::DriveLocation l = arm.where(j);
    measured.push_back({"bus " + std::string(l.bus_name) + ", node " + std::to_string(l.node.value()),
                        arm.status(j).enabling_latency_max});
  }
  return fix_feedback_budget(rule, measured);
}

std::unique_ptr<JointBackend> make_backend(const DaemonConfig& c) {
  if (c.backend == Backend::can) return std::make_unique<CanBackend>(c);
  return std::make_unique<SimBackend>(c);
}

}  // namespace jointd
