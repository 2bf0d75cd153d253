#pragma once
// One simulated CiA 402 drive in cyclic synchronous torque mode (CST) on one node-ID, with a
// pendulum as its motor's load. Pure logic: frames in, frames out, time passed in; no socket, no
// clock, no logging, so it runs in unit tests as it runs on vcan. Several instances share a bus
// (one per joint): each ignores the frames that are not addressed to it.
//
// Thread/RT-safety: construction allocates (the fault plan); every other call is noexcept,
// allocation-free and real-time safe. One thread uses an instance at a time. The frames a call
// returns stay valid until the next call on the same instance.
//
// What it does (CiA 301 / CiA 402 as in docs/design.md; the choices CiA leaves open are marked
// *). Where real drives differ, DriveSettings::profile says which way this one goes
// (drive_profile.hpp; "friendly" by default, "as shipped" in config/simdrive-as-shipped.yaml).
//
// NMT   power_on() and reset node / reset communication run the initialisation: boot-up
//       (0x700+n, [0x00]) then pre-operational. Reset communication restores the communication
//       objects 0x1000-0x1FFF to their stored (configured) values: 0x1006, 0x1016, 0x1017, 0x1019
//       and the PDO parameters 0x1400-0x1BFF (0x1003, the error history, is kept). Reset node
//       also restores the application: power state machine, 0x6040, 0x6060/0x6061 (0: no mode),
//       0x6071, 0x6072, 0x6076, 0x605A, 0x6007, 0x60A9, 0x60C2 and the errors, and sends the
//       profile's boot warnings (an EMCY each after the boot-up message). The pendulum is
//       physics and keeps its state; position actual is absolute (*). Start → operational,
//       stop → stopped, enter pre-operational. Node-ID 0 addresses every node. PDOs only in
//       operational; SDO and EMCY in pre-operational and operational; in stopped only NMT,
//       heartbeat and its consumer (SYNC is ignored). Leaving operational while operation is
//       enabled is a quick stop (*): without RPDOs the master could no longer change the torque.
// Heartbeat  every 0x1017 ms (0: off) with the NMT state, and at once on every NMT state
//       change (*, as CANopenNode does; not with profile.heartbeat_on_state_change false), in
//       pre-operational, operational and stopped.
// Heartbeat consumer  0x1016:01..04 (producer node-ID << 16 | ms). An entry watches from the
//       producer's first heartbeat (a boot-up restarts that); no heartbeat for its time → EMCY
//       0x8130 (error register 0x11) and 0x6007's reaction: 0 none, 1 fault (EMCY 0x8130 is the
//       fault's), 2 disable voltage, 3 quick stop. The next heartbeat clears the error (EMCY
//       0x0000, unless it became a fault). Two entries for one producer: abort 0x06040043.
// SDO   server for the objects of object_dictionary.hpp, with hal/can/sdo.hpp's codec:
//       expedited up- and downloads (a download without size, 0x22, takes the object's size;
//       upload answers indicate the size unless profile.sdo_size_indicated is false: 0x42),
//       the segmented upload of 0x1008 (toggle checked: 0x05030000), segmented downloads of the
//       (≤ 4-byte) writable objects. Requests whose DLC is not 8 are not answered and are
//       counted (*: CANopenNode drops them too); the master sees its SDO time out. Block
//       transfers, unknown command specifiers and segments outside a transfer are answered with
//       abort 0x05040001; a client's abort (0x80) ends a transfer and is not answered.
// PDOs  as their parameters say (pdo_parameters.hpp: CiA 301's procedure and its abort codes;
//       changes only in pre-operational, else 0x08000022). TPDOs pack the mapped objects' values
//       little-endian in order. Synchronous TPDOs (type 1..240) go out at every n-th SYNC from
//       the first SYNC after NMT start on, type 0 at a SYNC when their data changed; event-driven
//       ones (254/255) at once on entering operational (not with profile.event_tpdos_on_start
//       false: the data then present count as sent), then whenever their data differ from the
//       last sent (looked at after every call), no sooner than the inhibit time after the last,
//       and when the event timer (if not 0) runs out. RPDOs of the mapped length (others are
//       counted and ignored): synchronous ones (0..240) are latched and applied at the next
//       SYNC, event-driven ones at once; the controlword is applied after the other objects.
// Power state machine  see power_state_machine.hpp (statusword values, enabling refused unless
//       0x6061 shows 10, CST). Torque acts only in operation enabled: the applied torque is
//       0x6071 (within ±0x6072: statusword bit 11 while it cuts) as latched at the last SYNC
//       (or the last event-driven RPDO), and drops to zero at once whenever the drive leaves
//       operation enabled. Entering operation enabled by SDO applies 0x6071 from the next SYNC.
//       Torque in N·m is ‰ of 0x6076 (0 until written when profile.rated_torque_written_by_
//       master: no torque). Statusword bit 7 while a boot warning stands.
// Modes  0x6060 accepts the modes of 0x6502 (bits 0..9 = modes 1..10); 0x6061 follows after
//       profile.mode_switch_delay_s (reading the previous mode or −1 meanwhile), never with the
//       injected mode_never_reached.
// Bit 12  profile.follow_bit: never (the friendly drive), always in operation enabled, or
//       needs_timing: set in operation enabled only once 0x1006 (µs) and 0x60C2 (value ·
//       10^exponent s) were written and equal the SYNC period; until then torque is 0.
// Quick stop  by 0x605A: 0 switch on disabled at once; 1/2 (5/6) brake along a velocity ramp
//       from the velocity at the stop to 0 at the slow-down / quick-stop deceleration, with
//       torque = brake_gain · (v_ramp − v) within ±0x6072, evaluated at each step of the drive's
//       own clock (*: a drive brakes the motor with its velocity loop, SYNC or not); at
//       standstill (v_ramp = 0 and
//       |v| ≤ max(0.01 rad/s, one tick's deceleration)) 1/2 go to switch on disabled, 5/6 stay
//       in quick stop active holding v = 0 until enable operation (transition 16) or disable
//       voltage. With deceleration 0 (the friendly drive) the torque drops at once and 1/2 end at
//       the next SYNC.
// Transitional states (fault reaction active, quick stop active without a ramp) are reported in
//       the samples of exactly one SYNC (*): they complete at the next SYNC after its TPDOs, or
//       sync_timeout_s after they began (or the last SYNC of a ramp) when no SYNC comes.
// Plant  a pendulum of its own, or one joint of a coupled arm shared with other drives
//       (arm_plant.hpp: one time for the arm, the first SYNC of a cycle on any bus steps it; an
//       RPDO received while tracking tells the arm that the master's cycle is complete).
//       Moves from power-on (drive_plant.hpp): while tracking (lockstep, operation enabled) by
//       one period per SYNC; in every other state (and in realtime mode) on the drive's own
//       clock, one period at a time, with the torque it applies then (zero, or the quick stop's
//       braking): a released, disabled, faulted or pre-operational arm falls under gravity and
//       damping. A tracking run that starts at rest at θ = 0 is as deterministic as before.
// SYNC k  (1) advance the plant to SYNC k with the torque applied so far, (2) fire the injected
//       faults due, (3) sample and send the synchronous TPDOs due in operational (torque actual
//       is the torque acting at that instant), (4) complete a transitional state, (5) re-arm the
//       SYNC watchdog (and clear a communication error), (6) apply the synchronous RPDOs
//       received since SYNC k−1 → applied torque (or the quick stop's brake). A command computed
//       from the state of SYNC k acts from SYNC k+1. With 0x1019 > 1 the SYNC must carry its
//       1-byte counter, else it must be empty; the other length is counted and ignored. 0x1019
//       is written only while 0x1006 is 0 (0x08000022), to 0 or 2..240. How far the plant moves
//       per SYNC (lockstep: one period; realtime: the measured time): drive_plant.hpp.
// Imperfections (DriveProfile, all off by default; docs/hil.md): the synchronous TPDOs of every
//       n-th SYNC (and of any at random, seeded) not sent; TPDO1 of every n-th SYNC twice; TPDOs
//       padded to DLC 8; SYNCs ignored for a while after NMT start; SDO answers and synchronous
//       TPDOs (sampled at their SYNC) sent late; 0x60C2:02 read-only or −3 only. Counted in
//       DriveCounters.
// Strict SYNC watchdog  with profile.strict_sync_watchdog (CANopenNode's SYNC consumer): armed
//       by every SYNC in pre-operational or operational while 0x1006 ≠ 0; no SYNC for
//       sync_watchdog_factor × 0x1006 → EMCY 0x8100 and the error behaviour: pre-operational
//       (CANopenNode's Linux reference device) or a drive fault 0x8100. The next SYNC clears the
//       communication error (EMCY 0x0000).
// Communication loss  with profile.sync_watchdog (not as shipped): operation enabled and no
//       SYNC for sync_timeout_s (armed on entering operation enabled, re-armed by each SYNC) →
//       quick stop, EMCY 0x8100 (*: CiA 301 "communication", its generic code) with error
//       register 0x11. The next SYNC clears the error: EMCY 0x0000.
// Fault  an injected drive fault → fault reaction active → fault, torque zero, EMCY with the
//       fault's code and the error register bits of its class; a rising edge of controlword
//       bit 7 in fault → switch on disabled and EMCY 0x0000. What can be injected, and when it
//       fires: fault_plan.hpp. EMCYs due while NMT is stopped are not sent (CiA 301). Every EMCY
//       but 0x0000 enters 0x1003 (newest first, 8 kept; writing 0 to sub 0 clears it).
// Position actual = round(θ/2π · increments/rev) (wrapping i32), velocity actual in
//       increments/s or, with 0x60A9, in its unit (saturating), torque in ‰ of 0x6076
//       (drive_units.hpp). Position and velocity read by SDO or a TPDO are those of the plant's
//       last update (a SYNC; in realtime mode also a torque change).

#include <chrono>

#include <cstdint>
#include <optional>
#include <span>
#include "util/monotonic_clock.hpp"

#include "hal/can/cob_id.hpp"
#include "hal/can/frame.hpp"
#include "hal/can/little_endian.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/simdrive/arm_plant.hpp"
#include "hal/simdrive/drive_plant.hpp"
#include "hal/simdrive/drive_profile.hpp"
#include "hal/simdrive/fault_injector.hpp"
#include "hal/simdrive/fault_plan.hpp"
#include "hal/simdrive/frame_buffer.hpp"
#include "hal/simdrive/object_dictionary.hpp"
#include "hal/simdrive/pdo_parameters.hpp"
#include "hal/simdrive/power_state_machine.hpp"
#include "model/pendulum.hpp"

namespace jointd::simdrive {

/// What one drive is: its node, its motor and its load.
struct DriveSettings {
  can::NodeId node_id;
  std::uint32_t rated_torque_mnm = 10000;              ///< 0x6076; > 0
  std::uint32_t increments_per_revolution = 1u << 20;  ///< > 0
  PendulumParams plant{};                              ///< the load, SI units (default: the paper's nominal arm)
  std::size_t arm_joint = 0;          ///< with a coupled arm (SimDrive's `arm`): its joint, in chain order
  double initial_position_rad = 0.0;  ///< at rest there at power-on
  DriveProfile profile{};             ///< friendly by default (drive_profile.hpp)
};

/// How the drives on one bus keep time (shared by all nodes of a process).
struct DriveTiming {
  PlantClock clock = PlantClock::lockstep;
  double period_s = 0.001;           ///< the SYNC period; > 0
  double sync_timeout_s = 0.1;       ///< > period_s
  std::uint16_t heartbeat_ms = 100;  ///< default of 0x1017; 0 = off
  int plant_substeps = 10;           ///< RK4 steps per period; ≥ 1
};

/// Frames the drive received and did not act on, by reason.
struct DriveCounters {
  std::uint64_t rpdo_wrong_dlc = 0;
  std::uint64_t sdo_wrong_dlc = 0;
  std::uint64_t nmt_malformed = 0;   ///< wrong DLC, unknown command or node-ID above 127
  std::uint64_t sync_malformed = 0;  ///< a SYNC whose length does not match 0x1019
  std::uint64_t foreign = 0;         ///< not an object of this node (another node's, unknown)
  // The imperfections it was asked for (DriveProfile), as they happened:
  std::uint64_t syncs_skipped = 0;     ///< SYNCs whose synchronous TPDOs were not sent
  std::uint64_t tpdos_duplicated = 0;  ///< TPDOs sent twice
  std::uint64_t syncs_ignored = 0;     ///< SYNCs ignored after NMT start
  std::uint64_t reboots = 0;           ///< injected reboots
};

class SimDrive {
 public:
  using Time = MonotonicClock::time_point;

  /// Preconditions (config validation): the ranges documented in DriveSettings / DriveTiming.
  /// The drive is unpowered until power_on().
  /// With `arm` (lockstep mode; it outlives the drive), the load is joint settings.arm_joint of
  /// that coupled arm instead of settings.plant.
  SimDrive(const DriveSettings& settings, const DriveTiming& timing, FaultPlan faults, ArmPlant* arm = nullptr);

  /// Initialisation: boot-up, then pre-operational. Call once, first.
  std::span<const can::Frame> power_on(Time now) noexcept;
  /// One frame from the bus, received at `now`.
  std::span<const can::Frame> on_frame(const can::Frame& frame, Time now) noexcept;
  /// Time passing: heartbeats, the SYNC watchdog, transitional states, realtime fault injection.
  /// Call at next_deadline() at the latest (calling more often is harmless).
  std::span<const can::Frame> on_time(Time now) noexcept;
  /// When on_time() has work next; Time::max() when nothing is pending.
  Time next_deadline() const noexcept;

  // Observers, for tests and the executable's log (not part of the bus protocol).
  can::NodeId node_id() const noexcept { return settings_.node_id; }
  /// NmtState::boot_up until power_on().
  can::NmtState nmt_state() const noexcept { return nmt_; }
  PowerState power_state() const noexcept { return psm_.state(); }
  std::uint16_t statusword() const noexcept;
  std::uint8_t error_register() const noexcept;
  /// The torque acting on the plant now, ‰ of rated torque.
  std::int16_t applied_torque_permille() const noexcept { return applied_permille_; }
  JointState plant_state() const noexcept { return plant_.state(); }
  bool silent() const noexcept { return silent_; }
  const DriveCounters& counters() const noexcept { return counters_; }
  /// The PDO parameters in force (after construction: the stored ones).
  const PdoParameters& pdo_parameters() const noexcept { return pdos_; }

 private:
  /// The runtime state of one TPDO (its parameters are in pdos_).
  struct TpdoState {
    std::optional<can::Frame> last_sent;  // the last frame sent (event-driven: for "changed")
    Time last_sent_at{};
    std::uint32_t syncs = 0;  // SYNCs counted towards the transmission type's n
  };
  /// One 0x1016 entry's monitoring.
  struct Consumer {
    bool active = false;  // a heartbeat has been seen since the entry was set / last timed out
    Time last_seen{};
  };
  /// A segmented upload in progress (0x1008).
  struct Upload {
    bool active = false;
    can::ObjectAddress object{};
    std::size_t offset = 0;
    bool toggle = false;
  };
  /// A segmented download in progress (of an object of at most 4 bytes).
  struct Download {
    bool active = false;
    can::ObjectAddress object{};
    static constexpr std::uint8_t kMaxBytes = 4;
    can::FrameData bytes{};  ///< the first size_bytes (at most kMaxBytes) received
    std::uint8_t size_bytes = 0;
    bool toggle = false;
  };

  void initialise(Time now, bool reset_application) noexcept;
  void reset_communication_objects() noexcept;
  void reset_application_objects() noexcept;
  void handle_nmt(can::NmtCommand command, Time now) noexcept;
  void enter_nmt_state(can::NmtState state, Time now) noexcept;
  void leave_operational(Time now) noexcept;
  void handle_sync(Time now) noexcept;
  /// Lockstep and operation enabled: the plant moves with SYNC only (drive_plant.hpp).
  bool tracking() const noexcept;
  /// Outside tracking, the plant (and the quick stop's brake) on the drive's own clock to `now`.
  void run_own_clock(Time now) noexcept;
  /// The strict SYNC watchdog's timeout (sync_watchdog_factor × 0x1006).
  Time::duration strict_sync_timeout() const noexcept;
  void check_strict_sync_watchdog(Time now) noexcept;
  /// A frame to go out at `at` (an answer delay); at once when the queue is full.
  void send_later(const can::Frame& frame, Time at) noexcept;
  void release_delayed(Time now) noexcept;
  /// Uniform in [0, 1), from the drive's seeded generator.
  double random_uniform() noexcept;
  void send_sync_tpdos(const FaultInjector::SyncDue& malformed, Time now) noexcept;
  void send_event_tpdos(Time now) noexcept;
  can::Frame pack_tpdo(const PdoParameter& pdo) const noexcept;
  void handle_rpdo(std::size_t k, const can::Frame& frame, Time now) noexcept;
  void apply_rpdo(std::size_t k, const can::Frame& frame, Time now) noexcept;
  void handle_heartbeat(std::uint8_t producer, const can::Frame& frame, Time now) noexcept;
  void check_consumers(Time now) noexcept;
  void handle_sdo(const can::Frame& frame, Time now) noexcept;
  /// The object an SDO request may access, or nullopt with the abort sent (injected, unknown).
  std::optional<ObjectInfo> sdo_object(can::ObjectAddress object) noexcept;
  void start_upload(can::ObjectAddress object) noexcept;
  void upload_segment(bool toggle, can::ObjectAddress object) noexcept;
  void start_download(can::ObjectAddress object, std::optional<std::uint32_t> size_bytes) noexcept;
  /// `unexpected`: the bytes 1..3 to echo in the abort when no download is in progress.
  void download_segment(const can::SdoSegment& segment, can::ObjectAddress unexpected, Time now) noexcept;
  void write_by_sdo(can::ObjectAddress object, can::SdoData data, Time now) noexcept;
  can::SdoData read_object(can::ObjectAddress object) const noexcept;
  std::optional<can::SdoAbortCode> write_object(can::ObjectAddress object, can::SdoData data, Time now) noexcept;
  std::optional<can::SdoAbortCode> write_communication_object(can::ObjectAddress object, can::SdoData data,
                                                              Time now) noexcept;
  void write_mode(std::int8_t mode, Time now) noexcept;
  void apply_controlword(std::uint16_t controlword, Time now) noexcept;
  void raise_drive_fault(std::uint16_t error_code, Time now) noexcept;
  void apply_injections(const FaultInjector::Due& due, Time now) noexcept;
  /// Bookkeeping after anything that may have moved the state machine from `before`.
  void settle(PowerState before, Time now) noexcept;
  /// The quick stop's ramp (and the hold of options 5/6) at a SYNC.
  void brake(Time now) noexcept;
  /// The torque a SYNC (or an event-driven RPDO) applies: 0x6071 within 0x6072 when operation
  /// is enabled and the drive follows the command value, else 0.
  std::int16_t commanded_permille() noexcept;
  bool follows_command() const noexcept;
  bool has_velocity_unit() const noexcept { return settings_.profile.velocity_unit != 0; }
  std::int32_t velocity_actual() const noexcept;
  void set_applied_torque(std::int16_t permille, Time now) noexcept;
  void send_emcy(std::uint16_t error_code) noexcept;
  void record_error(std::uint16_t error_code) noexcept;
  void restart_heartbeat(Time now) noexcept;
  std::span<const can::Frame> output() noexcept;

  DriveSettings settings_;
  DriveTiming timing_;
  Time::duration sync_timeout_;
  FaultInjector injector_;
  DrivePlant plant_;
  PowerStateMachine psm_;
  PdoParameters pdos_;
  FrameBuffer out_;
  DriveCounters counters_;

  can::NmtState nmt_ = can::NmtState::boot_up;
  bool silent_ = false;

  // Communication objects (0x1000-0x1FFF but the PDOs'), restored by reset communication.
  std::uint16_t heartbeat_ms_ = 0;
  std::uint32_t cycle_period_us_ = 0;  // 0x1006
  bool cycle_period_written_ = false;
  std::uint8_t sync_counter_overflow_ = 0;                             // 0x1019
  std::array<std::uint32_t, kHeartbeatConsumers> consumer_entries_{};  // 0x1016
  std::array<Consumer, kHeartbeatConsumers> consumers_{};

  // Application objects, restored by reset node.
  std::uint16_t controlword_ = 0;
  std::int8_t mode_of_operation_ = 0;   // 0x6060
  std::int8_t mode_display_ = 0;        // 0x6061
  std::optional<Time> mode_active_at_;  // when 0x6061 follows a written 0x6060
  std::int16_t target_torque_permille_ = 0;
  std::uint16_t max_torque_permille_ = 0;     // 0x6072
  std::uint32_t rated_torque_mnm_ = 0;        // 0x6076
  std::int16_t quick_stop_option_ = 0;        // 0x605A
  std::int16_t abort_connection_option_ = 0;  // 0x6007
  std::uint32_t velocity_unit_ = 0;           // 0x60A9
  std::uint8_t interpolation_value_ = 1;      // 0x60C2:01
  std::int8_t interpolation_exponent_ = -3;   // 0x60C2:02
  bool interpolation_written_ = false;

  std::int16_t applied_permille_ = 0;
  bool torque_limited_ = false;                                           // the last commanded torque was cut to 0x6072
  std::array<std::optional<can::Frame>, can::kMaxPdos> pending_rpdos_{};  // synchronous RPDOs
  std::array<TpdoState, can::kMaxPdos> tpdo_states_{};
  std::uint64_t syncs_in_operational_ = 0;  // since the last NMT start: skip / duplicate every n
  Time syncs_ignored_until_{};
  bool strict_sync_armed_ = false;  // a SYNC seen since the strict watchdog last fired
  Time last_sync_at_{};
  std::uint64_t random_state_ = 0;

  // Frames held back by an answer delay, in the order they were queued.
  struct Delayed {
    Time at{};
    can::Frame frame{};
  };
  static constexpr std::size_t kMaxDelayed = 32;
  std::array<Delayed, kMaxDelayed> delayed_{};
  std::size_t delayed_count_ = 0;

  // The quick stop's ramp: the velocity the drive brakes along, rad/s.
  bool ramp_active_ = false;
  double ramp_velocity_rad_s_ = 0.0;
  double ramp_deceleration_rad_s2_ = 0.0;

  // Errors behind 0x1001 and 0x1003.
  std::optional<std::uint16_t> drive_fault_;  // EMCY code of the fault present, until reset
  std::optional<std::uint16_t> warning_;      // EMCY code of an injected warning, until reset node
  bool sync_lost_ = false;
  bool heartbeat_lost_ = false;
  std::array<std::uint32_t, kErrorHistoryLength> error_history_{};  // newest first
  std::uint8_t error_history_count_ = 0;

  Upload upload_;
  Download download_;
  std::optional<Time> next_heartbeat_;
  Time watchdog_since_{};    // operation enabled: last SYNC or the moment it was entered
  Time transition_since_{};  // a transitional state: when it began, or the last SYNC in it
};

}  // namespace jointd::simdrive
