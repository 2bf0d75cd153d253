#include "hal/can/nmt.hpp"

#include <gtest/gtest.h>

#include "frame_testing.hpp"

namespace jointd::can {
namespace {

using test::frame;

const NodeId kNode1 = *NodeId::from(1);
const NodeId kNode3 = *NodeId::from(3);

TEST(Nmt, EncodesCommandAndNode) {
  EXPECT_EQ(encode_nmt(NmtCommand::start, kNode1), frame(0x000, {0x01, 0x01}));
  EXPECT_EQ(encode_nmt(NmtCommand::stop, kNode3), frame(0x000, {0x02, 0x03}));
  EXPECT_EQ(encode_nmt(NmtCommand::enter_pre_operational, *NodeId::from(127)), frame(0x000, {0x80, 0x7F}));
  EXPECT_EQ(encode_nmt(NmtCommand::reset_node, kNode1), frame(0x000, {0x81, 0x01}));
  EXPECT_EQ(encode_nmt(NmtCommand::reset_communication, kNode3), frame(0x000, {0x82, 0x03}));
}

TEST(Nmt, BroadcastAddressesNodeZero) {
  EXPECT_EQ(encode_nmt_all(NmtCommand::reset_communication), frame(0x000, {0x82, 0x00}));
}

TEST(Nmt, DecodesWhatItEncodes) {
  const Decoded<NmtRequest> r = decode_nmt(frame(0x000, {0x82, 0x03}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command, NmtCommand::reset_communication);
  EXPECT_EQ(r->node_id, 3);
  EXPECT_TRUE(r->addresses(kNode3));
  EXPECT_FALSE(r->addresses(kNode1));
}

TEST(Nmt, BroadcastAddressesEveryNode) {
  const Decoded<NmtRequest> r = decode_nmt(frame(0x000, {0x01, 0x00}));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->addresses(kNode1));
  EXPECT_TRUE(r->addresses(*NodeId::from(127)));
}

TEST(Nmt, RejectsMalformedFrames) {
  EXPECT_EQ(decode_nmt(frame(0x001, {0x01, 0x01})).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x01, 0x00})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x03, 0x01})).status(), DecodeStatus::unknown_command);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x83, 0x01})).status(), DecodeStatus::unknown_command);
  EXPECT_EQ(decode_nmt(frame(0x000, {0x01, 0x80})).status(), DecodeStatus::invalid_node_id);
}

TEST(Heartbeat, EncodesEveryState) {
  EXPECT_EQ(encode_heartbeat(kNode3, NmtState::boot_up), frame(0x703, {0x00}));
  EXPECT_EQ(encode_heartbeat(kNode3, NmtState::stopped), frame(0x703, {0x04}));
  EXPECT_EQ(encode_heartbeat(kNode3, NmtState::operational), frame(0x703, {0x05}));
  EXPECT_EQ(encode_heartbeat(kNode3, NmtState::pre_operational), frame(0x703, {0x7F}));
}

TEST(Heartbeat, DecodesEveryState) {
  for (const NmtState s : {NmtState::boot_up, NmtState::stopped, NmtState::operational, NmtState::pre_operational}) {
    const Decoded<NmtState> d = decode_heartbeat(kNode3, encode_heartbeat(kNode3, s));
    ASSERT_TRUE(d);
    EXPECT_EQ(*d, s);
  }
}

TEST(Heartbeat, RejectsMalformedFrames) {
  EXPECT_EQ(decode_heartbeat(kNode3, frame(0x701, {0x05})).status(), DecodeStatus::wrong_cob_id);
  EXPECT_EQ(decode_heartbeat(kNode3, frame(0x703, {})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_heartbeat(kNode3, frame(0x703, {0x05, 0x00})).status(), DecodeStatus::wrong_dlc);
  EXPECT_EQ(decode_heartbeat(kNode3, frame(0x703, {0x01})).status(), DecodeStatus::unknown_state);
  // Node guarding's toggle bit (bit 7) has no place in a heartbeat.
  EXPECT_EQ(decode_heartbeat(kNode3, frame(0x703, {0x85})).status(), DecodeStatus::unknown_state);
}

}  // namespace
}  // namespace jointd::can
