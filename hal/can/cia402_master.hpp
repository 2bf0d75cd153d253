#pragma once
// The CiA 402 master: jointd's JointBus on SocketCAN, one drive per joint in cyclic synchronous
// torque mode (CST, 0x6060 = 10) with the default PDO mapping of DESIGN.md.
//
// configure() (start-up): open the socket; start jointd's own heartbeat; the safe start (0x6040 =
//   0, 0x6071 = 0 to each drive); NMT reset communication (reset node when a drive refused the
//   safe start, and once more for the drives without a boot-up); then commission each drive by
//   SDO (hal/can/drive_commissioning.hpp: identity, PDO mapping, timing, CST, units, limits,
//   heartbeat consumer and reaction). activate(): NMT start, SYNC running, then per drive
//   shutdown → switch on → enable operation, each after the statusword confirms, zero torque.
//   Every step has a timeout and throws can::CanError naming the node and the state it is in.
// read()/write() (real-time, noexcept): SYNC, wait for this cycle's TPDO1 and TPDO2 of every
//   drive until the deadline, decode into SI units; then RPDO1 (enable operation + target torque
//   saturated to the joint's limit and to i16). Late feedback, drive faults, EMCYs, heartbeats
//   that are not "operational" or stop coming, and bus errors come back as IoStatus, in detail
//   as io_fault(), and in status(). Bad input (frames that do not decode, were not asked for,
//   or are for no drive of ours) is counted (DriveStatus, foreign_frames()) and ignored: it never
//   changes a command. A flood of it can only make feedback late: the tick keeps its deadline. A
//   well-formed frame on a drive's COB-ID is that drive's: CAN has no sender address
//   (docs/faults.md, "Bad input").
// halt() (real-time): RPDO1 with quick stop (0x02) or disable voltage (0x00) and zero torque to
//   every drive at once; every later write() repeats it.
// deactivate() (noexcept): the halt's stop (disable voltage if none was sent), zero torque, with
//   SYNC running until the statusword confirms (bounded), then the configured NMT command.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "hal/can/can_socket.hpp"
#include "hal/can/cia402_state.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/can/drive_setup.hpp"
#include "hal/can/drive_units.hpp"
#include "hal/can/heartbeat_producer.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo.hpp"
#include "hal/joint_bus.hpp"

namespace jointd::can {

enum class NmtOnStop : std::uint8_t { none, pre_operational, stop };

struct Cia402BusSetup {
  std::string interface = "can0";
  std::vector<DriveSetup> drives;
  std::chrono::nanoseconds period{1'000'000};  ///< SYNC period while enabling and stopping
  /// How long a drive may take to answer a SYNC while enabling and stopping, and how long a cycle
  /// waits, before its SYNC, for a late answer to the previous one (see begin_cycle). Not given:
  /// derived from the mapping's bus time and drive_latency.
  std::optional<std::chrono::nanoseconds> feedback_budget;
  std::chrono::nanoseconds drive_latency{200'000};  ///< a drive's SYNC → TPDO reaction time
  double bitrate_bit_s = 1e6;                       ///< for the bus time of the mapping
  std::chrono::nanoseconds boot_timeout{std::chrono::seconds(2)};
  std::chrono::nanoseconds sdo_timeout{std::chrono::milliseconds(200)};
  unsigned sdo_retries = 2;  ///< an SDO without an answer is sent again this often (not the safe start's)
  std::chrono::nanoseconds state_timeout{std::chrono::milliseconds(500)};  ///< per power-state step
  /// Written to 0x1017 when > 0; then a drive whose heartbeat does not come for twice this long
  /// (the consumer time) has lost its heartbeat.
  std::uint16_t heartbeat_producer_ms = 0;
  NmtOnStop nmt_on_stop = NmtOnStop::pre_operational;

  // --- commissioning (hal/can/drive_commissioning.hpp, docs/drives.md) ------------------------
  NodeId master_node = *NodeId::from(127);  ///< jointd's own node-ID: its heartbeat's COB-ID
  /// jointd's heartbeat period (0x700 + master_node, from its own thread); 0: none produced.
  std::chrono::milliseconds master_heartbeat{100};
  /// Written to each drive's 0x1016:01 with master_node; 0: not written (nor 0x6007).
  std::uint16_t drive_consumer_time_ms = 300;
  std::chrono::nanoseconds mode_switch_timeout{std::chrono::seconds(5)};  ///< 0x6061 to read 10
  std::optional<std::uint8_t> sync_counter_overflow;  ///< 0x1019 when given
};

/// Worst-case bus load of one SYNC + RPDO1 + TPDO1 + TPDO2 per drive per cycle (1.0 = 100 %).
double cyclic_bus_load(std::size_t drives, double rate_hz, double bitrate_bit_s) noexcept;

/// What the master knows of one drive; updated by every read().
struct DriveStatus {
  cia402::PowerState power_state = cia402::PowerState::unknown;
  std::uint16_t statusword = 0;
  std::optional<NmtState> heartbeat;  ///< the last heartbeat's state, if any came
  hal::Clock::time_point heartbeat_at{};  ///< when it came
  std::uint16_t last_emcy_code = 0;   ///< 0: none, or the drive reset its errors
  std::uint64_t emcy_count = 0;
  std::uint64_t feedback_late = 0;    ///< cycles without this drive's TPDOs by the deadline
  /// Frames on this node's COB-IDs that did not decode (wrong DLC, unknown SDO command or
  /// heartbeat state): ignored.
  std::uint64_t malformed_frames = 0;
  /// SDO responses that decoded but were not asked for (outside a transfer, or for another
  /// object than the one requested): ignored.
  std::uint64_t unexpected_frames = 0;
  /// A second TPDO1 or TPDO2 for one SYNC. A drive sends one; SYNC carries no counter, so a
  /// second is either a late answer to an earlier SYNC (a drive slower than the budgets) or
  /// another sender on that COB-ID, which CAN cannot tell apart. Taken like the first (a late
  /// answer is the newer news): this only counts them.
  std::uint64_t extra_tpdos = 0;
};

class Cia402Bus final : public hal::JointBus {
 public:
  /// Opens the interface in configure().
  explicit Cia402Bus(Cia402BusSetup setup);
  /// Runs over a socket that is already open (tests: an adopted socketpair).
  Cia402Bus(Cia402BusSetup setup, CanSocket socket);
  ~Cia402Bus() override;

  std::size_t joint_count() const noexcept override { return drives_.size(); }
  void configure() override;
  void activate() override;
  void deactivate() noexcept override;

  hal::IoStatus read(hal::Clock::time_point feedback_deadline, JointArray<hal::JointFeedback>& feedback) noexcept override;
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override;
  void halt(hal::DriveStop stop) noexcept override;
  hal::IoFault io_fault() const noexcept override { return io_fault_; }

  const DriveStatus& status(std::size_t joint) const noexcept { return drives_[joint].status; }
  /// The rated torque each drive reported (0x6076), N·m; known after configure().
  double rated_torque_nm(std::size_t joint) const noexcept { return drives_[joint].units.rated_torque_nm; }
  /// What configure() found and set on each drive, for the log ("node 1 'X' (device type ...): ...").
  const std::string& setup_report() const noexcept { return setup_report_; }
  /// jointd's heartbeats sent so far (0 when none is produced).
  std::uint64_t heartbeats_sent() const noexcept { return heartbeat_ ? heartbeat_->sent() : 0; }
  /// What deactivate() did, for the log ("node 1: quick stop active, NMT pre-operational").
  const std::string& stop_report() const noexcept { return stop_report_; }
  /// Error frames seen since start: bus-off, error passive, controller overflows.
  const ErrorFrame& bus_errors() const noexcept { return bus_errors_; }
  /// Frames on none of the drives' COB-IDs (another node's objects, unknown COB-IDs), ignored.
  /// An opened socket's kernel filter keeps them out; an adopted one delivers them.
  std::uint64_t foreign_frames() const noexcept { return foreign_frames_; }
  /// The bad input seen since start, per node and in total; empty when there was none. Also at
  /// the end of stop_report(). Not real-time (allocates).
  std::string bad_input_report() const;

 private:
  struct Drive {
    DriveSetup setup;
    DriveUnits units;
    DriveStatus status;
    hal::JointFeedback feedback;
    bool tpdo1_fresh = true, tpdo2_fresh = true;  // "answered the last SYNC"; no SYNC yet
    bool statusword_seen = false;  ///< any TPDO1 since start-up
    bool booted = false;
  };

  void open_socket();
  void dispatch(const Frame& frame) noexcept;
  /// Takes in what arrived late — waiting, up to the feedback budget, for the answers the last
  /// SYNC is still owed — then sends SYNC.
  void begin_cycle() noexcept;
  /// true when every drive answered. Returns at the deadline even while frames keep coming.
  bool collect(hal::Clock::time_point deadline) noexcept;
  bool all_answered() const noexcept;
  /// RPDO1 to every drive; torque zero when torque_nm is null.
  hal::IoStatus send_rpdo1(const JointArray<std::uint16_t>& controlwords, const JointArray<double>* torque_nm) noexcept;
  void send_nmt(NmtCommand command);
  void send_nmt(NmtCommand command, NodeId node);
  /// Waits up to boot_timeout for the boot-up of every drive not booted; false when one is missing.
  bool await_boot_up();
  std::string missing_boot_ups() const;
  void set_up_drive(Drive& d);
  /// Runs SYNC cycles, sending each drive the controlword `step(drive)` chooses, until every
  /// drive is `done`, or throws after state_timeout naming the drive's state.
  template <typename Step, typename Done>
  void cycle_until(Step step, Done done, const std::string& goal);

  Cia402BusSetup setup_;
  std::optional<CanSocket> socket_;
  std::vector<Drive> drives_;
  ErrorFrame bus_errors_{};
  std::optional<FaultKind> cycle_bus_error_;  ///< the worst error frame of this cycle
  std::uint64_t foreign_frames_ = 0;
  TxStatus sync_status_ = TxStatus::sent;
  bool started_ = false;  ///< NMT start sent: deactivate() has work to do
  std::optional<hal::DriveStop> halt_;
  hal::IoFault io_fault_;
  std::string stop_report_;
  std::string setup_report_;
  std::optional<HeartbeatProducer> heartbeat_;  // after socket_: stops before it closes
};

}  // namespace jointd::can
