// Every CANopen / CiA 402 decoder of hal/can on arbitrary input, through the socket layer's frame
// acceptance: the input is one raw record (struct can_frame or any other size, with any flags:
// error frames, 29-bit, RTR, length above 8) written to a socketpair that a CanSocket adopted.
// What the socket accepts is decoded by every decoder, for the node the COB-ID names. Besides
// "no crash, no UB", a decoded value must encode back to the same frame (the default mapping's
// PDOs through pdo_map.hpp's pack/unpack), and every SDO frame of either side must survive
// encode → decode.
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

/// The decoded data bytes agree with `want`'s (a short frame's re-encoding holds more of them).
bool same_prefix(const SdoData& got, const SdoData& want) {
  if (got.size_indicated() != want.size_indicated() || got.size_bytes() < want.size_bytes()) return false;
  const std::uint32_t mask = want.size_bytes() >= 4 ? 0xFFFFFFFFu : (1u << (8 * want.size_bytes())) - 1u;
  return (got.raw() & mask) == want.raw();
}

// Every SDO decoder of both sides: what decodes must encode back to a frame that decodes to the
// same value. The client side takes short frames, which encode back to 8 bytes: the same value
// but for an unsized answer's extra data bytes, and a short segment frame is only checked by value.
void decode_sdo(NodeId node, const Frame& f) {
  if (const auto r = decode_sdo_request(node, f)) {
    const Frame again = r->kind == SdoRequestKind::read ? encode_sdo_read_request(node, r->object)
                                                        : encode_sdo_write_request(node, r->object, r->data);
    const auto back = decode_sdo_request(node, again);
    require(back && *back == *r, "SDO request encode/decode");
  } else {
    (void)to_string(r.status());
  }
  if (const auto r = decode_sdo_download_initiate_segmented(node, f)) {
    require(r->size_bytes.has_value() == ((f.data[0] & 0x01) != 0), "download initiate: s says the size");
    if (r->size_bytes) {
      const auto back = decode_sdo_download_initiate_segmented(
          node, encode_sdo_download_initiate_segmented(node, r->object, *r->size_bytes));
      require(back && *back == *r, "SDO download initiate encode/decode");
    }
    require(!decode_sdo_request(node, f), "a download initiate is not an expedited write");
  }
  if (const auto s = decode_sdo_download_segment(node, f)) {
    const auto back =
        decode_sdo_download_segment(node, encode_sdo_download_segment(node, s->toggle, s->data(), s->last));
    require(back && *back == *s, "SDO download segment encode/decode");
  }
  if (const auto t = decode_sdo_upload_segment_request(node, f)) {
    const auto back = decode_sdo_upload_segment_request(node, encode_sdo_upload_segment_request(node, t->toggle));
    require(back && *back == *t, "SDO upload segment request encode/decode");
  }
  if (const auto a = decode_sdo_client_abort(node, f)) {
    if (f.data[0] == 0x80)
      require(encode_sdo_client_abort(node, a->object, a->code) == f, "SDO client abort round trip");
    const auto back = decode_sdo_client_abort(node, encode_sdo_client_abort(node, a->object, a->code));
    require(back && *back == *a, "SDO client abort encode/decode");
  }

  if (const auto r = decode_sdo_response(node, f)) {
    require(f.dlc >= 4, "a response names its object");
    Frame again;
    switch (r->kind) {
      case SdoResponseKind::read_data:
        again = r->data.size_indicated() ? encode_sdo_read_response(node, r->object, r->data)
                                         : encode_sdo_read_response_unsized(node, r->object, r->data);
        break;
      case SdoResponseKind::read_segmented:
        // 0x40 (no size) has no encoder of its own: the server side always says the size.
        again = encode_sdo_upload_initiate_segmented(node, r->object, r->segmented_size_bytes.value_or(0));
        break;
      case SdoResponseKind::write_done: again = encode_sdo_write_response(node, r->object); break;
      case SdoResponseKind::abort:
        again = encode_sdo_abort(node, r->object, r->abort_code);
        (void)sdo_abort_message(r->abort_code);
        break;
    }
    const auto back = decode_sdo_response(node, again);
    require(back && back->kind == r->kind && back->object == r->object, "SDO response encode/decode: kind, object");
    require(back->abort_code == r->abort_code, "SDO response encode/decode: abort code");
    require(same_prefix(back->data, r->data), "SDO response encode/decode: data");
    if (r->kind == SdoResponseKind::read_segmented && r->segmented_size_bytes) {
      require(back->segmented_size_bytes == r->segmented_size_bytes, "SDO response encode/decode: size");
    }
    if (f.dlc == kMaxDataBytes && r->kind != SdoResponseKind::read_segmented) {
      require(*back == *r, "SDO response of 8 bytes encode/decode");
    }
  } else {
    (void)to_string(r.status());
  }
  if (const auto s = decode_sdo_upload_segment(node, f)) {
    require(f.dlc >= 1 + s->size_bytes, "an upload segment holds its bytes");
    const auto back = decode_sdo_upload_segment(node, encode_sdo_upload_segment(node, s->toggle, s->data(), s->last));
    require(back && *back == *s, "SDO upload segment encode/decode");
    require(!decode_sdo_response(node, f), "a segment is not an initiate answer");
  }
  if (const auto t = decode_sdo_download_segment_response(node, f)) {
    const auto back = decode_sdo_download_segment_response(node, encode_sdo_download_segment_response(node, t->toggle));
    require(back && *back == *t, "SDO download segment response encode/decode");
  }
}

void decode_everything(const Frame& f) {
  require(f.dlc <= kMaxDataBytes && f.cob_id <= kMaxCobId, "the socket delivers classic frames");
  for (std::size_t i = f.dlc; i < kMaxDataBytes; ++i) require(f.data[i] == 0, "bytes past dlc are zero");
  (void)to_candump(f);
  const NodeId node = *NodeId::from((f.cob_id & 0x7F) == 0 ? 1 : f.cob_id & 0x7F);

  if (const auto nmt = decode_nmt(f)) {
    const Frame again =
        nmt->node_id == 0 ? encode_nmt_all(nmt->command) : encode_nmt(nmt->command, *NodeId::from(nmt->node_id));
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

  decode_sdo(node, f);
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
