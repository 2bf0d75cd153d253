// The SDO client against a drive played on the other end of a socketpair: hand-made answers
// queued before the call, or a scripted server thread that answers each request (what real
// drives send: answers without size, short frames, padded aborts, segmented transfers, silence).
#include "hal/can/sdo_client.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using namespace std::chrono_literals;
using test::frame;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const NodeId kNode = *NodeId::from(1);
constexpr ObjectAddress kRatedTorque{0x6076, 0};
constexpr ObjectAddress kStatusword{0x6041, 0};
constexpr ObjectAddress kDeviceName{0x1008, 0};
constexpr std::string_view kName = "jointd sim drive 402";  // 20 bytes: segments of 7, 7, 6

/// The drive's end: a thread that answers each frame the client sends with what the script
/// returns for it (given the frame and its index), and keeps every frame it got. It stops after
/// `frames` frames or 2 s, whichever comes first, so no test waits unbounded.
class ScriptedServer {
 public:
  using Script = std::function<std::vector<Frame>(const Frame& request, std::size_t index)>;

  ScriptedServer(CanSocket& socket, std::size_t frames, Script script)
      : thread_([this, &socket, frames, script = std::move(script)] {
          const auto deadline = CanSocket::Clock::now() + 2s;
          while (received_.size() < frames) {
            const Received rx = socket.receive(deadline);
            if (rx.status == RxStatus::timeout || rx.status == RxStatus::failed) return;
            if (rx.status != RxStatus::frame) continue;
            received_.push_back(rx.frame);
            for (const Frame& f : script(rx.frame, received_.size() - 1)) {
              if (socket.send(f) != TxStatus::sent) return;
            }
          }
        }) {}
  ~ScriptedServer() { join(); }

  /// Waits for the thread to end; what the client sent.
  const std::vector<Frame>& received() {
    join();
    return received_;
  }

 private:
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  std::vector<Frame> received_;  // before thread_: the thread uses it
  std::thread thread_;
};

/// A server for the segmented upload of `data` from `object`, checking the client's toggles as
/// a drive does (a wrong one gets the abort 0x05030000).
ScriptedServer::Script segmented_upload_of(ObjectAddress object, std::string_view data) {
  struct State {
    std::size_t offset = 0;
    bool toggle = false;
  };
  auto state = std::make_shared<State>();
  return [=](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (decode_sdo_request(kNode, request)) {
      *state = {};
      return {encode_sdo_upload_initiate_segmented(kNode, object, static_cast<std::uint32_t>(data.size()))};
    }
    const auto segment_request = decode_sdo_upload_segment_request(kNode, request);
    if (!segment_request) return {};
    if (segment_request->toggle != state->toggle)
      return {encode_sdo_abort(kNode, object, SdoAbortCode::toggle_bit_not_alternated)};
    const std::size_t size = std::min(kSdoSegmentMaxBytes, data.size() - state->offset);
    std::array<std::uint8_t, kSdoSegmentMaxBytes> bytes{};
    std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(state->offset), size, bytes.begin());
    state->offset += size;
    const Frame f =
        encode_sdo_upload_segment(kNode, state->toggle, std::span(bytes.data(), size), state->offset == data.size());
    state->toggle = !state->toggle;
    return {f};
  };
}

class SdoClientOnAPair : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    socket_.emplace(CanSocket::adopt(fds[0], "client-end"));
    server_.emplace(CanSocket::adopt(fds[1], "server-end"));
  }
  SdoClient client(unsigned retries = 0) {
    return SdoClient(
        *socket_, 50ms, [this](const Frame& f) { others_.push_back(f); }, retries);
  }
  /// Queues frames for the client before it asks (the answers of the simplest tests).
  void queue(std::initializer_list<Frame> frames) {
    for (const Frame& f : frames) ASSERT_EQ(server_->send(f), TxStatus::sent);
  }
  ScriptedServer serve(std::size_t frames, ScriptedServer::Script script) {
    return ScriptedServer(*server_, frames, std::move(script));
  }
  /// The CanError message of `call`, or a failure when it does not throw one.
  template <typename Call>
  std::string error_of(Call call) {
    try {
      call();
    } catch (const CanError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no CanError";
    return {};
  }

  std::optional<CanSocket> socket_, server_;
  std::vector<Frame> others_;
};

Frame client_abort(ObjectAddress object, std::uint32_t code) {
  return encode_sdo_client_abort(kNode, object, static_cast<SdoAbortCode>(code));
}

// --- which answer is ours --------------------------------------------------------------------

TEST_F(SdoClientOnAPair, AResponseForAnotherObjectIsPassedOnAndTheClientWaitsForItsOwn) {
  const Frame wrong_index = encode_sdo_read_response(kNode, {0x6077, 0}, SdoData::of<std::uint32_t>(1));
  const Frame wrong_sub = encode_sdo_read_response(kNode, {0x6076, 1}, SdoData::of<std::uint32_t>(2));
  Frame short_one = encode_sdo_read_response(kNode, kRatedTorque, SdoData::of<std::uint32_t>(3));
  short_one.dlc = 5;  // announces 4 data bytes, holds 1
  queue({wrong_index, wrong_sub, short_one,
         encode_sdo_read_response(kNode, kRatedTorque, SdoData::of<std::uint32_t>(10000))});
  EXPECT_EQ(client().read_as<std::uint32_t>(kNode, kRatedTorque), 10000u);
  EXPECT_EQ(others_, (std::vector<Frame>{wrong_index, wrong_sub, short_one}));
}

// Some drives answer every abort with index 0 (or the last object they served): the node runs
// one transfer at a time, so its abort is this transfer's, at once, never "no answer".
TEST_F(SdoClientOnAPair, AnAbortNamingAnotherObjectAbortsThisTransferWithItsCode) {
  queue({frame(0x581, {0x80, 0x00, 0x00, 0x00, 0x02, 0x00, 0x01, 0x06})});  // read-only, index 0
  SdoClient sdo = client(2);
  try {
    sdo.write(kNode, {0x60C2, 2}, SdoData::of<std::int8_t>(-4));
    ADD_FAILURE() << "no abort";
  } catch (const SdoAbortError& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::write_of_read_only);
    EXPECT_THAT(e.what(),
                HasSubstr("node 1: object 0x60C2:02: SDO write of 252 aborted by the drive: attempt to write a "
                          "read only object (0x06010002) (the abort names object 0x0000:00)"));
  }
  // One request, no retry, no abort back.
  EXPECT_EQ(server_->receive(CanSocket::Clock::now() + 100ms).frame,
            encode_sdo_write_request(kNode, {0x60C2, 2}, SdoData::of<std::int8_t>(-4)));
  EXPECT_EQ(server_->receive(CanSocket::Clock::now() + 100ms).status, RxStatus::timeout);
  EXPECT_TRUE(others_.empty());
}

TEST_F(SdoClientOnAPair, AnAbortNamingAnotherObjectEndsASegmentedUploadToo) {
  ScriptedServer drive = serve(2, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (decode_sdo_request(kNode, request)) return {encode_sdo_upload_initiate_segmented(kNode, kDeviceName, 20)};
    return {frame(0x581, {0x80, 0x00, 0x00, 0x00, 0x00, 0x00, 0x06, 0x06})};  // hardware error, index 0
  });
  EXPECT_THAT(error_of([&] { client().read_string(kNode, kDeviceName); }),
              HasSubstr("SDO read aborted by the drive: access failed due to a hardware error (0x06060000) (the abort "
                        "names object 0x0000:00)"));
  EXPECT_EQ(drive.received().size(), 2u);
}

TEST_F(SdoClientOnAPair, OnlyWrongAnswersIsATimeoutNamingTheObject) {
  queue({encode_sdo_write_response(kNode, {0x6060, 0})});
  EXPECT_THAT(error_of([&] { client().read(kNode, kRatedTorque); }),
              HasSubstr("node 1: object 0x6076:00: no answer to the SDO read within 50 ms"));
  EXPECT_EQ(others_.size(), 1u);
}

// --- expedited answers as real drives send them --------------------------------------------

TEST_F(SdoClientOnAPair, AnAnswerWithoutSizeGivesTheTypesLowBytes) {
  // 0x42 with junk in the bytes a u16 does not use.
  const Frame unsized = frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0xAA, 0xBB});
  queue({unsized, unsized, unsized});
  SdoClient sdo = client();
  EXPECT_EQ(sdo.read_as<std::uint16_t>(kNode, kStatusword), 0x0237);
  EXPECT_EQ(sdo.read_as<std::int8_t>(kNode, kStatusword), 0x37);
  const SdoData d = sdo.read(kNode, kStatusword);
  EXPECT_FALSE(d.size_indicated());
  EXPECT_EQ(d.raw(), 0xBBAA0237u);
  EXPECT_TRUE(others_.empty());
}

TEST_F(SdoClientOnAPair, AnAnswerOfTheWrongIndicatedSizeIsStillAnError) {
  queue({encode_sdo_read_response(kNode, kStatusword, SdoData::of<std::uint32_t>(0x0237))});
  EXPECT_THAT(error_of([&] { client().read_as<std::uint16_t>(kNode, kStatusword); }),
              HasSubstr("node 1: object 0x6041:00: expected 2 data bytes, the drive sent 4"));
}

TEST_F(SdoClientOnAPair, ShortFramesThatHoldTheirDataAreAnswers) {
  queue({frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02}),  // a u16 in 6 bytes
         frame(0x581, {0x60, 0x60, 0x60, 0x00})});            // a write response in 4
  SdoClient sdo = client();
  EXPECT_EQ(sdo.read_as<std::uint16_t>(kNode, kStatusword), 0x0237);
  EXPECT_NO_THROW(sdo.write(kNode, {0x6060, 0}, SdoData::of<std::int8_t>(10)));
  EXPECT_TRUE(others_.empty());
}

TEST_F(SdoClientOnAPair, AbortsForTheObjectAreTakenWhateverTheirPadding) {
  // An abort with reserved bits set (0x85), then one without its code (4 bytes).
  queue({frame(0x581, {0x85, 0x76, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}), frame(0x581, {0x80, 0x76, 0x60, 0x00})});
  SdoClient sdo = client();
  EXPECT_THAT(error_of([&] { sdo.read(kNode, kRatedTorque); }),
              HasSubstr("node 1: object 0x6076:00: SDO read aborted by the drive: object does not exist in "
                        "the object dictionary (0x06020000)"));
  EXPECT_THAT(error_of([&] { sdo.read(kNode, kRatedTorque); }),
              HasSubstr("SDO read aborted by the drive: general error (0x08000000)"));
  EXPECT_TRUE(others_.empty());
}

TEST_F(SdoClientOnAPair, AWriteAbortNamesTheValue) {
  queue({encode_sdo_abort(kNode, {0x6060, 0}, SdoAbortCode::invalid_value)});
  EXPECT_THAT(error_of([&] {
                client().write(kNode, {0x6060, 0}, SdoData::of<std::int8_t>(10));
              }),
              HasSubstr("node 1: object 0x6060:00: SDO write of 10 aborted by the drive: invalid value for "
                        "parameter (download only) (0x06090030)"));
}

TEST_F(SdoClientOnAPair, AnAnswerOfTheWrongKindIsAnErrorShowingTheFrame) {
  ScriptedServer drive = serve(2, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (!decode_sdo_request(kNode, request)) return {};
    return {encode_sdo_write_response(kNode, kRatedTorque)};
  });
  EXPECT_THAT(error_of([&] { client().read(kNode, kRatedTorque); }),
              HasSubstr("node 1: object 0x6076:00: SDO read: the drive answered a read with a write "
                        "confirmation: 581#6076600000000000; sent the drive an SDO abort"));
  EXPECT_THAT(drive.received(),
              ElementsAre(encode_sdo_read_request(kNode, kRatedTorque), client_abort(kRatedTorque, 0x05040001)));
}

// --- silence: abort, retries ----------------------------------------------------------------

TEST_F(SdoClientOnAPair, ATimeoutSendsTheDriveAnAbortThenThrows) {
  ScriptedServer silent = serve(2, [](const Frame&, std::size_t) { return std::vector<Frame>{}; });
  EXPECT_THAT(error_of([&] { client().read(kNode, kRatedTorque); }),
              HasSubstr("node 1: object 0x6076:00: no answer to the SDO read within 50 ms; sent the drive an "
                        "SDO abort (0x05040000)"));
  EXPECT_THAT(silent.received(), ElementsAre(encode_sdo_read_request(kNode, kRatedTorque),
                                             frame(0x601, {0x80, 0x76, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05})));
}

TEST_F(SdoClientOnAPair, RetriesResendTheRequestAfterATimeout) {
  // Silent to the first two requests, answers the third.
  ScriptedServer drive = serve(5, [](const Frame& request, std::size_t index) -> std::vector<Frame> {
    if (index == 4 && decode_sdo_request(kNode, request))
      return {encode_sdo_read_response(kNode, kRatedTorque, SdoData::of<std::uint32_t>(5000))};
    return {};
  });
  EXPECT_EQ(client(2).read_as<std::uint32_t>(kNode, kRatedTorque), 5000u);
  const Frame request = encode_sdo_read_request(kNode, kRatedTorque);
  const Frame timed_out = client_abort(kRatedTorque, 0x05040000);
  EXPECT_THAT(drive.received(), ElementsAre(request, timed_out, request, timed_out, request));
}

TEST_F(SdoClientOnAPair, RetriesRunOutWithAnErrorCountingTheAttempts) {
  ScriptedServer silent = serve(4, [](const Frame&, std::size_t) { return std::vector<Frame>{}; });
  EXPECT_THAT(error_of([&] {
                client(1).write(kNode, {0x6060, 0}, SdoData::of<std::int8_t>(10));
              }),
              HasSubstr("node 1: object 0x6060:00: no answer to the SDO write of 10 within 50 ms, 2 attempts; "
                        "sent the drive an SDO abort (0x05040000)"));
  const Frame request = encode_sdo_write_request(kNode, {0x6060, 0}, SdoData::of<std::int8_t>(10));
  const Frame timed_out = client_abort({0x6060, 0}, 0x05040000);
  EXPECT_THAT(silent.received(), ElementsAre(request, timed_out, request, timed_out));
}

// --- segmented upload -----------------------------------------------------------------------

TEST_F(SdoClientOnAPair, ReadsADeviceNameBySegmentedUploadWithTheToggleAlternating) {
  ScriptedServer drive = serve(4, segmented_upload_of(kDeviceName, kName));
  EXPECT_EQ(client().read_string(kNode, kDeviceName), kName);
  EXPECT_THAT(drive.received(),
              ElementsAre(encode_sdo_read_request(kNode, kDeviceName), frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}),
                          frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}), frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0})));
  EXPECT_TRUE(others_.empty());
}

TEST_F(SdoClientOnAPair, AStringsNulTerminatorsAreDropped) {
  ScriptedServer drive = serve(3, segmented_upload_of(kDeviceName, std::string_view("drive\0\0\0", 8)));
  EXPECT_EQ(client().read_string(kNode, kDeviceName), "drive");
}

TEST_F(SdoClientOnAPair, ASegmentedAnswerOfAFewBytesIsAValueToo) {
  ScriptedServer drive = serve(2, segmented_upload_of(kStatusword, std::string_view("\x37\x02", 2)));
  EXPECT_EQ(client().read_as<std::uint16_t>(kNode, kStatusword), 0x0237);
}

TEST_F(SdoClientOnAPair, AToggleErrorAbortsWith05030000) {
  // The second segment repeats toggle 0.
  ScriptedServer drive = serve(4, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (decode_sdo_request(kNode, request)) return {encode_sdo_upload_initiate_segmented(kNode, kDeviceName, 20)};
    if (decode_sdo_upload_segment_request(kNode, request))
      return {encode_sdo_upload_segment(kNode, false, std::array<std::uint8_t, 7>{'a', 'b', 'c', 'd', 'e', 'f', 'g'},
                                        false)};
    return {};
  });
  EXPECT_THAT(error_of([&] { client().read_string(kNode, kDeviceName); }),
              HasSubstr("node 1: object 0x1008:00: SDO read: upload segment 2: toggle bit not alternated: "
                        "expected t = 1, the drive sent 581#0061626364656667; sent the drive an SDO abort: "
                        "toggle bit not alternated (0x05030000)"));
  EXPECT_EQ(drive.received().back(), client_abort(kDeviceName, 0x05030000));
  EXPECT_EQ(drive.received().size(), 4u);
}

TEST_F(SdoClientOnAPair, MoreThanTheMaximumIsRefusedNamingTheSize) {
  ScriptedServer drive = serve(2, segmented_upload_of(kDeviceName, kName));
  EXPECT_THAT(error_of([&] { client().read_bytes(kNode, kDeviceName, 16); }),
              HasSubstr("node 1: object 0x1008:00: SDO read: the drive announced a segmented upload of 20 bytes, "
                        "more than the 16 this read takes; sent the drive an SDO abort: out of memory (0x05040005)"));
  EXPECT_EQ(drive.received().back(), client_abort(kDeviceName, 0x05040005));
}

TEST_F(SdoClientOnAPair, AStringPrefixCutsALongStringAndEndsTheUploadWithAnAbort) {
  // 20 bytes announced, 16 wanted: the initiate, segments of 7 and 7, the third passes 16.
  ScriptedServer drive = serve(5, segmented_upload_of(kDeviceName, kName));
  const SdoClient::StringPrefix p = client().read_string_prefix(kNode, kDeviceName, 16);
  EXPECT_EQ(p.text, kName.substr(0, 16));
  EXPECT_TRUE(p.truncated);
  EXPECT_THAT(drive.received(),
              ElementsAre(encode_sdo_read_request(kNode, kDeviceName), frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}),
                          frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}), frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}),
                          client_abort(kDeviceName, 0x05040005)));
}

TEST_F(SdoClientOnAPair, AStringPrefixOfAShortStringIsTheWholeString) {
  ScriptedServer drive = serve(4, segmented_upload_of(kDeviceName, kName));
  const SdoClient::StringPrefix p = client().read_string_prefix(kNode, kDeviceName, 64);
  EXPECT_EQ(p.text, kName);
  EXPECT_FALSE(p.truncated);
  EXPECT_EQ(drive.received().size(), 4u);  // no abort
}

TEST_F(SdoClientOnAPair, ADriveAbortDuringTheSegmentsEndsTheRead) {
  ScriptedServer drive = serve(3, [](const Frame& request, std::size_t index) -> std::vector<Frame> {
    if (decode_sdo_request(kNode, request)) return {encode_sdo_upload_initiate_segmented(kNode, kDeviceName, 20)};
    if (index == 1)
      return {encode_sdo_upload_segment(kNode, false, std::array<std::uint8_t, 7>{'a', 'b', 'c', 'd', 'e', 'f', 'g'},
                                        false)};
    return {frame(0x581, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x06, 0x06})};  // hardware error
  });
  EXPECT_THAT(error_of([&] { client().read_string(kNode, kDeviceName); }),
              HasSubstr("SDO read aborted by the drive: access failed due to a hardware error (0x06060000)"));
  EXPECT_EQ(drive.received().size(), 3u);  // no abort back to an abort
}

TEST_F(SdoClientOnAPair, ASilentSegmentIsATimeoutNamingTheSegment) {
  ScriptedServer drive = serve(3, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (decode_sdo_request(kNode, request)) return {encode_sdo_upload_initiate_segmented(kNode, kDeviceName, 20)};
    return {};
  });
  EXPECT_THAT(error_of([&] { client().read_string(kNode, kDeviceName); }),
              HasSubstr("no answer to the SDO read (upload segment 1) within 50 ms; sent the drive an SDO abort "
                        "(0x05040000)"));
  EXPECT_EQ(drive.received().back(), client_abort(kDeviceName, 0x05040000));
}

// --- segmented download ---------------------------------------------------------------------

TEST_F(SdoClientOnAPair, WritesLongDataBySegmentedDownload) {
  constexpr ObjectAddress object{0x2100, 1};
  std::vector<std::uint8_t> written;
  std::optional<std::uint32_t> announced;
  bool last_seen = false;
  ScriptedServer drive = serve(4, [&](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (const auto init = decode_sdo_download_initiate_segmented(kNode, request)) {
      announced = init->size_bytes;
      return {encode_sdo_write_response(kNode, init->object)};
    }
    if (const auto s = decode_sdo_download_segment(kNode, request)) {
      written.insert(written.end(), s->data().begin(), s->data().end());
      last_seen = s->last;
      return {encode_sdo_download_segment_response(kNode, s->toggle)};
    }
    return {};
  });
  const std::vector<std::uint8_t> data{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17};
  client().write_bytes(kNode, object, data);
  const std::vector<Frame>& got = drive.received();
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], frame(0x601, {0x21, 0x00, 0x21, 0x01, 17, 0, 0, 0}));
  EXPECT_EQ(got[1], frame(0x601, {0x00, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(got[2], frame(0x601, {0x10, 8, 9, 10, 11, 12, 13, 14}));
  EXPECT_EQ(got[3], frame(0x601, {0x09, 15, 16, 17, 0, 0, 0, 0}));  // n = 4, c = 1
  EXPECT_EQ(announced, 17u);
  EXPECT_EQ(written, data);
  EXPECT_TRUE(last_seen);
}

TEST_F(SdoClientOnAPair, WriteBytesOfFourOrFewerIsExpedited) {
  ScriptedServer drive = serve(1, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    return {encode_sdo_write_response(kNode, decode_sdo_request(kNode, request)->object)};
  });
  client().write_bytes(kNode, {0x1017, 0}, std::array<std::uint8_t, 2>{0xFA, 0x00});
  EXPECT_THAT(drive.received(), ElementsAre(frame(0x601, {0x2B, 0x17, 0x10, 0x00, 0xFA, 0x00, 0x00, 0x00})));
}

TEST_F(SdoClientOnAPair, ADownloadToggleErrorAbortsWith05030000) {
  ScriptedServer drive = serve(3, [](const Frame& request, std::size_t) -> std::vector<Frame> {
    if (const auto init = decode_sdo_download_initiate_segmented(kNode, request))
      return {encode_sdo_write_response(kNode, init->object)};
    if (decode_sdo_download_segment(kNode, request)) return {encode_sdo_download_segment_response(kNode, true)};
    return {};
  });
  EXPECT_THAT(error_of([&] {
                client().write_bytes(kNode, {0x2100, 1}, std::vector<std::uint8_t>(10, 0x55));
              }),
              HasSubstr("node 1: object 0x2100:01: SDO write of 10 bytes: download segment 1: toggle bit not "
                        "alternated: expected t = 0, the drive sent 581#3000000000000000"));
  EXPECT_EQ(drive.received().back(), client_abort({0x2100, 1}, 0x05030000));
}

}  // namespace
}  // namespace jointd::can
