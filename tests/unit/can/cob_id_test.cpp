#include "hal/can/cob_id.hpp"

#include <gtest/gtest.h>

namespace jointd::can {
namespace {

TEST(NodeId, AcceptsOnlyOneTo127) {
  EXPECT_FALSE(NodeId::from(0));
  EXPECT_FALSE(NodeId::from(-1));
  EXPECT_FALSE(NodeId::from(128));
  ASSERT_TRUE(NodeId::from(1));
  ASSERT_TRUE(NodeId::from(127));
  EXPECT_EQ(NodeId::from(1)->value(), 1);
  EXPECT_EQ(NodeId::from(127)->value(), 127);
}

TEST(CobId, PredefinedConnectionSet) {
  const NodeId n = *NodeId::from(5);
  EXPECT_EQ(kNmtCobId, 0x000);
  EXPECT_EQ(kSyncCobId, 0x080);
  EXPECT_EQ(emcy_cob_id(n), 0x085);
  EXPECT_EQ(tpdo1_cob_id(n), 0x185);
  EXPECT_EQ(rpdo1_cob_id(n), 0x205);
  EXPECT_EQ(tpdo2_cob_id(n), 0x285);
  EXPECT_EQ(sdo_response_cob_id(n), 0x585);
  EXPECT_EQ(sdo_request_cob_id(n), 0x605);
  EXPECT_EQ(heartbeat_cob_id(n), 0x705);
}

TEST(CobId, HighestNodeStaysInsideTheFunctionCodeRange) {
  const NodeId n = *NodeId::from(127);
  EXPECT_EQ(emcy_cob_id(n), 0x0FF);
  EXPECT_EQ(heartbeat_cob_id(n), 0x77F);
}

}  // namespace
}  // namespace jointd::can
