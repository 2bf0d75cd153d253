#pragma once
// A SocketCAN CAN_RAW socket bound to one interface, filtered to the COB-IDs its user reads.
//
// Lifecycle: open() (or adopt()) at start-up, not real-time, throws CanError with a message that
// says what to do. After that, send(), receive() and stats() are noexcept, allocation-free and
// real-time safe: trouble comes back as a status value, never as an exception or a log line.
// One thread uses a socket at a time.
//
// I/O never blocks on the socket: a full transmit queue (ENOBUFS from the device queue, EAGAIN
// from the socket buffer) is counted and reported, never waited on; receive() waits at most until
// the caller's deadline.

#include <linux/can/error.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "hal/can/error_frame.hpp"
#include "hal/can/frame.hpp"
#include "util/monotonic_clock.hpp"

namespace jointd::can {

enum class TxStatus : std::uint8_t {
  sent,
  queue_full,  ///< ENOBUFS or EAGAIN: dropped and counted; the bus is overloaded or off
  failed,      ///< any other error (see last_errno()); the socket is unusable
};

enum class RxStatus : std::uint8_t {
  frame,        ///< Received::frame holds a data frame that passed the filter
  error_frame,  ///< Received::error holds what the controller reported
  timeout,      ///< nothing arrived before the deadline
  failed,       ///< the socket is broken (see last_errno(); 0: the peer of an adopted fd closed)
};

struct Received {
  RxStatus status = RxStatus::timeout;
  Frame frame{};       ///< status == frame only
  ErrorFrame error{};  ///< status == error_frame only
  /// status == frame: the echo of a frame this socket sent (MSG_CONFIRM), on the wire at `at`.
  bool own = false;
  /// When the record arrived, CLOCK_REALTIME: the kernel's receive timestamp (SO_TIMESTAMPNS),
  /// or, on a socket that gives none, the time receive() took it. For ordering frames against a
  /// SYNC and for latencies, never for deadlines (those are the loop's MonotonicClock).
  std::chrono::nanoseconds at{0};
};

/// Running totals since open; a tick reads them to report trouble without logging.
struct SocketStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_queue_full = 0;
  std::uint64_t tx_failed = 0;
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_error_frames = 0;
  /// Records that are no classic 11-bit data frame (29-bit, RTR, wrong size): skipped.
  std::uint64_t rx_ignored = 0;
  std::uint64_t rx_failed = 0;
  /// Frames the kernel dropped for this socket because its receive queue was full (SO_RXQ_OVFL:
  /// the socket's running count, as of the last record received). 0 on an adopted socket.
  std::uint64_t rx_dropped = 0;
};

/// What a received record's control messages say (CanSocket::receive asks for both).
struct ReceiveDetails {
  /// The kernel's receive timestamp (SO_TIMESTAMPNS), CLOCK_REALTIME; 0 when there was none.
  std::chrono::nanoseconds at{0};
  /// The socket's running count of frames the kernel dropped, its receive queue full
  /// (SO_RXQ_OVFL, a u32 that wraps); none when the record did not carry it.
  std::optional<std::uint32_t> dropped;
};
/// Parses the control messages of a record received with recvmsg(); others are skipped.
/// Real-time: noexcept, allocation-free.
ReceiveDetails receive_details(const msghdr& message) noexcept;

class CanSocket {
 public:
  using Clock = MonotonicClock;  ///< the loop's clock, so its deadlines pass straight through

  /// Error classes delivered as error frames (CAN_RAW_ERR_FILTER): what the master acts on.
  /// Arbitration, protocol, bus and ACK errors are left out: on a broken bus they come with
  /// every frame and would flood the loop; their effect shows as tx_queue_full and bus-off.
  static constexpr std::uint32_t kErrorClasses = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;

  /// Whether open() asks for the socket's own frames back (CAN_RAW_RECV_OWN_MSGS): each frame it
  /// sent whose COB-ID passes its filter is received once it went on the wire, as Received::own.
  enum class OwnFrames : std::uint8_t { dropped, echoed };

  /// Opens a CAN_RAW socket on `interface` that receives exactly the classic data frames whose
  /// 11-bit identifier is listed in `cob_ids` (none if empty) and the error frames of
  /// kErrorClasses, each with its kernel receive timestamp and the socket's drop count; its own
  /// frames only with OwnFrames::echoed. Throws CanError when the interface does not exist or
  /// is down, the kernel has no CAN, a COB-ID is not 11-bit, or binding fails.
  static CanSocket open(const std::string& interface, std::span<const std::uint16_t> cob_ids,
                        OwnFrames own = OwnFrames::dropped);

  /// Takes ownership of a connected datagram socket whose records are `struct can_frame`, e.g.
  /// one end of socketpair(AF_UNIX, SOCK_SEQPACKET): for tests and fakes without CAN. No kernel
  /// filtering happens on it and no own frame comes back (echoes_own() is false); its records get
  /// the kernel's receive timestamps where the socket type has them (AF_UNIX does). `name`
  /// appears in messages. Throws CanError if fd < 0.
  static CanSocket adopt(int fd, std::string name);

  /// A second socket on the same file (dup): for a sender on another thread, e.g. the master's
  /// heartbeat beside an adopted socket. Its stats are its own. Throws CanError if dup fails.
  CanSocket duplicate(std::string name) const;

  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;
  ~CanSocket();

  /// Queues one frame without waiting. Precondition: frame.cob_id <= kMaxCobId,
  /// frame.dlc <= kMaxDataBytes.
  TxStatus send(const Frame& frame) noexcept;

  /// The next frame or error frame, waiting (poll) until `deadline` at the latest. A deadline
  /// in the past still returns what is already queued, so it also drains without waiting.
  Received receive(Clock::time_point deadline) noexcept;

  const SocketStats& stats() const noexcept { return stats_; }
  /// errno of the most recent queue_full or failed status.
  int last_errno() const noexcept { return last_errno_; }
  const std::string& name() const noexcept { return name_; }
  /// The socket receives its own frames back once on the wire (opened with OwnFrames::echoed).
  bool echoes_own() const noexcept { return echoes_own_; }
  /// CLOCK_REALTIME now, the clock of Received::at.
  static std::chrono::nanoseconds wall_now() noexcept;
  /// The file descriptor, for a caller that waits on several sockets in one poll (then receive()s).
  int fd() const noexcept { return fd_; }

 private:
  CanSocket(int fd, std::string name) noexcept;

  int fd_ = -1;
  std::string name_;
  SocketStats stats_;
  int last_errno_ = 0;
  bool echoes_own_ = false;
};

}  // namespace jointd::can
