#pragma once
// The CiA 402 master: jointd's JointBus on SocketCAN, one drive per joint in cyclic synchronous
// torque mode (CST, 0x6060 = 10), each drive with its configured PDO mapping (DriveSetup::mapping,
// docs/drives.md; by default docs/design.md's RPDO1 / TPDO1 / TPDO2).
//
// configure() (start-up, throws can::CanError naming the node and the step): opens the socket,
//   starts jointd's heartbeat, the safe start (0x6040 = 0, 0x6071 = 0), NMT reset communication,
//   then commissions each drive by SDO (hal/can/drive_commissioning.hpp).
// activate() (throws): NMT start, SYNC running, shutdown → switch on, the enable guard
//   (hal::EnableRefused naming the node and its velocity, nothing enabled), enable operation with
//   zero torque; returns with SYNC kept running by the SyncKeeper until the first read().
// read()/write() (real-time, noexcept, allocation-free): read() sends SYNC first, takes in the
//   TPDOs until every synchronous one answered or the feedback deadline passed, and converts to SI
//   units (rad, rad/s, N·m); write() sends each drive's RPDOs, the torque saturated to the joint's
//   limit and to i16 (an event-driven RPDO, type 254/255, only when its data changed, and always
//   by the first write() after activate() and by halt()). Faults come back as IoStatus, in
//   detail as io_fault(), and in status(). read() is begin_cycle() + await_feedback() +
//   finish_cycle(), which Cia402Arm runs over several buses. Bad frames are counted and ignored,
//   never a command.
// halt() (real-time): quick stop or disable voltage and zero torque to every drive; every later
//   write() repeats it.
// deactivate() (noexcept, bounded): the stop confirmed by the statusword, switch on disabled, the
//   error history of a faulted drive into stop_report(), the heartbeat consumers cleared, then the
//   configured NMT command.
//
// The rules behind these calls are in docs/design.md, "CANopen CiA 402 on SocketCAN": matching
// answers to SYNCs (what is a miss, a late answer, a duplicate, an extra TPDO), SYNC without
// holes (the SyncKeeper), heartbeats in order, the power state machine and the velocity estimate
// when no TPDO maps 0x606C.

#include <array>
#include <atomic>
#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hal/can/bus_timing.hpp"
#include "hal/can/can_socket.hpp"
#include "hal/can/cia402_state.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/can/drive_readback.hpp"
#include "hal/can/drive_setup.hpp"
#include "hal/can/drive_units.hpp"
#include "hal/can/heartbeat_producer.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/rx_drops.hpp"
#include "hal/can/sync_keeper.hpp"
#include "hal/joint_bus.hpp"

namespace jointd::can {

struct Cia402BusSetup {
  std::string interface = "can0";
  /// The bus's name in messages (the config's can.buses[].name); empty: the interface's.
  std::string name;
  std::vector<DriveSetup> drives;
  hal::EnableGuard enable_guard;               ///< activate() enables no joint moving faster (hal/joint_bus.hpp)
  std::chrono::nanoseconds period{1'000'000};  ///< the SYNC period (the loop's); also while enabling and stopping
  /// How long a drive may take to answer a SYNC while enabling and stopping (the loop's own wait is
  /// its config's). nullopt: derived from the bus timing, see Cia402Bus::feedback_budget().
  std::optional<std::chrono::nanoseconds> feedback_budget;
  /// From the end of SYNC on the bus to a drive's first TPDO on it (its sampling and queuing); part
  /// of the derived budget.
  std::chrono::nanoseconds drive_latency{200'000};
  /// Feedback is lost (FaultKind::feedback_lost) after this many consecutive SYNCs without a
  /// drive's answer (see "Matching answers to SYNCs")...
  std::uint32_t max_missed_syncs = 3;
  /// ... or when more than this many of the last missed_window_syncs SYNCs went unanswered.
  std::uint32_t max_missed_in_window = 10;
  std::uint32_t missed_window_syncs = 1000;
  double bitrate_bit_s = 1e6;  ///< the bus's, for the derived budget and the bus load
  /// 0x1019 SYNC counter overflow value as the drives have it: none or 0 sends SYNC without data;
  /// 2..240 sends a 1-byte counter 1, 2, ..., overflow, 1, ... (CiA 301). One value for the bus:
  /// there is one SYNC.
  std::optional<std::uint8_t> sync_counter_overflow;
  std::chrono::nanoseconds boot_timeout{std::chrono::seconds(2)};
  std::chrono::nanoseconds sdo_timeout{std::chrono::milliseconds(200)};
  unsigned sdo_retries = 2;  ///< an SDO without an answer is sent again this often (not the safe start's)
  std::chrono::nanoseconds state_timeout{std::chrono::milliseconds(500)};  ///< per power-state step
  /// Written to 0x1017 when > 0; then a drive whose heartbeat does not come for
  /// kHeartbeatConsumerFactor times this long (the consumer time) has lost its heartbeat.
  std::uint16_t heartbeat_producer_ms = 0;
  NmtOnStop nmt_on_stop = NmtOnStop::pre_operational;

  // --- commissioning (hal/can/drive_commissioning.hpp, docs/drives.md) ------------------------
  NodeId master_node = *NodeId::from(127);  ///< jointd's own node-ID: its heartbeat's COB-ID
  /// jointd's heartbeat period (0x700 + master_node, from its own thread); 0: none produced.
  std::chrono::milliseconds master_heartbeat{100};
  /// Written to each drive's 0x1016:01 with master_node; 0: not written (nor 0x6007).
  std::uint16_t drive_consumer_time_ms = 300;
  std::chrono::nanoseconds mode_switch_timeout{std::chrono::seconds(5)};  ///< 0x6061 to read 10
};

/// The consumer time of a drive's heartbeat: this many times its producer time (0x1017), so that
/// one heartbeat lost or late by up to two periods (a loaded host, a busy drive) is no fault.
inline constexpr int kHeartbeatConsumerFactor = 3;
/// A statusword is stale after this many SYNCs without a TPDO from its drive: start-up names it
/// as missing feedback, not as the drive's state.
inline constexpr std::uint64_t kStaleSyncs = 3;

/// The age at which an event-driven statusword (its TPDO of type 254/255, repeated by the
/// drive's event timer 0x18xx:05) is late feedback: twice the event timer, so that one repetition
/// lost is forgiven, plus one period for the bus and the tick's own timing; in time and in the
/// SYNCs sent meanwhile (that age over the period), so that a stalled host (whose loop sent no
/// SYNC, the drive's frames not yet in) or ticks faster than the period are no late feedback. 0
/// (not watched) when the timer is 0: the drive sends it only on a change.
std::chrono::nanoseconds event_statusword_late_after(std::chrono::milliseconds event_timer,
                                                     std::chrono::nanoseconds period) noexcept;

/// What the master knows of one drive; updated by every read().
struct DriveStatus {
  cia402::PowerState power_state = cia402::PowerState::unknown;
  std::uint16_t statusword = 0;
  std::optional<NmtState> heartbeat;      ///< the last heartbeat's state, if any came
  hal::Clock::time_point heartbeat_at{};  ///< when it came
  std::uint16_t last_emcy_code = 0;       ///< 0: none, or the drive reset its errors; emcy_text() says what
  std::uint8_t last_emcy_register = 0;    ///< its error register (0x1001 at the time)
  hal::Clock::time_point last_emcy_at{};  ///< when it was taken in; epoch: none
  std::int8_t mode_display = 0;           ///< 0x6061 from the last TPDO that maps it
  /// EMCYs other than error resets (warnings included, e.g. 0x8110 CAN overrun at boot): counted
  /// for the summary, never a fault by themselves (a fault is the statusword's).
  std::uint64_t emcy_count = 0;
  /// Times the statusword's warning bit (7) was set (rising edges): counted, never a fault.
  std::uint64_t warnings = 0;
  /// Ticks whose SYNC went out but whose answer from this drive was not in by the deadline: each
  /// held the last sample (see "Matching answers to SYNCs").
  std::uint64_t missed_syncs = 0;
  std::uint32_t consecutive_missed = 0;  ///< of them, in a row up to the last tick
  std::uint32_t missed_in_window = 0;    ///< of them, in the last missed_window_syncs ticks
  /// Answers that came after their tick's deadline, before the next SYNC went on the wire:
  /// taken as the latest news, never as the next SYNC's answer.
  std::uint64_t late_answers = 0;
  /// Ticks whose event-driven statusword was older than event_statusword_late_after(): each held
  /// the last sample and counted in missed_syncs too, like a missed answer.
  std::uint64_t late_statuswords = 0;
  /// Second answers to one SYNC (a frame seen twice, another sender on the COB-ID): dropped.
  std::uint64_t duplicate_tpdos = 0;
  /// TPDOs longer than their mapping: the mapped bytes were used ("PDO length exceeded").
  std::uint64_t pdo_length_exceeded = 0;
  /// TPDOs shorter than their mapping: dropped.
  std::uint64_t short_tpdos = 0;
  /// SYNC on the wire → this drive's last TPDO of the cycle, over its on-time cycles since
  /// activate(): the last and the largest; the largest of the enabling cycles alone.
  std::chrono::nanoseconds latency_last{0};
  std::chrono::nanoseconds latency_max{0};
  std::chrono::nanoseconds enabling_latency_max{0};
  /// Frames on this node's COB-IDs that did not decode (wrong DLC, unknown SDO command or
  /// heartbeat state): ignored.
  std::uint64_t malformed_frames = 0;
  /// SDO responses that decoded but were not asked for (outside a transfer, or for another
  /// object than the one requested): ignored.
  std::uint64_t unexpected_frames = 0;
  /// A synchronous TPDO on a SYNC it is not due on (a divided TPDO off its phase, another
  /// sender on that COB-ID): taken as the latest news, counted.
  std::uint64_t extra_tpdos = 0;
};

/// The matching's counts of DriveStatus and the kernel's drops, summed (Cia402Arm::matching_counts).
struct MatchingCounts {
  std::uint64_t missed_syncs = 0;
  std::uint64_t late_answers = 0;
  std::uint64_t duplicate_tpdos = 0;
  std::uint64_t pdo_length_exceeded = 0;
  std::uint64_t short_tpdos = 0;
  std::uint64_t rx_dropped = 0;     ///< SocketStats::rx_dropped
  std::uint64_t rx_drop_ticks = 0;  ///< ticks in which the kernel dropped frames (Cia402Bus::rx_drop_ticks)
};

class Cia402Bus;

/// Waits for the feedback of the cycle that begin_cycle() started on each of `buses`: one ppoll
/// over all their sockets with one deadline, taking in every bus's frames as they come, until
/// every bus is complete() or the deadline passes (a flood of frames cannot hold it longer).
/// true when all are complete. Real-time: noexcept, allocation-free; at most kMaxJoints buses.
bool await_feedback(std::span<Cia402Bus* const> buses, hal::Clock::time_point deadline) noexcept;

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
  /// The commissioning run's look at the drives (jointd --commission, src/daemon/commission.hpp),
  /// after configure() and instead of activate(): NMT start, then SYNC cycles for `duration` with
  /// every drive sent disable voltage (controlword 0) and zero torque, so that nothing is ever
  /// enabled, while the answers are matched and the latency measured as in the enabling cycles
  /// (DriveStatus::enabling_latency_max). Throws CanError naming a drive whose feedback did not
  /// come fresh in switch on disabled by the end. deactivate() then stops it as after a run.
  void observe_disabled(std::chrono::nanoseconds duration);
  /// What drive `joint` holds of its commissioning, read back by SDO (hal/can/drive_readback.hpp):
  /// after configure(), for jointd --commission. Not real-time; throws CanError.
  DriveReadBack read_back(std::size_t joint);
  /// Drive `joint`'s device name (0x1008) as configure() read it; empty when it has none.
  const std::string& device_name(std::size_t joint) const noexcept { return drives_[joint].device_name; }
  /// A drive's last converted feedback (position in joint units), as read() gave it.
  const hal::JointFeedback& last_feedback(std::size_t joint) const noexcept { return drives_[joint].feedback; }

  hal::IoStatus read(hal::Clock::time_point feedback_deadline,
                     JointArray<hal::JointFeedback>& feedback) noexcept override;
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override;
  void halt(hal::DriveStop stop) noexcept override;
  hal::IoFault io_fault() const noexcept override { return io_fault_; }
  void drive_states(std::span<hal::DriveState> out) const noexcept override;
  /// Drive `joint`'s state (the bus index left 0).
  hal::DriveState drive_state(std::size_t joint) const noexcept;

  // --- read() in pieces, for Cia402Arm; real-time (noexcept, allocation-free), after activate(),
  // once per tick in this order: begin_cycle(), await_feedback() (or take_pending() whenever fd()
  // is readable, until complete() or the deadline), finish_cycle().
  /// The hand-over from the SyncKeeper, the first cycle's after activate() or a halt: the keeper's
  /// SYNCs counted and their answers waited for (take_kept()); then none is owed. A no-op once the
  /// loop sends SYNC alone. Its wait is before the cycle's SYNC, so it is not the cycle's feedback
  /// budget: read() and Cia402Arm::read() move their deadline on by the time it took.
  void take_over_sync() noexcept;
  /// Sends SYNC (with the counter when configured), whatever the last one is still owed; what each
  /// synchronous TPDO is owed starts when it is on the wire (see "Matching answers to SYNCs").
  /// Hands over first (take_over_sync()) where read() did not.
  void begin_cycle() noexcept;
  /// The socket's file descriptor, to wait on for take_pending(); valid from configure() on
  /// (or from construction, on an adopted socket).
  int fd() const noexcept { return socket_->fd(); }
  /// Takes in what is queued on the socket without waiting, complete() or not (duplicates and late
  /// answers are counted in their tick), until the queue is empty or `deadline` has passed
  /// (checked after each record: a flood cannot hold the tick). false
  /// when the socket failed (a bus error this cycle): nothing more will come on it.
  bool take_pending(hal::Clock::time_point deadline) noexcept;
  /// Every synchronous TPDO of every drive has answered the last SYNC: the cycle's feedback is in.
  bool complete() const noexcept;
  /// The cycle's feedback of this bus's drives (feedback[i] is drive i, in the order of
  /// Cia402BusSetup::drives), converted to SI units, and its worst fault (in io_fault()).
  hal::IoStatus finish_cycle(JointArray<hal::JointFeedback>& feedback) noexcept;
  const Cia402BusSetup& setup() const noexcept { return setup_; }

  const DriveStatus& status(std::size_t joint) const noexcept { return drives_[joint].status; }
  /// The rated torque each drive reported (0x6076), N·m; known after configure().
  double rated_torque_nm(std::size_t joint) const noexcept { return drives_[joint].units.rated_torque_nm; }
  /// How long after its SYNC a cycle's feedback may take: Cia402BusSetup::feedback_budget when
  /// given, else cycle_feedback_bus_time() + drive_latency. For the loop's wait and the enabling
  /// and stopping cycles.
  std::chrono::nanoseconds feedback_budget() const noexcept;
  /// For the daemon's start-up log: a warning when the configured budget is shorter than the bus
  /// can deliver one cycle's feedback plus the drive latency (then every tick is late); nullopt
  /// when it is not, or when the budget is derived. Not real-time.
  std::optional<std::string> budget_warning() const;
  /// The drive latency measured in the enabling cycles (SYNC on the wire → each drive's last TPDO,
  /// the largest), for the log after activate(): "node 1 0.412 ms, node 2 0.388 ms"; with a
  /// warning when one does not fit `loop_budget` (the loop's wait after SYNC) or the period.
  /// Not real-time.
  std::string latency_report(std::chrono::nanoseconds loop_budget) const;
  /// What deactivate() did, for the log ("node 1: quick stop active, NMT pre-operational"), with
  /// the error register and history of drives that were in fault.
  const std::string& stop_report() const noexcept { return stop_report_; }
  /// What configure() found and set on each drive, for the log ("node 1 'X' (device type ...): ...").
  const std::string& setup_report() const noexcept { return setup_report_; }
  /// jointd's heartbeats sent so far (0 when none is produced).
  std::uint64_t heartbeats_sent() const noexcept { return heartbeat_ ? heartbeat_->sent() : 0; }
  /// The largest time between two SYNCs sent outside the loop's ticks (SyncKeeper::largest_gap):
  /// from the enabling to the first tick, and in deactivate()'s SDO phase. Also in stop_report().
  std::chrono::nanoseconds largest_kept_sync_gap() const noexcept {
    return keeper_ ? keeper_->largest_gap() : std::chrono::nanoseconds{0};
  }
  /// Error frames seen since start: bus-off, error passive, controller overflows.
  const ErrorFrame& bus_errors() const noexcept { return bus_errors_; }
  /// Frames the kernel dropped for this bus's socket, its receive queue full (SO_RXQ_OVFL).
  std::uint64_t rx_dropped() const noexcept { return socket_ ? socket_->stats().rx_dropped : 0; }
  /// Of them, those the last finish_cycle() saw dropped since the one before; real-time.
  std::uint32_t rx_dropped_last_tick() const noexcept { return rx_drops_.last(); }
  /// The ticks in which the kernel dropped frames of this bus's socket.
  std::uint64_t rx_drop_ticks() const noexcept { return rx_drops_.ticks(); }
  /// Frames on none of the drives' COB-IDs (another node's objects, unknown COB-IDs), ignored.
  /// An opened socket's kernel filter keeps them out; an adopted one delivers them.
  std::uint64_t foreign_frames() const noexcept { return foreign_frames_; }
  /// The bad input seen since start, per node and in total; empty when there was none. Also at
  /// the end of stop_report(). Not real-time (allocates).
  std::string bad_input_report() const;

 private:
  /// One synchronous TPDO's bookkeeping (see "Matching answers to SYNCs").
  struct TpdoTrack {
    std::uint8_t divider = 0;  ///< its transmission type 1..240; 0: event-driven
    std::uint8_t phase = 0;    ///< due on the SYNCs whose count since NMT start is ≡ phase mod divider
    bool owed = false;         ///< due on the SYNC on the wire, not yet answered
    bool owed_before = false;  ///< owed on the SYNC before when this one went on the wire
    bool answered = false;     ///< answered on the SYNC on the wire
    /// Answers owed to the SyncKeeper's SYNCs counted since the master's last SYNC: a drive answers
    /// in order, so its next answers are theirs (the latest news, owed nothing else).
    std::uint32_t kept_owed = 0;
    /// kept_owed when the master's SYNC went on the wire: still theirs, forgiven at its next SYNC.
    std::uint32_t kept_before = 0;
    /// Answers owed to the keeper's SYNCs that filled a wait of the master's (count_filled_syncs):
    /// they come after the answers owed before them, and nobody waits for them; older debts at
    /// the master's next SYNC.
    std::uint32_t filled_owed = 0;
    /// Event-driven: when it last came (CLOCK_REALTIME, as Received::at), or NMT start...
    std::chrono::nanoseconds came_at{0};
    std::uint64_t came_at_sync = 0;  ///< ... and syncs_ then
    std::uint64_t due = 0;           ///< SYNCs it was due on since NMT start
    std::uint64_t answers = 0;       ///< answers since NMT start
    std::uint64_t frames = 0;        ///< frames on its COB-ID since start-up, for start-up messages
    std::uint64_t short_frames = 0;  ///< of them, too short for the mapping
    std::uint8_t short_dlc = 0;      ///< the last short one's DLC
  };
  struct Drive {
    DriveSetup setup;
    DriveUnits units;
    std::string device_name;  ///< 0x1008, as commissioning read it
    DriveStatus status;
    hal::JointFeedback feedback;
    ProcessData actual;                                 ///< what the TPDOs carried last
    ProcessData command;                                ///< what the RPDOs carry
    std::array<TpdoTrack, kMaxPdos> tpdos{};            ///< indexed like setup.mapping.tpdos
    int position_tpdo = -1;                             ///< the TPDO that maps position actual
    int event_statusword_tpdo = -1;                     ///< an event-driven TPDO that maps the statusword
    std::chrono::nanoseconds statusword_late_after{0};  ///< event_statusword_late_after() for it; 0: not watched
    bool velocity_mapped = true;  ///< some TPDO maps velocity actual; else estimated from position
    std::optional<std::uint64_t> last_position_sample;  ///< `due` of the last on-time position sample
    double last_position_rad = 0.0;                     ///< its position
    bool statusword_seen = false;                       ///< any statusword since start-up
    bool following_confirmed = false;                   ///< bit 12 was seen set in operation enabled since activate()
    bool fault_seen = false;                            ///< in fault or fault reaction active since activate()
    bool booted = false;
    bool rebooted = false;              ///< a boot-up after NMT start: drive_rebooted
    bool answered_since_start = false;  ///< a TPDO since NMT start: its NMT state is operational
    std::uint64_t last_tpdo_sync = 0;   ///< syncs_ when its last TPDO came
    /// What each event-driven RPDO (indexed like setup.mapping.rpdos) carried when last sent.
    std::array<std::optional<Frame>, kMaxPdos> event_rpdo_sent{};
    /// The last missed_window_syncs ticks, 1 where the drive missed (a ring at window_at).
    std::vector<std::uint8_t> missed_window;
    std::size_t window_at = 0;
    std::chrono::nanoseconds cycle_latency{0};  ///< SYNC on the wire → its latest on-time TPDO

    bool fresh() const noexcept;
    /// Its event-driven statusword is older than statusword_late_after at `now` (CLOCK_REALTIME),
    /// and so many periods' SYNCs went out since: `syncs` now.
    bool statusword_late(std::chrono::nanoseconds now, std::uint64_t syncs,
                         std::chrono::nanoseconds period) const noexcept;
  };

  void open_socket();
  /// A received frame or error frame: a TPDO, EMCY, heartbeat, SDO response, or the echo of our
  /// SYNC (which starts its cycle: see "Matching answers to SYNCs").
  void dispatch(const Received& rx) noexcept;
  /// A frame without its receive details (from SdoClient): dated now, never an echo.
  void dispatch(const Frame& frame) noexcept;
  void dispatch(const Frame& frame, std::chrono::nanoseconds at, bool own) noexcept;
  /// EMCY, heartbeat, SDO response; anything else is a foreign frame.
  void dispatch_other(const Frame& frame) noexcept;
  void take_tpdo(Drive& d, std::size_t k, const Frame& f, std::chrono::nanoseconds at) noexcept;
  /// The values of an answer (or of an event-driven TPDO) into the drive's state.
  void take_values(Drive& d, std::size_t k, const ProcessData& data, ProcessFields fields, bool on_time) noexcept;
  /// dispatch() for the lifecycle's SDO phases (the keeper's SYNCs are not counted there): an
  /// answer owed nothing is the latest news.
  void dispatch_settling(const Frame& frame) noexcept;
  /// The bookkeeping of one SYNC the SyncKeeper sent: on the wire; each synchronous TPDO due on
  /// it owes it an answer (kept_owed), which is the latest news when it comes.
  void count_sync() noexcept;
  /// The SYNCs the keeper sent since its last take() counted, and their answers waited for up to
  /// a period (or the budget, if longer) after its last one: none is then taken for the
  /// master's next SYNC's answer, nor counted as a duplicate. A SYNC the keeper fills a hole of
  /// that wait with is counted before the next frame is taken, so that its answers are its own.
  /// Returns how many it counted before the wait.
  std::uint64_t take_kept() noexcept;
  /// The SYNCs the keeper filled the holes of a wait of the master's with (take_kept()'s, or a
  /// cycle's before the first write() or after a halt), counted before the frames that may answer
  /// them are taken: each synchronous TPDO due on one owes it an answer (filled_owed), after what
  /// was owed before it; the wait does not wait for them (a drive that answers late would make it
  /// chase them). Real-time.
  void count_filled_syncs() noexcept;
  /// The end of activate(), SYNC kept running: the enabling cycles' late answers taken in
  /// (bounded), so that none is taken for a later SYNC's.
  void settle_kept();
  /// Takes in what is queued on the socket without waiting, outside the real-time phase.
  void drain_queue() noexcept;
  /// Writes what watches jointd on every drive: 0x1016:01 (the consumer of the master's
  /// heartbeat: its entry, or 0) and 0x1006 (the SYNC period a SYNC consumer watches: the
  /// period, or 0; optional).
  void write_watches(bool armed);
  /// What a drive that stopped answering said last, for start-up errors: its TPDOs' age, its
  /// power state then, its NMT state and its last EMCY.
  std::string silence_text(const Drive& d) const;
  /// "node 1 went pre-operational (last EMCY 0x8100 ...)" for a drive whose heartbeat left
  /// operational, "node 1 rebooted (boot-up during the run)"; empty otherwise.
  std::string nmt_change_text(const Drive& d) const;
  void send_sync() noexcept;
  /// A SYNC went on the wire at `at`: older debts are forgiven, the TPDOs due on it are owed.
  void sync_on_wire(std::chrono::nanoseconds at) noexcept;
  /// The tick's verdict on one drive's feedback: counts a miss; true when its feedback is lost.
  bool count_miss(Drive& d, bool missed) noexcept;
  /// Zeroes the matching's counts and state at NMT start.
  void reset_matching() noexcept;
  /// Why a drive's cycle is not fresh, for start-up messages ("no answer on 0x281 to the last
  /// SYNC: 37 frames on 0x281 had DLC 4, the mapping needs 8"). Not real-time.
  std::string missing_feedback_text(const Drive& d) const;
  /// Each drive's RPDOs: the controlword and the torque (zero when torque_nm is null); an
  /// event-driven RPDO only when its data changed since it was last sent, or when `all`.
  hal::IoStatus send_rpdos(const JointArray<std::uint16_t>& controlwords, const JointArray<double>* torque_nm,
                           bool all) noexcept;
  void send_nmt(NmtCommand command);
  void send_nmt(NmtCommand command, NodeId node);
  /// Waits up to boot_timeout for the boot-up of every drive not booted; false when one is missing.
  bool await_boot_up();
  std::string missing_boot_ups() const;
  void set_up_drive(Drive& d);
  /// NMT start and the matching's, heartbeats' and drives' bookkeeping from it (activate() and
  /// observe_disabled()).
  void start_nodes();
  /// Runs SYNC cycles, sending each drive the controlword `step(drive)` chooses, until every
  /// drive is `done`, or throws after state_timeout naming the drive's state.
  template <typename Step, typename Done>
  void cycle_until(Step step, Done done, const std::string& goal);
  /// cycle_until with its own time in one state (the enable guard's wait).
  template <typename Step, typename Done>
  void cycle_until(Step step, Done done, const std::string& goal, std::chrono::nanoseconds state_timeout);
  /// The enable guard: in switched on, cycles until every drive is at rest, or throws EnableRefused.
  void await_rest();
  /// The error register (0x1001) and error history (0x1003) of a drive, by SDO, for the report.
  std::string error_report(const Drive& d);

  Cia402BusSetup setup_;
  std::optional<CanSocket> socket_;
  std::vector<Drive> drives_;
  std::chrono::nanoseconds derived_budget_{0};
  ErrorFrame bus_errors_{};
  RxDropsPerTick rx_drops_;
  std::optional<FaultKind> cycle_bus_error_;  ///< the worst error frame of this cycle
  std::uint64_t foreign_frames_ = 0;
  std::uint64_t syncs_ = 0;                   ///< SYNCs queued since NMT start
  std::uint64_t wire_syncs_ = 0;              ///< of them, known on the wire (echoed; without echo: queued)
  std::uint64_t finished_syncs_ = 0;          ///< syncs_ at the last finish_cycle(): its answers are late now
  std::chrono::nanoseconds wire_at_{0};       ///< when the last SYNC went on the wire (CLOCK_REALTIME)
  std::chrono::nanoseconds last_sync_at_{0};  ///< when the last SYNC was queued (CLOCK_REALTIME)
  hal::Clock::time_point sync_sent_at_{};     ///< when the last SYNC of the master's own went
  /// Every SYNC sent on this bus, the keeper's too: the master heartbeat follows it.
  std::atomic<std::uint64_t> syncs_sent_{0};
  bool consumers_cleared_ = false;  ///< deactivate() set 0x1016:01 = 0: activate() arms it again
  std::uint8_t sync_counter_ = 0;   ///< the last SYNC counter sent (with sync_counter_overflow)
  TxStatus sync_status_ = TxStatus::sent;
  bool realigning_ = false;   ///< in cycle_until: a divided TPDO's first answer sets its phase
  bool settling_ = false;     ///< in a hand-over or an SDO phase: answers owed nothing are stragglers
  bool started_ = false;      ///< NMT start sent: deactivate() has work to do
  bool events_owed_ = false;  ///< the first write() after activate() sends every event-driven RPDO
  std::optional<hal::DriveStop> halt_;
  hal::IoFault io_fault_;
  std::string stop_report_;
  std::string setup_report_;
  std::optional<HeartbeatProducer> heartbeat_;  // after socket_: stops before it closes
  std::optional<SyncKeeper> keeper_;            // likewise
};

}  // namespace jointd::can
