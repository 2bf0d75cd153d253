#pragma once
// jointd's configuration: one experiment on one backend, plus how the loop runs.
// See config/sim.yaml for a commented example and docs/config.md for every key.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/daemon_mode.hpp"
#include "config/flight_recorder_config.hpp"
#include "config/service_config.hpp"
#include "control/adaptive_feedforward.hpp"
#include "control/controller.hpp"
#include "control/iterative_learning.hpp"
#include "control/joint_limits.hpp"
#include "control/torque_feasibility.hpp"
#include "hal/can/drive_setup.hpp"
#include "hal/can/nmt.hpp"
#include "loop/realtime.hpp"
#include "model/arm_dynamics.hpp"
#include "model/pendulum.hpp"
#include "safety/fault.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

struct RealtimeSettings {
  /// enforce: no SCHED_FIFO or memory lock is a start-up error; ignore: warn and run without;
  /// none: do not ask (an ordinary thread, memory not locked).
  RealtimePolicy policy = RealtimePolicy::enforce;
  int priority = 80;              ///< SCHED_FIFO priority of the loop thread, 1..99
  std::vector<int> cpu_affinity;  ///< CPUs the loop thread may run on; empty: any
  /// The loop timer's spin tail (loop/periodic_timer.hpp): sleep to deadline − spin_us, then spin
  /// on the clock to the deadline. 0: off. 0..500 and less than half the control period.
  int spin_us = 0;
};

struct OverrunSettings {
  int max_consecutive = 3;  ///< this many overrunning ticks in a row is a fault
  int window_ticks = 1000;  ///< ... or max_in_window overruns among the last window_ticks ticks
  int max_in_window = 10;
};

struct TelemetrySettings {
  std::string csv_path;  ///< empty: no telemetry file
  int ring_capacity_samples = 8192;
  std::uint64_t max_bytes = 0;      ///< rotate the file (to .1 … .3) once it holds this many bytes; 0: never
  std::uint32_t every_n_ticks = 1;  ///< the file gets the ticks whose number is a multiple of this
};

struct SimBackendSettings {
  int delay_ticks = 0;  ///< command delay of the simulated drive (1 is what CANopen has)
  int plant_substeps = 10;
};

/// backend can: one CAN bus, an entry of `can.buses` (or, without that list, the `can:` block's
/// interface, bitrate_bit_s and sync_counter_overflow, named after the interface).
struct CanBusSettings {
  std::string name;                          ///< what the joints' drive.bus names; unique
  std::string interface = "can0";            ///< the SocketCAN interface; unique
  double bitrate_bit_s = 1e6;                ///< for the bus-load figure, the timing budget and the mapping's bus time
  std::optional<int> sync_counter_overflow;  ///< 0x1019 of this bus's drives when given
  /// vcan: no bitrate, so the timing budget is computed at bitrate_bit_s and printed, not enforced.
  bool is_virtual = false;
};

/// backend can: the CiA 402 buses and what is the same on all of them.
struct CanBackendSettings {
  std::vector<CanBusSettings> buses;  ///< at least one; DriveSettings::bus indexes it
  /// How long a tick waits for the drives' TPDOs after SYNC; not given: the mapping's bus time
  /// plus drive_latency_s, or without that the latency measured while enabling
  /// (daemon/feedback_budget.hpp).
  std::optional<double> feedback_budget_s;
  /// A drive's SYNC → first TPDO reaction time; not given: measured while enabling, and assumed
  /// to be kAssumedDriveLatencyS for the bus timing at load and the master's own waits.
  std::optional<double> drive_latency_s;
  static constexpr double kAssumedDriveLatencyS = 0.0002;
  double drive_latency_or_assumed_s() const noexcept { return drive_latency_s.value_or(kAssumedDriveLatencyS); }
  double boot_timeout_s = 2.0;
  double sdo_timeout_s = 0.2;
  int sdo_retries = 2;                 ///< an SDO without an answer is sent again this often
  double state_timeout_s = 0.5;        ///< per power-state step while enabling and stopping
  double mode_switch_timeout_s = 5.0;  ///< for 0x6061 to show CST after 0x6060 = 10
  int heartbeat_producer_ms = 10;      ///< each drive's 0x1017 (0: the drives send none)
  int tpdo_event_timer_ms = 10;        ///< each event-driven TPDO's 0x18xx:05 (0: on events only)
  int tpdo_inhibit_time_100us = 0;     ///< each event-driven TPDO's 0x18xx:03
  int rpdo_deadline_periods = 100;     ///< each synchronous RPDO's 0x14xx:05, in control periods (0: none)
  int emcy_inhibit_time_100us = 100;   ///< each drive's 0x1015
  int master_node_id = 127;            ///< jointd's heartbeat on 0x700 + this; no drive on any bus may use it
  int master_heartbeat_ms = 100;       ///< jointd's heartbeat period; 0: none (nor 0x1016)
  int drive_consumer_time_ms = 300;    ///< each drive's 0x1016:01 time; default 3 × master_heartbeat_ms
  int max_bad_io_ticks = 3;            ///< consecutive ticks of failed sends / bus trouble that stop the loop
  /// Feedback lost: this many consecutive SYNCs without a drive's answer, or more than
  /// max_missed_in_window of the last missed_window_syncs (can::Cia402BusSetup).
  int max_missed_syncs = 3;
  int max_missed_in_window = 10;
  int missed_window_syncs = 1000;
  can::NmtOnStop nmt_on_stop = can::NmtOnStop::pre_operational;  ///< the NMT command after the stop
};

/// backend can: one joint's drive: the `drive:` block (docs/config.md, docs/drives.md).
struct DriveSettings {
  std::size_t bus = 0;  ///< index into CanBackendSettings::buses (`drive.bus` names it)
  int node_id = 1;      ///< unique on its bus
  /// `drive.eds`, relative to the config file: the drive's EDS the config is checked against
  /// (config/drive_eds.hpp); empty: none.
  std::string eds_path;
  /// Everything the master configures on it; torque_limit_nm is the joint's limits.max_torque_nm.
  can::DriveSetup setup;
};

struct DaemonJoint {
  std::string name;
  PendulumParams model;
  PdGains gains;
  TrajectorySpec trajectory;
  JointLimits limits;             ///< backend can: max_torque_nm is required
  TorqueFeasibility feasibility;  ///< the trajectory checked against max_torque_nm (trajectory is its spec)
  PendulumParams plant;           ///< backend sim only: the simulated arm
  DriveSettings drive;            ///< backend can only
};

enum class Backend { sim, can };

struct DaemonConfig {
  std::string path;  ///< the file it was loaded from
  ControllerMode controller = ControllerMode::combined;
  double control_period_s = 0.001;
  double hold_s = 0.0;  ///< the loop keeps holding the trajectory's end this long
  /// mode oneshot: what follows the end of the trajectory and hold_s. hold by default: it is the
  /// one that keeps an arm without brakes up (docs/faults.md); the run then ends on SIGTERM.
  OnComplete on_complete = OnComplete::hold;
  RealtimeSettings realtime;
  OverrunSettings overrun;
  TelemetrySettings telemetry;
  FlightRecorderSettings flight_recorder;  ///< the fault records (config/flight_recorder_config.hpp)
  Backend backend = Backend::sim;
  SimBackendSettings sim;
  CanBackendSettings can;
  FaultSettings faults;
  /// `compensation:` the zero-order-hold and delay compensation of the tables and controllers
  /// (delay_ticks defaults to the backend's: sim.delay_ticks, or 1 on CAN).
  HoldCompensation compensation;
  /// `adaptation:` and `learning:` as jointsim reads them (config/adaptation_config.hpp): the
  /// feedforward's parameters estimated online, or iterative learning over repetitions; at most one.
  AdaptationSettings adaptation;
  LearningSettings learning;
  DaemonMode mode = DaemonMode::oneshot;
  ServiceSettings service;  ///< mode service only
  std::vector<DaemonJoint> joints;
  /// `arm:` (config/arm_config.hpp): the arm's URDF model; null: every joint its own pendulum. With
  /// it, each joint's model and plant are its stand-in pendulum (arm_stand_ins).
  std::shared_ptr<const ArmDynamics> arm_model{};
  std::shared_ptr<const ArmDynamics> arm_plant{};  ///< backend sim: the simulated arm
  /// backend can: each bus's timing budget (hal/can/bus_timing.hpp) as loading found it, for
  /// jointd's start-up log and --check-config: `notes` the figures (and, on a virtual bus, what a
  /// real one would refuse), `warnings` a real bus above 70 % of the period. A budget over 100 %
  /// on a real bus is a ConfigError instead.
  std::vector<std::string> notes;
  std::vector<std::string> warnings;

  /// Ticks the loop runs: the longest trajectory plus the hold.
  std::size_t total_ticks() const;
  /// Ticks from a torque command to its acting on the joint: sim.delay_ticks, or 1 on CAN (a
  /// CiA 402 drive applies an RPDO at the next SYNC). The default of compensation.delay_ticks, and
  /// the delay the adaptation and the learning look through.
  int command_delay_ticks() const noexcept;
  /// The controller's model of the arm, an own copy: arm_model's, or each joint's pendulum
  /// (PendulumArm of the joints' `model`): the tables' feedforward and the paths' torque checks.
  std::unique_ptr<ArmDynamics> controller_dynamics() const;
};

/// Loads and validates the whole file before anything starts. Throws ConfigError.
DaemonConfig load_daemon_config(const std::string& path);

}  // namespace jointd
