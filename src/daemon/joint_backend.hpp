#pragma once
// jointd's joint backend, built from its config at start-up (not real-time; logs): the in-process
// plant (backend sim), or the CiA 402 master over every configured CAN bus (backend can): one
// can::Cia402Arm with a Cia402Bus per `can.buses` entry, whose drives are the joints that name
// that bus, in joint order (hal/can/cia402_arm.hpp). What is backend-specific lives here: its
// reports at start-up, after enabling and after a stop, the loop's feedback budget, and the bus
// counts of the summary. The daemon (daemon/daemon.hpp) calls these on every backend alike.

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "daemon/feedback_budget.hpp"
#include "daemon/loop_summary.hpp"
#include "hal/can/cia402_arm.hpp"
#include "hal/joint_bus.hpp"

namespace jointd {

class JointBackend {
 public:
  virtual ~JointBackend() = default;

  virtual hal::JointBus& bus() noexcept = 0;
  /// After bus().configure(): logs what was found and set on the drives.
  virtual void log_configured() const {}
  /// After the first bus().activate(), before the first tick: the loop's feedback budget (how
  /// long a tick's read waits after its wake-up), fixed from then on. Throws std::exception when
  /// the drives cannot be served at this period (start-up stops).
  virtual std::chrono::nanoseconds fix_feedback_budget() { return std::chrono::nanoseconds{0}; }
  /// Once the first tick is under way: logs the enabling's figures (the budget, the measured
  /// drive latency), which would have delayed it.
  virtual void log_enabled() const {}
  /// After each bus().deactivate() that stopped the drives: logs how they stopped.
  virtual void log_stopped() const {}
  /// At the end of the run: logs what the bus measured over it (the SYNC skew between buses).
  virtual void log_run_end() const {}
  /// For each joint, where its drive is ("bus can1, node 2"), for fault messages; empty when the
  /// joints have no drives.
  virtual std::vector<std::string> drive_locations() const { return {}; }
  /// The bus's counts for the summary; nullopt without a bus.
  virtual std::optional<BusSummary> bus_summary() const { return std::nullopt; }
};

/// The master's set-up of bus `bus` (an index into config.can.buses): the global `can:` settings,
/// that bus's interface, name, bitrate and SYNC counter, and the drives of the joints on it.
can::Cia402BusSetup cia402_setup(const DaemonConfig& config, std::size_t bus);
/// Every bus's set-up (cia402_setup), and the bus of each joint's drive: a Cia402Arm's arguments.
std::vector<can::Cia402BusSetup> cia402_buses(const DaemonConfig& config);
std::vector<std::size_t> bus_of_joints(const DaemonConfig& config);
/// The loop's feedback budget for `arm`'s drives once their latency is measured (the enabling,
/// or --commission's cycles with the drives disabled): daemon/feedback_budget.hpp's rule from the
/// config. Throws std::runtime_error when a derived budget cannot fit the period on a real bus.
FeedbackBudget can_feedback_budget(const DaemonConfig& config, const can::Cia402Arm& arm);

/// The backend the config asks for. Throws what the backend's constructor throws (a mapping
/// without a synchronous TPDO).
std::unique_ptr<JointBackend> make_backend(const DaemonConfig& config);

}  // namespace jointd
