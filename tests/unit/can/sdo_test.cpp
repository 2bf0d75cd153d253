#include "hal/can/sdo.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "frame_testing.hpp"
#include "hal/can/cia402_objects.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode1 = *NodeId::from(1);

// --- encoding: hand-written expected bytes -------------------------------------------------

TEST(SdoClient, WriteRequestCommandByteFollowsTheDataSize) {
  // 0x6060 sub 0 = 10 (CST) as i8: 1 byte → 0x2F.
  EXPECT_EQ(
      encode_sdo_write_request(kNode1, cia402::kModesOfOperation, SdoData::of(cia402::kModeCyclicSynchronousTorque)),
      frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}));
  // 2 bytes → 0x2B: the controlword 0x000F.
  EXPECT_EQ(encode_sdo_write_request(kNode1, cia402::kControlword, SdoData::of<std::uint16_t>(0x000F)),
            frame(0x601, {0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0x00, 0x00}));
  // 3 bytes → 0x27.
  EXPECT_EQ(encode_sdo_write_request(kNode1, {0x2000, 0x01}, SdoData::of_raw(0x123456, 3)),
            frame(0x601, {0x27, 0x00, 0x20, 0x01, 0x56, 0x34, 0x12, 0x00}));
  // 4 bytes → 0x23: communication cycle period 0x1006 = 1000 µs.
  EXPECT_EQ(encode_sdo_write_request(kNode1, {0x1006, 0x00}, SdoData::of<std::uint32_t>(1000)),
            frame(0x601, {0x23, 0x06, 0x10, 0x00, 0xE8, 0x03, 0x00, 0x00}));
}

TEST(SdoClient, NegativeValuesAreTwosComplementInTheirOwnSize) {
  EXPECT_EQ(encode_sdo_write_request(kNode1, cia402::kTargetTorque, SdoData::of<std::int16_t>(-2)),
            frame(0x601, {0x2B, 0x71, 0x60, 0x00, 0xFE, 0xFF, 0x00, 0x00}));
}

TEST(SdoClient, ReadRequestIs0x40WithZeroData) {
  EXPECT_EQ(encode_sdo_read_request(kNode1, cia402::kMotorRatedTorque),
            frame(0x601, {0x40, 0x76, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(encode_sdo_read_request(*NodeId::from(0x7F), {0x1018, 0x02}),
            frame(0x67F, {0x40, 0x18, 0x10, 0x02, 0x00, 0x00, 0x00, 0x00}));
}

TEST(SdoServer, ReadResponseCommandByteFollowsTheDataSize) {
  EXPECT_EQ(encode_sdo_read_response(kNode1, cia402::kMotorRatedTorque, SdoData::of<std::uint32_t>(5000)),
            frame(0x581, {0x43, 0x76, 0x60, 0x00, 0x88, 0x13, 0x00, 0x00}));
  EXPECT_EQ(encode_sdo_read_response(kNode1, {0x2000, 0x01}, SdoData::of_raw(0xABCDEF, 3)),
            frame(0x581, {0x47, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0x00}));
  EXPECT_EQ(encode_sdo_read_response(kNode1, cia402::kStatusword, SdoData::of<std::uint16_t>(0x0237)),
            frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00}));
  EXPECT_EQ(encode_sdo_read_response(kNode1, cia402::kModesOfOperationDisplay, SdoData::of<std::int8_t>(10)),
            frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}));
}

TEST(SdoServer, WriteResponseIs0x60) {
  EXPECT_EQ(encode_sdo_write_response(kNode1, cia402::kModesOfOperation),
            frame(0x581, {0x60, 0x60, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(SdoServer, AbortIs0x80WithTheCodeLittleEndian) {
  EXPECT_EQ(encode_sdo_abort(kNode1, cia402::kModesOfOperation, SdoAbortCode::invalid_value),
            frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}));
  EXPECT_EQ(encode_sdo_abort(kNode1, {0x2000, 0x05}, SdoAbortCode::object_does_not_exist),
            frame(0x581, {0x80, 0x00, 0x20, 0x05, 0x00, 0x00, 0x02, 0x06}));
}

// --- decoding -------------------------------------------------------------------------------

TEST(SdoClient, DecodesReadDataOfEachSize) {
  const Decoded<SdoResponse> u32 =
      decode_sdo_response(kNode1, frame(0x581, {0x43, 0x76, 0x60, 0x00, 0x88, 0x13, 0x00, 0x00}));
  ASSERT_TRUE(u32);
  EXPECT_EQ(u32->kind, SdoResponseKind::read_data);
  EXPECT_EQ(u32->object, cia402::kMotorRatedTorque);
  EXPECT_EQ(u32->data.as<std::uint32_t>(), 5000u);
  EXPECT_EQ(u32->data.as<std::uint16_t>(), std::nullopt);  // the size tells the type

  const Decoded<SdoResponse> u24 =
      decode_sdo_response(kNode1, frame(0x581, {0x47, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0x99}));
  ASSERT_TRUE(u24);
  EXPECT_EQ(u24->data.size_bytes(), 3);
  EXPECT_EQ(u24->data.raw(), 0xABCDEFu);  // the unused byte is not part of the value

  const Decoded<SdoResponse> i16 =
      decode_sdo_response(kNode1, frame(0x581, {0x4B, 0x71, 0x60, 0x00, 0xF6, 0xFF, 0x00, 0x00}));
  ASSERT_TRUE(i16);
  EXPECT_EQ(i16->data.as<std::int16_t>(), -10);

  const Decoded<SdoResponse> i8 =
      decode_sdo_response(kNode1, frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0xFF, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(i8);
  EXPECT_EQ(i8->data.as<std::int8_t>(), -1);
  EXPECT_EQ(i8->data.as<std::uint8_t>(), 0xFF);
}

TEST(SdoClient, DecodesWriteDoneAndAbort) {
  const Decoded<SdoResponse> done =
      decode_sdo_response(kNode1, frame(0x581, {0x60, 0x60, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(done);
  EXPECT_EQ(done->kind, SdoResponseKind::write_done);
  EXPECT_EQ(done->object, cia402::kModesOfOperation);

  const Decoded<SdoResponse> abort =
      decode_sdo_response(kNode1, frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x22, 0x00, 0x00, 0x08}));
  ASSERT_TRUE(abort);
  EXPECT_EQ(abort->kind, SdoResponseKind::abort);
  EXPECT_EQ(abort->abort_code, SdoAbortCode::cannot_store_device_state);
}

TEST(SdoClient, KeepsVendorAbortCodes) {
  const Decoded<SdoResponse> abort =
      decode_sdo_response(kNode1, frame(0x581, {0x80, 0x00, 0x20, 0x00, 0x78, 0x56, 0x34, 0x12}));
  ASSERT_TRUE(abort);
  EXPECT_EQ(static_cast<std::uint32_t>(abort->abort_code), 0x12345678u);
}

TEST(SdoClient, RejectsMalformedResponses) {
  // Another node's response, and the request direction.
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x582, {0x60, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  // Too short to name the object.
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x60, 0x60, 0x60})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x80, 0x60, 0x60})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {})).status(), DecodeStatus::wrong_dlc);
  // Too short for the data the command announces: 0x43 says 4 bytes, 0x4B 2, 0x42 at least 1.
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x43, 0x41, 0x60, 0x00, 1, 2, 3})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x4B, 0x41, 0x60, 0x00, 1})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x42, 0x41, 0x60, 0x00})).status(), DecodeStatus::wrong_dlc);
  // Segments (scs 0 and 1, their own decoders), block transfers (scs 5, 6), scs 7.
  for (const std::uint8_t cs :
       std::initializer_list<std::uint8_t>{0x00, 0x1F, 0x23, 0x20, 0xA0, 0xC0, 0xC6, 0xE0, 0xFF}) {
    EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {cs, 0, 0, 0, 0, 0, 0, 0})).status(),
              DecodeStatus::unknown_command)
        << "command specifier " << int{cs};
  }
}

// --- what real drives send: tolerated --------------------------------------------------------

TEST(SdoClient, DecodesAnExpeditedAnswerWithoutSizeAs4BytesOfUnknownSize) {
  // 0x42: e = 1, s = 0. A u16 statusword 0x0237 with junk in the high bytes.
  const Decoded<SdoResponse> r =
      decode_sdo_response(kNode1, frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0xAA, 0xBB}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoResponseKind::read_data);
  EXPECT_EQ(r->object, cia402::kStatusword);
  EXPECT_FALSE(r->data.size_indicated());
  EXPECT_EQ(r->data.size_bytes(), 4);
  EXPECT_EQ(r->data.raw(), 0xBBAA0237u);
  // The reader's type says how many bytes count.
  EXPECT_EQ(r->data.as<std::uint16_t>(), 0x0237);
  EXPECT_EQ(r->data.as<std::int8_t>(), 0x37);
  EXPECT_EQ(r->data.as<std::uint32_t>(), 0xBBAA0237u);
}

TEST(SdoClient, IgnoresTheUnusedBitsOfTheCommandByte) {
  // Bit 4 is reserved in every initiate answer; n (bits 3..2) means nothing without s.
  const Decoded<SdoResponse> unsized =
      decode_sdo_response(kNode1, frame(0x581, {0x5E, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  ASSERT_TRUE(unsized);
  EXPECT_EQ(unsized->data, SdoData::unsized(0x0237, 4));
  const Decoded<SdoResponse> sized =
      decode_sdo_response(kNode1, frame(0x581, {0x5B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  ASSERT_TRUE(sized);
  EXPECT_EQ(sized->data, SdoData::of<std::uint16_t>(0x0237));
  // Bits 4..0 of a write response or an abort are reserved.
  const Decoded<SdoResponse> done =
      decode_sdo_response(kNode1, frame(0x581, {0x7F, 0x60, 0x60, 0x00, 0xFF, 0xFF, 0xFF, 0xFF}));
  ASSERT_TRUE(done);
  EXPECT_EQ(done->kind, SdoResponseKind::write_done);
  EXPECT_EQ(done->object, cia402::kModesOfOperation);
  const Decoded<SdoResponse> abort =
      decode_sdo_response(kNode1, frame(0x581, {0x9F, 0x60, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}));
  ASSERT_TRUE(abort);
  EXPECT_EQ(abort->kind, SdoResponseKind::abort);
  EXPECT_EQ(abort->abort_code, SdoAbortCode::invalid_value);
}

TEST(SdoClient, TakesShortFramesThatHoldWhatTheyAnnounce) {
  // A u16 answer of 6 bytes, an u8 one of 5, a write response of 4.
  const Decoded<SdoResponse> u16 = decode_sdo_response(kNode1, frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02}));
  ASSERT_TRUE(u16);
  EXPECT_EQ(u16->data.as<std::uint16_t>(), 0x0237);
  const Decoded<SdoResponse> u8 = decode_sdo_response(kNode1, frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A}));
  ASSERT_TRUE(u8);
  EXPECT_EQ(u8->data.as<std::int8_t>(), 10);
  const Decoded<SdoResponse> done = decode_sdo_response(kNode1, frame(0x581, {0x60, 0x60, 0x60, 0x00}));
  ASSERT_TRUE(done);
  EXPECT_EQ(done->kind, SdoResponseKind::write_done);
  // 0x42 in 6 bytes: 2 data bytes of unknown size; a u16 reads, a u32 does not.
  const Decoded<SdoResponse> unsized = decode_sdo_response(kNode1, frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02}));
  ASSERT_TRUE(unsized);
  EXPECT_EQ(unsized->data, SdoData::unsized(0x0237, 2));
  EXPECT_EQ(unsized->data.as<std::uint16_t>(), 0x0237);
  EXPECT_EQ(unsized->data.as<std::uint32_t>(), std::nullopt);
}

TEST(SdoClient, AnAbortWithoutItsCodeIsAGeneralError) {
  for (const std::uint8_t dlc : std::initializer_list<std::uint8_t>{4, 5, 7}) {
    Frame f = frame(0x581, {0x80, 0x76, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06});
    f.dlc = dlc;
    for (std::size_t i = dlc; i < kMaxDataBytes; ++i) f.data[i] = 0;
    const Decoded<SdoResponse> r = decode_sdo_response(kNode1, f);
    ASSERT_TRUE(r) << "dlc " << int{dlc};
    EXPECT_EQ(r->kind, SdoResponseKind::abort);
    EXPECT_EQ(r->object, cia402::kMotorRatedTorque);
    EXPECT_EQ(r->abort_code, SdoAbortCode::general_error) << "dlc " << int{dlc};
  }
}

TEST(SdoClient, NeverReadsPastTheDlc) {
  // Bytes past the DLC are zero in every frame the socket delivers; a frame built otherwise must
  // still decode from its DLC alone.
  Frame f = frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0xAA, 0xBB});
  f.dlc = 6;
  const Decoded<SdoResponse> r = decode_sdo_response(kNode1, f);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data, SdoData::unsized(0x0237, 2));
  Frame abort = frame(0x581, {0x80, 0x76, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06});
  abort.dlc = 7;
  EXPECT_EQ(decode_sdo_response(kNode1, abort)->abort_code, SdoAbortCode::general_error);
  Frame size = encode_sdo_upload_initiate_segmented(kNode1, {0x1008, 0}, 20);
  size.dlc = 7;
  EXPECT_EQ(decode_sdo_response(kNode1, size)->segmented_size_bytes, std::nullopt);
  Frame segment = encode_sdo_upload_segment(kNode1, false, std::array<std::uint8_t, 7>{1, 2, 3, 4, 5, 6, 7}, false);
  segment.dlc = 7;  // announces 7 bytes, holds 6
  EXPECT_EQ(decode_sdo_upload_segment(kNode1, segment).status(), DecodeStatus::wrong_dlc);
}

// --- segmented upload -------------------------------------------------------------------------

TEST(SdoServer, SegmentedUploadFramesGolden) {
  // 0x1008 device name of 20 bytes: "0x41, size 20", then segments of 7, 7 and 6 bytes.
  EXPECT_EQ(encode_sdo_upload_initiate_segmented(kNode1, {0x1008, 0x00}, 20),
            frame(0x581, {0x41, 0x08, 0x10, 0x00, 0x14, 0x00, 0x00, 0x00}));
  const std::array<std::uint8_t, 7> seven{'j', 'o', 'i', 'n', 't', 'd', '-'};
  EXPECT_EQ(encode_sdo_upload_segment(kNode1, false, seven, false),
            frame(0x581, {0x00, 'j', 'o', 'i', 'n', 't', 'd', '-'}));
  EXPECT_EQ(encode_sdo_upload_segment(kNode1, true, seven, false),
            frame(0x581, {0x10, 'j', 'o', 'i', 'n', 't', 'd', '-'}));
  // Last (c = 1) with 6 bytes: n = 1 → 0x03 | t.
  const std::array<std::uint8_t, 6> six{'d', 'r', 'i', 'v', 'e', '!'};
  EXPECT_EQ(encode_sdo_upload_segment(kNode1, false, six, true),
            frame(0x581, {0x03, 'd', 'r', 'i', 'v', 'e', '!', 0x00}));
  // One byte, toggle 1, last: n = 6 → 0x1D.
  EXPECT_EQ(encode_sdo_upload_segment(kNode1, true, std::array<std::uint8_t, 1>{'x'}, true),
            frame(0x581, {0x1D, 'x', 0, 0, 0, 0, 0, 0}));
}

TEST(SdoClient, UploadSegmentRequestGolden) {
  EXPECT_EQ(encode_sdo_upload_segment_request(kNode1, false), frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_upload_segment_request(*NodeId::from(0x7F), true), frame(0x67F, {0x70, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(SdoClient, DecodesTheSegmentedUploadInitiate) {
  const Decoded<SdoResponse> sized =
      decode_sdo_response(kNode1, frame(0x581, {0x41, 0x08, 0x10, 0x00, 0x14, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(sized);
  EXPECT_EQ(sized->kind, SdoResponseKind::read_segmented);
  EXPECT_EQ(sized->object, (ObjectAddress{0x1008, 0}));
  EXPECT_EQ(sized->segmented_size_bytes, 20u);
  // s = 0: the size is not indicated (what the bytes hold does not matter).
  const Decoded<SdoResponse> unsized =
      decode_sdo_response(kNode1, frame(0x581, {0x40, 0x08, 0x10, 0x00, 0x14, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(unsized);
  EXPECT_EQ(unsized->kind, SdoResponseKind::read_segmented);
  EXPECT_EQ(unsized->segmented_size_bytes, std::nullopt);
}

TEST(SdoClient, DecodesUploadSegments) {
  const Decoded<SdoSegment> first =
      decode_sdo_upload_segment(kNode1, frame(0x581, {0x00, 'j', 'o', 'i', 'n', 't', 'd', '-'}));
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->toggle);
  EXPECT_FALSE(first->last);
  EXPECT_EQ(first->size_bytes, 7);
  EXPECT_EQ(std::string(first->data().begin(), first->data().end()), "jointd-");
  const Decoded<SdoSegment> last =
      decode_sdo_upload_segment(kNode1, frame(0x581, {0x1B, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}));
  ASSERT_TRUE(last);  // n = 5: two bytes count, the rest is padding
  EXPECT_TRUE(last->toggle);
  EXPECT_TRUE(last->last);
  EXPECT_EQ(std::string(last->data().begin(), last->data().end()), "ab");
  EXPECT_EQ(last->bytes[2], 0);  // padding is not kept
  // A short last segment that holds its bytes.
  const Decoded<SdoSegment> short_last = decode_sdo_upload_segment(kNode1, frame(0x581, {0x0B, 'a', 'b'}));
  ASSERT_TRUE(short_last);
  EXPECT_EQ(short_last->size_bytes, 2);
  // Not a segment: scs 2 (an initiate answer), 4 (an abort), another node, an empty frame.
  EXPECT_EQ(decode_sdo_upload_segment(kNode1, frame(0x581, {0x43, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
  EXPECT_EQ(decode_sdo_upload_segment(kNode1, frame(0x581, {0x80, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
  EXPECT_EQ(decode_sdo_upload_segment(kNode1, frame(0x582, {0x00, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_upload_segment(kNode1, frame(0x581, {})).status(), DecodeStatus::wrong_dlc);
}

TEST(SdoServer, DecodesUploadSegmentRequests) {
  const Decoded<SdoToggle> t0 = decode_sdo_upload_segment_request(kNode1, frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(t0);
  EXPECT_FALSE(t0->toggle);
  const Decoded<SdoToggle> t1 = decode_sdo_upload_segment_request(kNode1, frame(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(t1);
  EXPECT_TRUE(t1->toggle);
  EXPECT_EQ(decode_sdo_upload_segment_request(kNode1, frame(0x601, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
  EXPECT_EQ(decode_sdo_upload_segment_request(kNode1, frame(0x601, {0x60, 0, 0, 0})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_upload_segment_request(kNode1, frame(0x581, {0x60, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
}

TEST(SdoServer, AnswersAnExpeditedReadWithoutSize) {
  EXPECT_EQ(encode_sdo_read_response_unsized(kNode1, cia402::kStatusword, SdoData::of<std::uint16_t>(0x0237)),
            frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00}));
  const Decoded<SdoResponse> back = decode_sdo_response(
      kNode1, encode_sdo_read_response_unsized(kNode1, {0x1018, 1}, SdoData::of<std::uint32_t>(0x12345678)));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->data, SdoData::unsized(0x12345678, 4));
}

// --- segmented download -----------------------------------------------------------------------

TEST(SdoClient, SegmentedDownloadFramesGolden) {
  EXPECT_EQ(encode_sdo_download_initiate_segmented(kNode1, {0x2100, 0x03}, 0x0102),
            frame(0x601, {0x21, 0x00, 0x21, 0x03, 0x02, 0x01, 0x00, 0x00}));
  const std::array<std::uint8_t, 7> seven{1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(encode_sdo_download_segment(kNode1, false, seven, false), frame(0x601, {0x00, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(encode_sdo_download_segment(kNode1, true, std::array<std::uint8_t, 3>{8, 9, 10}, true),
            frame(0x601, {0x19, 8, 9, 10, 0, 0, 0, 0}));  // t | n = 4 | c
}

TEST(SdoServer, SegmentedDownloadAnswersGolden) {
  EXPECT_EQ(encode_sdo_download_segment_response(kNode1, false), frame(0x581, {0x20, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(encode_sdo_download_segment_response(kNode1, true), frame(0x581, {0x30, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(SdoServer, DecodesTheSegmentedDownload) {
  const Decoded<SdoDownloadInitiate> sized =
      decode_sdo_download_initiate_segmented(kNode1, frame(0x601, {0x21, 0x00, 0x21, 0x03, 0x02, 0x01, 0x00, 0x00}));
  ASSERT_TRUE(sized);
  EXPECT_EQ(sized->object, (ObjectAddress{0x2100, 3}));
  EXPECT_EQ(sized->size_bytes, 0x0102u);
  const Decoded<SdoDownloadInitiate> unsized =
      decode_sdo_download_initiate_segmented(kNode1, frame(0x601, {0x20, 0x00, 0x21, 0x03, 0x02, 0x01, 0x00, 0x00}));
  ASSERT_TRUE(unsized);
  EXPECT_EQ(unsized->size_bytes, std::nullopt);
  // An expedited write is decode_sdo_request's.
  EXPECT_EQ(decode_sdo_download_initiate_segmented(kNode1, frame(0x601, {0x2B, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);

  const Decoded<SdoSegment> segment = decode_sdo_download_segment(kNode1, frame(0x601, {0x19, 8, 9, 10, 0, 0, 0, 0}));
  ASSERT_TRUE(segment);
  EXPECT_EQ(*segment, SdoSegment::of(std::array<std::uint8_t, 3>{8, 9, 10}, true, true));
  EXPECT_EQ(decode_sdo_download_segment(kNode1, frame(0x601, {0x00, 1, 2, 3, 4, 5, 6})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_download_segment(kNode1, frame(0x601, {0x60, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
}

TEST(SdoClient, DecodesDownloadSegmentResponses) {
  const Decoded<SdoToggle> t1 = decode_sdo_download_segment_response(kNode1, frame(0x581, {0x30, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(t1);
  EXPECT_TRUE(t1->toggle);
  const Decoded<SdoToggle> t0 = decode_sdo_download_segment_response(kNode1, frame(0x581, {0x2F}));
  ASSERT_TRUE(t0);  // reserved bits, a short frame
  EXPECT_FALSE(t0->toggle);
  EXPECT_EQ(decode_sdo_download_segment_response(kNode1, frame(0x581, {0x60, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
  EXPECT_EQ(decode_sdo_download_segment_response(kNode1, frame(0x581, {})).status(), DecodeStatus::wrong_dlc);
}

// --- client abort ------------------------------------------------------------------------------

TEST(SdoClient, ClientAbortIs0x80OnTheRequestCobId) {
  EXPECT_EQ(encode_sdo_client_abort(kNode1, cia402::kMotorRatedTorque, SdoAbortCode::protocol_timed_out),
            frame(0x601, {0x80, 0x76, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_EQ(encode_sdo_client_abort(kNode1, {0x1008, 0}, SdoAbortCode::toggle_bit_not_alternated),
            frame(0x601, {0x80, 0x08, 0x10, 0x00, 0x00, 0x00, 0x03, 0x05}));
}

TEST(SdoServer, DecodesAClientAbort) {
  const Decoded<SdoAbort> a =
      decode_sdo_client_abort(kNode1, frame(0x601, {0x80, 0x76, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
  ASSERT_TRUE(a);
  EXPECT_EQ(*a, (SdoAbort{cia402::kMotorRatedTorque, SdoAbortCode::protocol_timed_out}));
  EXPECT_EQ(decode_sdo_client_abort(kNode1, frame(0x601, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::unknown_command);
  EXPECT_EQ(decode_sdo_client_abort(kNode1, frame(0x581, {0x80, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
}

TEST(SdoServer, DecodesReadAndWriteRequests) {
  const Decoded<SdoRequest> read =
      decode_sdo_request(kNode1, frame(0x601, {0x40, 0x76, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(read);
  EXPECT_EQ(read->kind, SdoRequestKind::read);
  EXPECT_EQ(read->object, cia402::kMotorRatedTorque);

  const Decoded<SdoRequest> write =
      decode_sdo_request(kNode1, frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}));
  ASSERT_TRUE(write);
  EXPECT_EQ(write->kind, SdoRequestKind::write);
  EXPECT_EQ(write->object, cia402::kModesOfOperation);
  EXPECT_EQ(write->data.as<std::int8_t>(), cia402::kModeCyclicSynchronousTorque);
}

TEST(SdoServer, RoundTripsWritesOfEverySize) {
  const ObjectAddress object{0x2001, 0x02};
  for (std::uint8_t size = 1; size <= 4; ++size) {
    const SdoData data = SdoData::of_raw(0xA1B2C3D4, size);
    const Decoded<SdoRequest> r = decode_sdo_request(kNode1, encode_sdo_write_request(kNode1, object, data));
    ASSERT_TRUE(r) << "size " << int{size};
    EXPECT_EQ(r->object, object);
    EXPECT_EQ(r->data, data) << "size " << int{size};
  }
}

TEST(SdoServer, RejectsMalformedRequests) {
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x602, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x581, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x601, {0x40, 0x00, 0x10, 0x00})).status(), DecodeStatus::wrong_dlc);
  // Expedited without size (0x22), segmented download (0x21), a client abort (0x80), a
  // response byte (0x60), block transfer (0xC0).
  for (const std::uint8_t cs : std::initializer_list<std::uint8_t>{0x22, 0x21, 0x80, 0x60, 0xC0}) {
    EXPECT_EQ(decode_sdo_request(kNode1, frame(0x601, {cs, 0, 0, 0, 0, 0, 0, 0})).status(),
              DecodeStatus::unknown_command)
        << "command specifier " << int{cs};
  }
}

TEST(SdoData, KeepsOnlyTheBytesOfItsSize) {
  EXPECT_EQ(SdoData::of<std::int8_t>(-1).raw(), 0xFFu);
  EXPECT_EQ(SdoData::of<std::int8_t>(-1).size_bytes(), 1);
  EXPECT_EQ(SdoData::of<std::int16_t>(-1).raw(), 0xFFFFu);
  EXPECT_EQ(SdoData::of<std::int32_t>(-1).raw(), 0xFFFFFFFFu);
  EXPECT_EQ(SdoData::of_raw(0x12345678, 2).raw(), 0x5678u);
  EXPECT_EQ(SdoData::of_raw(0x12345678, 2).as<std::uint16_t>(), 0x5678);
  EXPECT_EQ(SdoData::of_raw(0x12345678, 2).as<std::uint32_t>(), std::nullopt);
  EXPECT_EQ(SdoData::unsized(0x12345678, 3).raw(), 0x345678u);
  EXPECT_FALSE(SdoData::unsized(0x12345678, 3).size_indicated());
  EXPECT_TRUE(SdoData::of_raw(0x12345678, 3).size_indicated());
  EXPECT_NE(SdoData::unsized(0x5678, 2), SdoData::of_raw(0x5678, 2));
}

}  // namespace
}  // namespace jointd::can
