#include "hal/can/sdo_client.hpp"

#include <algorithm>
#include <cstdio>

#include "hal/can/can_error.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

/// One transfer: whom it asks about what, and how its messages name it ("read", "write of 10").
struct SdoClient::Transfer {
  NodeId node;
  ObjectAddress object;
  std::string what;
};

/// No answer within the timeout, at `stage` (empty: the initiate). Internal: with_retries turns
/// it into an abort to the drive and a retry or a CanError.
struct SdoClient::Silence {
  std::string stage;
};

/// What an upload brought: an expedited answer's data, or a segmented transfer's bytes.
struct SdoClient::Upload {
  bool expedited = false;
  SdoData data{};
  std::vector<std::uint8_t> bytes;
  bool truncated = false;  ///< Overflow::truncate cut it at the maximum
};

namespace {

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", static_cast<unsigned>(v));
  return buf;
}

std::string code_text(SdoAbortCode code) {
  return std::string(sdo_abort_message(code)) + " (" + hex32(static_cast<std::uint32_t>(code)) + ")";
}

std::string ms_text(std::chrono::nanoseconds d) {
  return std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) + " ms";
}

SdoData sized_data(std::span<const std::uint8_t> bytes) {
  std::uint32_t raw = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) raw |= static_cast<std::uint32_t>(bytes[i]) << (8 * i);
  return SdoData::of_raw(raw, static_cast<std::uint8_t>(bytes.size()));
}

/// A drive's abort, whatever object it names: one server runs one transfer at a time, so an
/// abort from it ends the one under way (some drives do not echo the index in their aborts).
/// Only a whole SDO frame (8 bytes, as CiA 301 sends every SDO) counts so: a short frame on the
/// response COB-ID is bad input, not the drive's word on a transfer it does not name.
std::optional<SdoResponse> abort_in(NodeId node, const Frame& frame) {
  const auto r = decode_sdo_response(node, frame);
  if (r && r->kind == SdoResponseKind::abort && frame.dlc == kMaxDataBytes) return *r;
  return std::nullopt;
}

/// A VISIBLE_STRING's bytes without the NUL terminators some drives send.
std::string without_nul_terminators(const std::vector<std::uint8_t>& bytes) {
  std::string s(bytes.begin(), bytes.end());
  s.erase(s.find_last_not_of('\0') + 1);
  return s;
}

std::vector<std::uint8_t> bytes_of(SdoData d) {
  std::vector<std::uint8_t> out(d.size_bytes());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint8_t>(d.raw() >> (8 * i));
  return out;
}

}  // namespace

std::string SdoClient::describe(NodeId node, ObjectAddress object) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "node %u: object 0x%04X:%02X", node.value(), object.index, object.sub_index);
  return buf;
}

// --- the transfers ---------------------------------------------------------------------------

SdoData SdoClient::read(NodeId node, ObjectAddress object) {
  const Upload u = upload(node, object, 4, "read", Overflow::fail);
  if (u.expedited) return u.data;
  if (u.bytes.empty())
    throw CanError(describe(node, object) + ": SDO read: the drive's segmented upload carried no data");
  return sized_data(u.bytes);
}

std::vector<std::uint8_t> SdoClient::read_bytes(NodeId node, ObjectAddress object, std::size_t max_bytes) {
  Upload u = upload(node, object, max_bytes, "read", Overflow::fail);
  return u.expedited ? bytes_of(u.data) : std::move(u.bytes);
}

std::string SdoClient::read_string(NodeId node, ObjectAddress object, std::size_t max_bytes) {
  return without_nul_terminators(read_bytes(node, object, max_bytes));
}

SdoClient::StringPrefix SdoClient::read_string_prefix(NodeId node, ObjectAddress object, std::size_t max_bytes) {
  const Upload u = upload(node, object, max_bytes, "read", Overflow::truncate);
  return {without_nul_terminators(u.expedited ? bytes_of(u.data) : u.bytes), u.truncated};
}

void SdoClient::write(NodeId node, ObjectAddress object, SdoData data) {
  const Transfer t{node, object, "write of " + std::to_string(data.raw())};
  with_retries(t, [&] {
    send(t, encode_sdo_write_request(node, object, data), "");
    const Answer a = await_initiate_answer(t);
    if (a.response.kind != SdoResponseKind::write_done)
      fail(t, SdoAbortCode::command_specifier_unknown,
           "the drive answered a write with read data: " + to_candump(a.frame));
  });
}

void SdoClient::write_bytes(NodeId node, ObjectAddress object, std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) throw CanError(describe(node, object) + ": SDO write of no bytes: nothing to send");
  if (bytes.size() <= 4) return write(node, object, sized_data(bytes));
  download_segmented(node, object, bytes);
}

SdoClient::Upload SdoClient::upload(NodeId node, ObjectAddress object, std::size_t max_bytes, const std::string& what,
                                    Overflow overflow) {
  const Transfer t{node, object, what};
  return with_retries(t, [&] {
    send(t, encode_sdo_read_request(node, object), "");
    const Answer a = await_initiate_answer(t);
    const SdoResponse& r = a.response;
    Upload u;
    if (r.kind == SdoResponseKind::read_data) {
      u.expedited = true;
      u.data = r.data;
      return u;
    }
    if (r.kind != SdoResponseKind::read_segmented)
      fail(t, SdoAbortCode::command_specifier_unknown,
           "the drive answered a read with a write confirmation: " + to_candump(a.frame));
    const std::optional<std::uint32_t> size = r.segmented_size_bytes;
    if (size && *size > max_bytes && overflow == Overflow::fail)
      fail(t, SdoAbortCode::out_of_memory,
           "the drive announced a segmented upload of " + std::to_string(*size) + " bytes, more than the " +
               std::to_string(max_bytes) + " this read takes");
    bool toggle = false;
    for (unsigned n = 1;; ++n, toggle = !toggle) {
      const std::string stage = "upload segment " + std::to_string(n);
      send(t, encode_sdo_upload_segment_request(node, toggle), stage);
      std::optional<SdoSegment> segment;
      const Frame f = await(
          t,
          [&](const Frame& frame) {
            if (const auto s = decode_sdo_upload_segment(node, frame)) {
              segment = *s;
              return true;
            }
            return abort_in(node, frame).has_value();
          },
          stage);
      if (!segment) throw_drive_abort(t, *abort_in(node, f));
      if (segment->toggle != toggle)
        fail(t, SdoAbortCode::toggle_bit_not_alternated,
             stage + ": toggle bit not alternated: expected t = " + std::to_string(int{toggle}) + ", the drive sent " +
                 to_candump(f));
      u.bytes.insert(u.bytes.end(), segment->data().begin(), segment->data().end());
      if (u.bytes.size() > max_bytes && overflow == Overflow::truncate) {
        // Enough: the rest is not wanted. CiA 301 ends a transfer the client will not finish
        // with an abort; the drive does not answer it.
        u.bytes.resize(max_bytes);
        u.truncated = true;
        (void)socket_.send(encode_sdo_client_abort(node, object, SdoAbortCode::out_of_memory));
        return u;
      }
      if (u.bytes.size() > max_bytes)
        fail(t, SdoAbortCode::out_of_memory,
             stage + ": the segmented upload passed the " + std::to_string(max_bytes) + " bytes this read takes");
      if (size && u.bytes.size() > *size)
        fail(t, SdoAbortCode::length_too_high,
             stage + ": the drive sent " + std::to_string(u.bytes.size()) + " bytes of the " + std::to_string(*size) +
                 " it announced");
      if (!segment->last) {
        // Segments of no data (n = 7) must not keep a read going forever.
        if (n > max_bytes)
          fail(t, SdoAbortCode::out_of_memory,
               stage + ": the segmented upload does not end (" + std::to_string(u.bytes.size()) + " bytes so far)");
        continue;
      }
      if (size && u.bytes.size() < *size)
        fail(t, SdoAbortCode::length_too_low,
             stage + " was the last with " + std::to_string(u.bytes.size()) + " bytes of the " + std::to_string(*size) +
                 " the drive announced");
      return u;
    }
  });
}

void SdoClient::download_segmented(NodeId node, ObjectAddress object, std::span<const std::uint8_t> bytes) {
  const Transfer t{node, object, "write of " + std::to_string(bytes.size()) + " bytes"};
  with_retries(t, [&] {
    send(t, encode_sdo_download_initiate_segmented(node, object, static_cast<std::uint32_t>(bytes.size())), "");
    if (const Answer a = await_initiate_answer(t); a.response.kind != SdoResponseKind::write_done)
      fail(t, SdoAbortCode::command_specifier_unknown,
           "the drive answered a write with read data: " + to_candump(a.frame));
    bool toggle = false;
    for (std::size_t offset = 0, n = 1; offset < bytes.size(); offset += kSdoSegmentMaxBytes, ++n, toggle = !toggle) {
      const std::size_t size = std::min(kSdoSegmentMaxBytes, bytes.size() - offset);
      const bool last = offset + size == bytes.size();
      const std::string stage = "download segment " + std::to_string(n);
      send(t, encode_sdo_download_segment(node, toggle, bytes.subspan(offset, size), last), stage);
      std::optional<SdoToggle> answer;
      const Frame f = await(
          t,
          [&](const Frame& frame) {
            if (const auto a = decode_sdo_download_segment_response(node, frame)) {
              answer = *a;
              return true;
            }
            return abort_in(node, frame).has_value();
          },
          stage);
      if (!answer) throw_drive_abort(t, *abort_in(node, f));
      if (answer->toggle != toggle)
        fail(t, SdoAbortCode::toggle_bit_not_alternated,
             stage + ": toggle bit not alternated: expected t = " + std::to_string(int{toggle}) + ", the drive sent " +
                 to_candump(f));
    }
  });
}

// --- the protocol's steps --------------------------------------------------------------------

template <typename Attempt>
auto SdoClient::with_retries(const Transfer& t, Attempt attempt) -> decltype(attempt()) {
  for (unsigned n = 0;; ++n) {
    try {
      return attempt();
    } catch (const Silence& s) {
      // CiA 301: a client that gives up on a transfer tells the server, whose state machine may
      // wait in the middle of a segmented transfer; the retry then starts from a clean state.
      (void)socket_.send(encode_sdo_client_abort(t.node, t.object, SdoAbortCode::protocol_timed_out));
      if (n < retries_) continue;
      throw CanError(describe(t.node, t.object) + ": no answer to the SDO " + t.what +
                     (s.stage.empty() ? "" : " (" + s.stage + ")") + " within " + ms_text(timeout_) +
                     (n == 0 ? "" : ", " + std::to_string(n + 1) + " attempts") + "; sent the drive an SDO abort (" +
                     hex32(static_cast<std::uint32_t>(SdoAbortCode::protocol_timed_out)) + ")");
    }
  }
}

void SdoClient::send(const Transfer& t, const Frame& frame, const std::string& stage) {
  if (socket_.send(frame) != TxStatus::sent)
    throw CanError(describe(t.node, t.object) + ": cannot send the SDO " + t.what +
                   (stage.empty() ? "" : " (" + stage + ")") + " on " + socket_.name() +
                   " (transmit queue full or interface down)");
}

Frame SdoClient::await(const Transfer& t, const std::function<bool(const Frame&)>& take, const std::string& stage) {
  const auto deadline = CanSocket::Clock::now() + timeout_;
  const std::uint16_t response_id = sdo_response_cob_id(t.node);
  while (true) {
    const Received rx = socket_.receive(deadline);
    if (rx.status == RxStatus::timeout) throw Silence{stage};
    if (rx.status == RxStatus::failed)
      throw CanError(describe(t.node, t.object) + ": the CAN socket failed during the SDO " + t.what);
    if (rx.status != RxStatus::frame) continue;
    // A response for another object (a stale or unsolicited one) is not ours: the master counts
    // it (as it counts one that does not decode), and the wait goes on.
    if (rx.frame.cob_id == response_id && take(rx.frame)) return rx.frame;
    on_other_(rx.frame);
  }
}

SdoClient::Answer SdoClient::await_initiate_answer(const Transfer& t) {
  std::optional<SdoResponse> r;
  const Frame f = await(
      t,
      [&](const Frame& frame) {
        const auto d = decode_sdo_response(t.node, frame);
        // A response for another object (a stale or unsolicited one) is not ours; an abort is.
        if (!d || (d->object != t.object && !abort_in(t.node, frame))) return false;
        r = *d;
        return true;
      },
      "");
  if (r->kind == SdoResponseKind::abort) throw_drive_abort(t, *r);
  return {*r, f};
}

void SdoClient::fail(const Transfer& t, SdoAbortCode code, const std::string& message) {
  (void)socket_.send(encode_sdo_client_abort(t.node, t.object, code));
  throw CanError(describe(t.node, t.object) + ": SDO " + t.what + ": " + message +
                 "; sent the drive an SDO abort: " + code_text(code));
}

void SdoClient::throw_drive_abort(const Transfer& t, const SdoResponse& abort) {
  char named[64] = "";
  if (abort.object != t.object)
    std::snprintf(named, sizeof named, " (the abort names object 0x%04X:%02X)", abort.object.index,
                  abort.object.sub_index);
  throw SdoAbortError(
      describe(t.node, t.object) + ": SDO " + t.what + " aborted by the drive: " + code_text(abort.abort_code) + named,
      abort.abort_code);
}

}  // namespace jointd::can
