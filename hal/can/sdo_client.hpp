#pragma once
// Blocking expedited SDO client for start-up (not real-time): one request, then wait for the
// matching response of that node within a timeout. Every other frame that arrives meanwhile
// goes to a callback (the master keeps boot-ups, heartbeats and EMCYs, and counts SDO responses
// that do not decode or name another object). Every failure throws
// CanError naming the node, the object, what was sent and what came back, e.g.
//   "node 1: SDO write 0x6060:00 = 10 aborted by the drive: invalid value for parameter (0x06090030)".

#include <chrono>
#include <functional>
#include <string>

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

  SdoClient(CanSocket& socket, std::chrono::nanoseconds timeout, OtherFrame on_other_frame)
      : socket_(socket), timeout_(timeout), on_other_(std::move(on_other_frame)) {}

  SdoData read(NodeId node, ObjectAddress object);
  void write(NodeId node, ObjectAddress object, SdoData data);

  /// read() of an object of type T: a reply of another size is an error.
  template <std::integral T>
  T read_as(NodeId node, ObjectAddress object) {
    const SdoData d = read(node, object);
    if (const auto v = d.as<T>()) return *v;
    throw CanError(describe(node, object) + ": expected " + std::to_string(sizeof(T)) + " data bytes, the drive sent " +
                   std::to_string(d.size_bytes()));
  }

 private:
  SdoResponse transfer(NodeId node, ObjectAddress object, const Frame& request, const std::string& what);
  static std::string describe(NodeId node, ObjectAddress object);

  CanSocket& socket_;
  std::chrono::nanoseconds timeout_;
  OtherFrame on_other_;
};

}  // namespace jointd::can
