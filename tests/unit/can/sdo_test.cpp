#include "hal/can/sdo.hpp"

#include <gtest/gtest.h>

#include "frame_testing.hpp"
#include "hal/can/cia402_objects.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode1 = *NodeId::from(1);

// --- encoding: hand-written expected bytes -------------------------------------------------

TEST(SdoClient, WriteRequestCommandByteFollowsTheDataSize) {
  // 0x6060 sub 0 = 10 (CST) as i8: 1 byte → 0x2F.
  EXPECT_EQ(encode_sdo_write_request(kNode1, cia402::kModesOfOperation,
                                     SdoData::of(cia402::kModeCyclicSynchronousTorque)),
            frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}));
  // 2 bytes → 0x2B: the controlword 0x000F.
  EXPECT_EQ(
      encode_sdo_write_request(kNode1, cia402::kControlword, SdoData::of<std::uint16_t>(0x000F)),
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
  EXPECT_EQ(
      encode_sdo_read_response(kNode1, cia402::kMotorRatedTorque, SdoData::of<std::uint32_t>(5000)),
      frame(0x581, {0x43, 0x76, 0x60, 0x00, 0x88, 0x13, 0x00, 0x00}));
  EXPECT_EQ(encode_sdo_read_response(kNode1, {0x2000, 0x01}, SdoData::of_raw(0xABCDEF, 3)),
            frame(0x581, {0x47, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0x00}));
  EXPECT_EQ(
      encode_sdo_read_response(kNode1, cia402::kStatusword, SdoData::of<std::uint16_t>(0x0237)),
      frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00}));
  EXPECT_EQ(encode_sdo_read_response(kNode1, cia402::kModesOfOperationDisplay,
                                     SdoData::of<std::int8_t>(10)),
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
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {0x60, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {})).status(), DecodeStatus::wrong_dlc);
  // Expedited without size (0x42), segmented upload (0x41), a request byte (0x40), nonsense.
  for (const std::uint8_t cs :
       std::initializer_list<std::uint8_t>{0x42, 0x41, 0x40, 0x23, 0x00, 0xFF}) {
    EXPECT_EQ(decode_sdo_response(kNode1, frame(0x581, {cs, 0, 0, 0, 0, 0, 0, 0})).status(),
              DecodeStatus::unknown_command)
        << "command specifier " << int{cs};
  }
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
    const Decoded<SdoRequest> r =
        decode_sdo_request(kNode1, encode_sdo_write_request(kNode1, object, data));
    ASSERT_TRUE(r) << "size " << int{size};
    EXPECT_EQ(r->object, object);
    EXPECT_EQ(r->data, data) << "size " << int{size};
  }
}

TEST(SdoServer, RejectsMalformedRequests) {
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x602, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x581, {0x40, 0, 0, 0, 0, 0, 0, 0})).status(),
            DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_sdo_request(kNode1, frame(0x601, {0x40, 0x00, 0x10, 0x00})).status(),
            DecodeStatus::wrong_dlc);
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
}

}  // namespace
}  // namespace jointd::can
