#pragma once
// Blocking SDO client for start-up (not real-time: it allocates, throws and waits): one transfer
// at a time, each request answered within a timeout by the node it went to. Every other frame
// that arrives meanwhile goes to a callback (the master keeps boot-ups, heartbeats and EMCYs, and
// counts SDO responses that do not decode or name another object).
//
// Supported (CiA 301; the frames are hal/can/sdo.hpp's, see docs/design.md, "Real drives"):
//   - expedited upload: the answer with its size (0x43/0x47/0x4B/0x4F) and without (0x42: four
//     data bytes, read_as<T> takes T's low bytes), and answers shorter than 8 bytes that hold
//     their data;
//   - segmented upload (0x41/0x40, then 0x60 | t<<4 requests), bounded by a maximum size;
//   - expedited download (<= 4 bytes) and segmented download (0x21, then segments);
//   - aborts from the drive, whatever their padding or reserved bits and whatever object they
//     name (some drives do not echo the index): the node runs one transfer at a time, so its
//     abort ends the one under way.
// Not supported: block transfers (a drive that only offers those for an object answers the
// initiate with an abort; jointd never asks for one), SDO over other COB-IDs than the default
// 0x600 + n / 0x580 + n, several transfers at once.
//
// The client ends a transfer that went wrong as CiA 301 asks: silence past the timeout → it sends
// the drive an abort 0x05040000 (protocol timed out), and retries the whole transfer (from the
// initiate) as often as the constructor says; a toggle bit that did not alternate → abort
// 0x05030000; a length it cannot take → abort 0x05040005 (out of memory), 0x06070012 or
// 0x06070013; an answer of the wrong kind → abort 0x05040001. A drive's abort is not answered.
//
// Every failure throws CanError naming the node, the object, what was sent and what came back, e.g.
//   "node 1: object 0x6060:00: SDO write of 10 aborted by the drive: invalid value for parameter (0x06090030)".

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hal/can/can_error.hpp"
#include "hal/can/can_socket.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/can/sdo.hpp"

namespace jointd::can {

/// An SDO the drive aborted: the message as for every CanError, and the code to act on (a missing
/// optional object, 0x06020000, is skipped by the commissioning).
class SdoAbortError : public CanError {
 public:
  SdoAbortError(const std::string& what, SdoAbortCode code) : CanError(what), code_(code) {}
  SdoAbortCode code() const noexcept { return code_; }

 private:
  SdoAbortCode code_;
};

class SdoClient {
 public:
  using OtherFrame = std::function<void(const Frame&)>;

  /// What read_bytes / read_string take unless told otherwise: a device name or a version
  /// string, not a firmware image.
  static constexpr std::size_t kDefaultMaxBytes = 256;

  /// `timeout` bounds each wait for one answer (a segmented transfer waits once per segment).
  /// `retries`: how many times a transfer the drive left unanswered starts again (0: never).
  SdoClient(CanSocket& socket, std::chrono::nanoseconds timeout, OtherFrame on_other_frame, unsigned retries = 0)
      : socket_(socket), timeout_(timeout), on_other_(std::move(on_other_frame)), retries_(retries) {}

  /// The object's value of 1..4 bytes: an expedited answer (with or without its size), or a
  /// segmented one of at most 4 bytes.
  SdoData read(NodeId node, ObjectAddress object);

  /// read() of an object of type T: an answer whose indicated size is not sizeof(T) is an error;
  /// one without a size gives T's low bytes.
  template <std::integral T>
  requires(sizeof(T) <= 4) T read_as(NodeId node, ObjectAddress object) {
    const SdoData d = read(node, object);
    if (const auto v = d.as<T>()) return *v;
    throw CanError(describe(node, object) + ": expected " + std::to_string(sizeof(T)) + " data bytes, the drive sent " +
                   std::to_string(d.size_bytes()) + (d.size_indicated() ? "" : " without indicating a size"));
  }

  /// The object's bytes, expedited or segmented; more than max_bytes is an error (the transfer is
  /// aborted). An expedited answer without a size gives its 4 data bytes.
  std::vector<std::uint8_t> read_bytes(NodeId node, ObjectAddress object, std::size_t max_bytes = kDefaultMaxBytes);
  /// read_bytes() of a VISIBLE_STRING (0x1008 device name, 0x1009/0x100A versions), without the
  /// NUL terminators some drives send.
  std::string read_string(NodeId node, ObjectAddress object, std::size_t max_bytes = kDefaultMaxBytes);
  /// read_string() of an optional, informative string (0x1008): a longer one is cut to its
  /// first max_bytes rather than refused (the client ends the upload there with the abort
  /// 0x05040005, as CiA 301 lets it), and says so.
  struct StringPrefix {
    std::string text;
    bool truncated = false;  ///< the drive had more than max_bytes
  };
  StringPrefix read_string_prefix(NodeId node, ObjectAddress object, std::size_t max_bytes);

  /// Expedited write of 1..4 bytes.
  void write(NodeId node, ObjectAddress object, SdoData data);
  /// Writes the bytes: expedited for 1..4, segmented for more. Precondition: not empty.
  void write_bytes(NodeId node, ObjectAddress object, std::span<const std::uint8_t> bytes);

 private:
  struct Upload;
  struct Silence;
  struct Transfer;
  struct Answer {
    SdoResponse response;
    Frame frame;  ///< as it came, for messages
  };

  /// What an upload longer than its maximum does: fail (abort and throw) or keep the maximum.
  enum class Overflow : std::uint8_t { fail, truncate };
  Upload upload(NodeId node, ObjectAddress object, std::size_t max_bytes, const std::string& what, Overflow overflow);
  void download_segmented(NodeId node, ObjectAddress object, std::span<const std::uint8_t> bytes);

  /// Runs one attempt of a transfer, again after each timeout while retries remain.
  template <typename Attempt>
  auto with_retries(const Transfer& t, Attempt attempt) -> decltype(attempt());

  void send(const Transfer& t, const Frame& frame, const std::string& stage);
  /// The next frame on the node's response COB-ID that `take` accepts; every other goes to
  /// on_other_. Throws Silence at the timeout.
  Frame await(const Transfer& t, const std::function<bool(const Frame&)>& take, const std::string& stage);
  /// The answer to an initiate request: a response for the object asked for (a drive's abort
  /// throws).
  Answer await_initiate_answer(const Transfer& t);
  /// Sends the drive an abort (best effort: the transfer failed already) and throws `message`.
  [[noreturn]] void fail(const Transfer& t, SdoAbortCode code, const std::string& message);
  /// Throws the drive's abort as SdoAbortError, naming the object the abort names when that is
  /// not the transfer's.
  [[noreturn]] void throw_drive_abort(const Transfer& t, const SdoResponse& abort);

  static std::string describe(NodeId node, ObjectAddress object);

  CanSocket& socket_;
  std::chrono::nanoseconds timeout_;
  OtherFrame on_other_;
  unsigned retries_;
};

}  // namespace jointd::can
