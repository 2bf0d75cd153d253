// Every CANopen / CiA 402 decoder of hal/can on arbitrary input, through the socket layer's frame
// acceptance: the input is one raw record (struct can_frame or any other size, with any flags:
// error frames, 29-bit, RTR, length above 8) written to a socketpair that a CanSocket adopted.
// What the socket accepts is decoded by every decoder, for the node the COB-ID names. Besides
// "no crash, no UB", a decoded value must encode back to the same frame (the default mapping's
// PDOs through pdo_map.hpp's pack/unpack), and an SDO request or
// response must survive encode → decode.
#include <sys/socket.h>

#include <cstdlib>
#include <cstring>
#include <string_view>

#include "hal/can/can_socket.hpp"
#include "hal/can/cia402_codec.hpp"
#include "hal/can/error_frame.hpp"
#include "hal/can/little_endian.hpp"

namespace {

using namespace jointd::can;

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "property violated: %s\n", what);
    std::abort();
  }
}

void decode_everything(const Frame& f) {
  require(f.dlc <= kMaxDataBytes && f.cob_id <= kMaxCobId, "the socket delivers classic frames");
  for (std::size_t i = f.dlc; i < kMaxDataBytes; ++i) require(f.data[i] == 0, "bytes past dlc are zero");
  (void)to_candump(f);
  const NodeId node = *NodeId::from((f.cob_id & 0x7F) == 0 ? 1 : f.cob_id & 0x7F);

  if (const auto nmt = decode_nmt(f)) {
    const Frame again = nmt->node_id == 0 ? encode_nmt_all(nmt->command)
                                          : encode_nmt(nmt->command, *NodeId::from(nmt->node_id));
    require(again == f, "NMT round trip");
  }
  (void)to_string(decode_sync(f));
  if (const auto hb = decode_heartbeat(node, f)) require(encode_heartbeat(node, *hb) == f, "heartbeat round trip");
  if (const auto e = decode_emcy(node, f)) require(encode_emcy(node, *e) == f, "EMCY round trip");
  // The default mapping's PDOs: what unpacks packs back to the same frame (every byte is mapped).
  for (const PdoLayout& layout : {default_rpdo1(node), default_tpdo1(node), default_tpdo2(node)}) {
    ProcessData p;
    if (const auto fields = unpack_pdo(layout, f, p)) {
      require(pack_pdo(layout, p) == f, "default PDO round trip");
      if (has(*fields, ProcessField::statusword)) (void)to_string(cia402::decode_power_state(p.statusword));
    }
  }

  if (const auto r = decode_sdo_request(node, f)) {
    const Frame again = r->kind == SdoRequestKind::read ? encode_sdo_read_request(node, r->object)
                                                        : encode_sdo_write_request(node, r->object, r->data);
    const auto back = decode_sdo_request(node, again);
    require(back && *back == *r, "SDO request encode/decode");
  } else {
    (void)to_string(r.status());
  }
  if (const auto r = decode_sdo_response(node, f)) {
    Frame again;
    switch (r->kind) {
      case SdoResponseKind::read_data: again = encode_sdo_read_response(node, r->object, r->data); break;
      case SdoResponseKind::write_done: again = encode_sdo_write_response(node, r->object); break;
      case SdoResponseKind::abort:
        again = encode_sdo_abort(node, r->object, r->abort_code);
        (void)sdo_abort_message(r->abort_code);
        break;
    }
    const auto back = decode_sdo_response(node, again);
    require(back && *back == *r, "SDO response encode/decode");
  }
  // The statusword of any two bytes, as a TPDO1 would carry it.
  (void)to_string(cia402::decode_power_state(load_le<std::uint16_t>(f.data, 0)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static int peer = -1;
  static CanSocket socket = [] {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) std::abort();
    peer = fds[1];
    return CanSocket::adopt(fds[0], "fuzz");
  }();
  // One record of at most a CAN FD frame's size. Not an empty one: on a socketpair it reads as
  // the peer's end of stream, which no CAN socket delivers.
  const std::size_t n = size < 72 ? size : 72;
  if (n == 0) return 0;
  if (::send(peer, data, n, MSG_DONTWAIT) != static_cast<ssize_t>(n)) std::abort();
  const Received rx = socket.receive(CanSocket::Clock::time_point{});
  if (rx.status == RxStatus::frame) decode_everything(rx.frame);
  if (rx.status == RxStatus::frame || rx.status == RxStatus::error_frame) {
    require(n == sizeof(can_frame), "only a can_frame-sized record is a frame");
  }
  require(rx.status != RxStatus::failed, "the socket stays usable");
  // Nothing may stay queued for the next input.
  require(socket.receive(CanSocket::Clock::time_point{}).status == RxStatus::timeout, "one record, one result");
  return 0;
}
