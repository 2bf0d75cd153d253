#include "daemon/commission.hpp"

#include <cstdio>
#include <exception>
#include <ostream>
#include <string>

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

void print_drive(std::ostream& out, const DaemonConfig& config, const can::Cia402Arm& arm, std::size_t j) {
  const DaemonJoint& joint = config.joints[j];
  const can::DriveSetup& d = joint.drive.setup;
  const can::DriveLocation at = arm.where(j);
  const can::DriveStatus& st = arm.status(j);
  out << "joint " << joint.name << " (bus " << at.bus_name << ", node " << static_cast<int>(at.node.value()) << ")\n";
  for (const std::string& line : can::describe_mapping(d.mapping)) out << "  mapping written  " << line << "\n";
  out << "  units            " << fixed(d.increments_per_revolution, "%.0f") << " increments per motor revolution, gear "
      << fixed(d.gear_ratio, "%g") << ", direction " << d.direction << ", offset "
      << (d.zero_at_start ? std::string("the reading at start") : std::to_string(d.position_offset_inc) + " increments")
      << ", rated torque " << fixed(arm.rated_torque_nm(j), "%.3f") << " N·m (0x6076)\n";
  char word[8];
  std::snprintf(word, sizeof word, "%04X", st.statusword);
  out << "  now              " << can::cia402::to_string(st.power_state) << " (statusword 0x" << word << "), position " << fixed(arm.last_feedback(j).state.position_rad, "%.4f") << " rad\n";
  out << "  SYNC -> TPDO     largest " << ms(st.enabling_latency_max) << " over " << kCommissionObserve.count()
      << " s; answers missed " << st.missed_syncs << ", late " << st.late_answers << ", duplicate " << st.duplicate_tpdos
      << "; EMCYs " << st.emcy_count << ", warnings " << st.warnings << "\n";
}

}  // namespace

int run_commission(const DaemonConfig& config, std::ostream& out) {
  if (config.backend != Backend::can) {
    out << "commissioning: the config is backend sim; --commission needs backend can (its drives)\n";
    return kExitConfigError;
  }
  can::Cia402Arm arm(cia402_buses(config), bus_of_joints(config));
  struct Deactivate {  // whatever fails, the drives end as after a run
    can::Cia402Arm& arm;
    ~Deactivate() { arm.deactivate(); }
  } deactivate{arm};
  try {
    arm.configure();
    out << "drives configured: " << arm.setup_report() << "\n";
    arm.observe_disabled(kCommissionObserve);
  } catch (const std::exception& e) {
    out << "commissioning failed: " << e.what() << "\n";
    out << "result: the config cannot drive these drives (nothing was enabled)\n";
    return kExitStartupFailure;
  }
  for (std::size_t j = 0; j < config.joints.size(); ++j) print_drive(out, config, arm, j);
  const std::chrono::nanoseconds budget = arm.feedback_budget();
  out << "feedback budget " << ms(budget) << " after SYNC"
      << (config.can.feedback_budget_s ? "" : " (derived from the mapping's bus time and can.drive_latency_s)") << "\n";
  out << "drive latency: " << arm.latency_report(budget) << "\n";
  if (const auto warning = arm.budget_warning()) out << "warning: " << *warning << "\n";
  out << "result: every drive can be driven by this config (nothing was enabled; torque 0 throughout)\n";
  return kExitOk;
}

}  // namespace jointd
