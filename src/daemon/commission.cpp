#include "daemon/commission.hpp"

#include <cstdio>
#include <exception>
#include <ostream>
#include <string>
#include <vector>

#include "daemon/joint_backend.hpp"
#include "hal/can/cia402_state.hpp"
#include "hal/can/eds_check.hpp"
#include "safety/fault.hpp"

namespace jointd {
namespace {

std::string ms(std::chrono::nanoseconds t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f ms", 1e-6 * static_cast<double>(t.count()));
  return b;
}

std::string fixed(double v, const char* format) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// What commissioning left on the drive: its name and identity, the mapping it holds (read back)
// and where that differs from what was written.
void print_held(std::ostream& out, const DaemonConfig& config, const can::Cia402Arm& arm, std::size_t j,
                const can::DriveReadBack& held) {
  const can::DriveLocation at = arm.where(j);
  out << "joint " << config.joints[j].name << " (bus " << at.bus_name << ", node " << static_cast<int>(at.node.value())
      << ")\n";
  const std::string& name = arm.device_name(j);
  out << "  device           " << (name.empty() ? std::string("no name (0x1008)") : "'" + name + "' (0x1008)")
      << "; identity (0x1018) " << can::describe_identity(held) << "\n";
  for (const std::string& line : can::describe_mapping(held.mapping)) out << "  mapping held     " << line << "\n";
  for (const std::string& d : held.differences) out << "  not as written   " << d << "\n";
}

// What the look with the drive disabled found: units, state and position, latency.
void print_observed(std::ostream& out, const DaemonConfig& config, const can::Cia402Arm& arm, std::size_t j) {
  const can::DriveSetup& d = config.joints[j].drive.setup;
  const can::DriveStatus& st = arm.status(j);
  out << "  units            " << fixed(d.increments_per_revolution, "%.0f")
      << " increments per motor revolution, gear " << fixed(d.gear_ratio, "%g") << ", direction " << d.direction
      << ", offset "
      << (d.zero_at_start ? std::string("the reading at start") : std::to_string(d.position_offset_inc) + " increments")
      << ", rated torque " << fixed(arm.rated_torque_nm(j), "%.3f") << " N·m (0x6076)\n";
  char word[8];
  std::snprintf(word, sizeof word, "%04X", st.statusword);
  out << "  now              " << can::cia402::to_string(st.power_state) << " (statusword 0x" << word << "), position "
      << fixed(arm.last_feedback(j).state.position_rad, "%.4f") << " rad\n";
  out << "  SYNC -> TPDO     largest " << ms(st.enabling_latency_max) << " over " << kCommissionObserve.count()
      << " s; answers missed " << st.missed_syncs << ", late " << st.late_answers << ", duplicate "
      << st.duplicate_tpdos << "; EMCYs " << st.emcy_count << ", warnings " << st.warnings << "\n";
}

// The reason for exit 1 when a drive holds another mapping than written; empty when none does.
std::string mapping_differences(const can::Cia402Arm& arm, const std::vector<can::DriveReadBack>& held) {
  std::string reason;
  for (std::size_t j = 0; j < held.size(); ++j) {
    if (held[j].differences.empty()) continue;
    std::string objects;
    for (const std::string& d : held[j].differences) objects += (objects.empty() ? "" : "; ") + d;
    reason += std::string(reason.empty() ? "" : "; ") + "node " + std::to_string(arm.where(j).node.value()) + " on " +
              std::string(arm.where(j).bus_name) + " holds another PDO mapping than written: " + objects;
  }
  return reason;
}

}  // namespace

int run_commission(const DaemonConfig& config, std::ostream& out) {
  if (config.backend != Backend::can) {
    out << "commissioning: the config is backend sim; --commission needs backend can (its drives)\n";
    return kExitConfigError;
  }
  can::Cia402Arm arm(cia402_buses(config), bus_of_joints(config));
  return run_commission(config, arm, out);
}

int run_commission(const DaemonConfig& config, can::Cia402Arm& arm, std::ostream& out) {
  struct Deactivate {  // whatever fails, the drives end as after a run
    can::Cia402Arm& arm;
    ~Deactivate() { arm.deactivate(); }
  } deactivate{arm};
  const auto failed = [&out](const std::string& reason) {
    out << "commissioning failed: " << reason << "\n";
    out << "result: the config cannot drive these drives (nothing was enabled)\n";
    return kExitStartupFailure;
  };
  std::vector<can::DriveReadBack> held;
  try {
    arm.configure();
    out << "drives configured: " << arm.setup_report() << "\n";
    for (std::size_t j = 0; j < config.joints.size(); ++j) held.push_back(arm.read_back(j));
    // A drive that holds another mapping would be misread: no SYNC with it.
    if (const std::string reason = mapping_differences(arm, held); !reason.empty()) {
      for (std::size_t j = 0; j < config.joints.size(); ++j) print_held(out, config, arm, j, held[j]);
      return failed(reason);
    }
    arm.observe_disabled(kCommissionObserve);
  } catch (const std::exception& e) {
    return failed(e.what());
  }
  for (std::size_t j = 0; j < config.joints.size(); ++j) {
    print_held(out, config, arm, j, held[j]);
    print_observed(out, config, arm, j);
  }
  // The budget the run would fix from the latency measured here: what start-up would refuse is
  // refused here too.
  FeedbackBudget budget;
  try {
    budget = can_feedback_budget(config, arm);
  } catch (const std::exception& e) {
    return failed(e.what());
  }
  out << "feedback budget " << ms(budget.budget) << " after SYNC (" << budget.how << ")\n";
  out << "drive latency: " << arm.latency_report(budget.budget) << "\n";
  if (const auto warning = arm.budget_warning()) out << "warning: " << *warning << "\n";
  if (budget.warning) out << "warning: " << *budget.warning << "\n";
  out << "result: every drive can be driven by this config (nothing was enabled; torque 0 throughout)\n";
  return kExitOk;
}

}  // namespace jointd
