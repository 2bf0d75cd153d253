#include "hal/can/sdo_client.hpp"

#include <cstdio>

#include "hal/can/can_error.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

std::string SdoClient::describe(NodeId node, ObjectAddress object) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "node %u: object 0x%04X:%02X", node.value(), object.index, object.sub_index);
  return buf;
}

SdoData SdoClient::read(NodeId node, ObjectAddress object) {
  const SdoResponse r = transfer(node, object, encode_sdo_read_request(node, object), "read");
  if (r.kind != SdoResponseKind::read_data)
    throw CanError(describe(node, object) + ": the drive answered a read with a write confirmation");
  return r.data;
}

void SdoClient::write(NodeId node, ObjectAddress object, SdoData data) {
  const SdoResponse r = transfer(node, object, encode_sdo_write_request(node, object, data),
                                 "write of " + std::to_string(data.raw()));
  if (r.kind != SdoResponseKind::write_done)
    throw CanError(describe(node, object) + ": the drive answered a write with read data");
}

SdoResponse SdoClient::transfer(NodeId node, ObjectAddress object, const Frame& request, const std::string& what) {
  if (socket_.send(request) != TxStatus::sent)
    throw CanError(describe(node, object) + ": cannot send the SDO " + what + " on " + socket_.name() +
                   " (transmit queue full or interface down)");
  const auto deadline = CanSocket::Clock::now() + timeout_;
  const std::uint16_t response_id = sdo_response_cob_id(node);
  while (true) {
    const Received rx = socket_.receive(deadline);
    if (rx.status == RxStatus::timeout)
      throw CanError(describe(node, object) + ": no answer to the SDO " + what + " within " +
                     std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(timeout_).count()) + " ms");
    if (rx.status == RxStatus::failed) throw CanError(describe(node, object) + ": the CAN socket failed during the SDO " + what);
    if (rx.status != RxStatus::frame) continue;
    if (rx.frame.cob_id != response_id) {
      on_other_(rx.frame);
      continue;
    }
    const Decoded<SdoResponse> r = decode_sdo_response(node, rx.frame);
    // A response for another object (a stale or unsolicited one) is not ours: the master counts
    // it (as it counts one that does not decode), and the wait goes on.
    if (!r || r->object != object) {
      on_other_(rx.frame);
      continue;
    }
    if (r->kind == SdoResponseKind::abort) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%08X", static_cast<unsigned>(r->abort_code));
      throw SdoAbortError(describe(node, object) + ": SDO " + what + " aborted by the drive: " +
                              std::string(sdo_abort_message(r->abort_code)) + " (" + code + ")",
                          r->abort_code);
    }
    return *r;
  }
}

}  // namespace jointd::can
