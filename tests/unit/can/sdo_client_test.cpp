// The SDO client against hand-made answers queued on a socketpair: what it takes as the answer,
// and where the frames go that are not the answer.
#include "hal/can/sdo_client.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

namespace jointd::can {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

class SdoClientOnAPair : public ::testing::Test {
 protected:
  void SetUp() override {
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    socket_.emplace(CanSocket::adopt(fds[0], "client-end"));
    server_.emplace(CanSocket::adopt(fds[1], "server-end"));
  }
  SdoClient client() {
    return SdoClient(*socket_, 50ms, [this](const Frame& f) { others_.push_back(f); });
  }
  std::optional<CanSocket> socket_, server_;
  std::vector<Frame> others_;
  const NodeId node_ = *NodeId::from(1);
  const ObjectAddress rated_torque_{0x6076, 0};
};

TEST_F(SdoClientOnAPair, AResponseForAnotherObjectIsPassedOnAndTheClientWaitsForItsOwn) {
  const Frame wrong_index = encode_sdo_read_response(node_, {0x6077, 0}, SdoData::of<std::uint32_t>(1));
  const Frame wrong_sub = encode_sdo_read_response(node_, {0x6076, 1}, SdoData::of<std::uint32_t>(2));
  Frame short_one = encode_sdo_read_response(node_, rated_torque_, SdoData::of<std::uint32_t>(3));
  short_one.dlc = 5;
  for (const Frame& f : {wrong_index, wrong_sub, short_one}) ASSERT_EQ(server_->send(f), TxStatus::sent);
  ASSERT_EQ(server_->send(encode_sdo_read_response(node_, rated_torque_, SdoData::of<std::uint32_t>(10000))),
            TxStatus::sent);
  EXPECT_EQ(client().read_as<std::uint32_t>(node_, rated_torque_), 10000u);
  EXPECT_EQ(others_, (std::vector<Frame>{wrong_index, wrong_sub, short_one}));
}

TEST_F(SdoClientOnAPair, OnlyWrongAnswersIsATimeoutNamingTheObject) {
  ASSERT_EQ(server_->send(encode_sdo_write_response(node_, {0x6060, 0})), TxStatus::sent);
  try {
    client().read(node_, rated_torque_);
    FAIL() << "a write confirmation of 0x6060 was taken as the answer to a read of 0x6076";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 1: object 0x6076:00: no answer to the SDO read within 50 ms"));
  }
  EXPECT_EQ(others_.size(), 1u);
}

}  // namespace
}  // namespace jointd::can
