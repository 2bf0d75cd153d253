// CanSocket's I/O logic on a socketpair carrying struct can_frame records (no CAN needed), and
// its start-up errors on interfaces this machine has. Over real vcan: tests/hil.

#include "hal/can/can_socket.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

#include "frame_testing.hpp"
#include "hal/can/can_error.hpp"
#include "hal/can/rx_drops.hpp"

namespace jointd::can {
namespace {

using namespace std::chrono_literals;
using test::frame;
using ::testing::HasSubstr;

/// One end adopted as a CanSocket, the other kept raw to play the bus.
class CanSocketOnSocketpair : public ::testing::Test {
 protected:
  void SetUp() override {
    std::array<int, 2> fds{};
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds.data()), 0) << std::strerror(errno);
    socket_.emplace(CanSocket::adopt(fds[0], "pair0"));
    bus_ = fds[1];
  }
  void TearDown() override {
    if (bus_ >= 0) ::close(bus_);
  }

  void put_on_bus(const can_frame& cf) const {
    ASSERT_EQ(::send(bus_, &cf, sizeof cf, MSG_DONTWAIT), static_cast<ssize_t>(sizeof cf));
  }
  can_frame take_from_bus() const {
    can_frame cf{};
    EXPECT_EQ(::recv(bus_, &cf, sizeof cf, MSG_DONTWAIT), static_cast<ssize_t>(sizeof cf));
    return cf;
  }
  static can_frame raw(canid_t id, std::initializer_list<std::uint8_t> bytes) {
    can_frame cf{};
    cf.can_id = id;
    cf.len = static_cast<std::uint8_t>(bytes.size());
    std::copy(bytes.begin(), bytes.end(), cf.data);
    return cf;
  }
  static CanSocket::Clock::time_point in(CanSocket::Clock::duration d) { return CanSocket::Clock::now() + d; }

  std::optional<CanSocket> socket_;
  int bus_ = -1;
};

TEST_F(CanSocketOnSocketpair, SendWritesOneCanFrameRecord) {
  const Frame sdo = frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00});
  ASSERT_EQ(socket_->send(sdo), TxStatus::sent);
  const can_frame cf = take_from_bus();
  EXPECT_EQ(cf.can_id, 0x601u);
  EXPECT_EQ(cf.len, 8);
  EXPECT_EQ(std::memcmp(cf.data, sdo.data.data(), 8), 0);
  EXPECT_EQ(socket_->stats().tx_frames, 1u);
}

TEST_F(CanSocketOnSocketpair, ReceiveReturnsQueuedFramesInOrder) {
  put_on_bus(raw(0x080, {}));
  put_on_bus(raw(0x181, {0x37, 0x02, 1, 2, 3, 4, 5, 6}));
  const Received sync = socket_->receive(in(1s));
  ASSERT_EQ(sync.status, RxStatus::frame);
  EXPECT_EQ(sync.frame, frame(0x080, {}));
  const Received tpdo = socket_->receive(in(1s));
  ASSERT_EQ(tpdo.status, RxStatus::frame);
  EXPECT_EQ(tpdo.frame, frame(0x181, {0x37, 0x02, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(socket_->stats().rx_frames, 2u);
}

TEST_F(CanSocketOnSocketpair, EachRecordCarriesItsKernelReceiveTimeAndIsNoEcho) {
  const std::chrono::nanoseconds before = CanSocket::wall_now();
  put_on_bus(raw(0x181, {1, 2, 3, 4, 5, 6, 7, 8}));
  std::this_thread::sleep_for(20ms);
  const std::chrono::nanoseconds queued_by = CanSocket::wall_now();
  const Received r = socket_->receive(in(1s));
  ASSERT_EQ(r.status, RxStatus::frame);
  EXPECT_GE(r.at, before);
  EXPECT_LE(r.at, queued_by);  // when it arrived, not when it was read 20 ms later
  EXPECT_FALSE(r.own);
  EXPECT_FALSE(socket_->echoes_own());         // an adopted socket gives no echo
  EXPECT_EQ(socket_->stats().rx_dropped, 0u);  // SO_RXQ_OVFL: CAN_RAW only
}

// SO_RXQ_OVFL comes only from CAN_RAW (AF_UNIX gives none): its parsing on a crafted message.
TEST(ReceiveDetails, TakesTheTimestampAndTheDropCountAndSkipsOtherControlMessages) {
  alignas(cmsghdr)
      std::array<char, CMSG_SPACE(sizeof(int)) + CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
          control{};
  msghdr message{};
  message.msg_control = control.data();
  message.msg_controllen = control.size();
  cmsghdr* c = CMSG_FIRSTHDR(&message);
  c->cmsg_level = SOL_CAN_RAW;  // another level's: skipped
  c->cmsg_type = SO_RXQ_OVFL;
  c->cmsg_len = CMSG_LEN(sizeof(int));
  const int other = 99;
  std::memcpy(CMSG_DATA(c), &other, sizeof other);
  c = CMSG_NXTHDR(&message, c);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SO_TIMESTAMPNS;
  c->cmsg_len = CMSG_LEN(sizeof(timespec));
  const timespec stamp{1'700'000'000, 123'456'789};
  std::memcpy(CMSG_DATA(c), &stamp, sizeof stamp);
  c = CMSG_NXTHDR(&message, c);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SO_RXQ_OVFL;
  c->cmsg_len = CMSG_LEN(sizeof(std::uint32_t));
  const std::uint32_t dropped = 4'000'000'007u;
  std::memcpy(CMSG_DATA(c), &dropped, sizeof dropped);

  const ReceiveDetails d = receive_details(message);
  EXPECT_EQ(d.at, 1'700'000'000s + 123'456'789ns);
  ASSERT_TRUE(d.dropped.has_value());
  EXPECT_EQ(*d.dropped, 4'000'000'007u);

  message.msg_controllen = 0;  // a record without control messages
  const ReceiveDetails none = receive_details(message);
  EXPECT_EQ(none.at, 0ns);
  EXPECT_FALSE(none.dropped.has_value());
}

TEST(RxDropsPerTick, CountsEachTicksDropsAndTheTicksWithDropsAcrossTheKernelsWrap) {
  RxDropsPerTick drops;
  EXPECT_EQ(drops.tick(0), 0u);
  EXPECT_EQ(drops.tick(5), 5u);
  EXPECT_EQ(drops.last(), 5u);
  EXPECT_EQ(drops.tick(5), 0u);  // none since: the running count stands
  EXPECT_EQ(drops.tick(0xFFFF'FFFEu), 0xFFFF'FFF9u);
  EXPECT_EQ(drops.tick(1), 3u);  // the u32 wrapped: ...FFFF, 0, 1
  EXPECT_EQ(drops.ticks(), 3u);
}

TEST_F(CanSocketOnSocketpair, ReceiveWaitsUntilTheDeadlineAndNoLonger) {
  const auto start = CanSocket::Clock::now();
  const Received r = socket_->receive(start + 30ms);
  const auto waited = CanSocket::Clock::now() - start;
  EXPECT_EQ(r.status, RxStatus::timeout);
  EXPECT_GE(waited, 30ms);
  EXPECT_LT(waited, 500ms);  // generous: a loaded CI machine
}

TEST_F(CanSocketOnSocketpair, PastDeadlineDrainsWithoutWaiting) {
  const auto past = CanSocket::Clock::now() - 1s;
  EXPECT_EQ(socket_->receive(past).status, RxStatus::timeout);
  put_on_bus(raw(0x281, {1, 2, 3, 4, 5}));
  EXPECT_EQ(socket_->receive(past).status, RxStatus::frame);
}

TEST_F(CanSocketOnSocketpair, FrameArrivingDuringTheWaitEndsIt) {
  std::thread late([this] {
    std::this_thread::sleep_for(20ms);
    put_on_bus(raw(0x080, {}));
  });
  const Received r = socket_->receive(in(5s));
  late.join();
  ASSERT_EQ(r.status, RxStatus::frame);
  EXPECT_EQ(r.frame, frame(0x080, {}));
}

TEST_F(CanSocketOnSocketpair, ErrorFramesAreDecodedAndCounted) {
  can_frame bus_off = raw(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0});
  put_on_bus(bus_off);
  can_frame passive = raw(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 0, 0});
  put_on_bus(passive);

  const Received first = socket_->receive(in(1s));
  ASSERT_EQ(first.status, RxStatus::error_frame);
  EXPECT_TRUE(first.error.bus_off);
  const Received second = socket_->receive(in(1s));
  ASSERT_EQ(second.status, RxStatus::error_frame);
  EXPECT_TRUE(second.error.tx_passive);
  EXPECT_TRUE(second.error.error_passive());
  EXPECT_EQ(socket_->stats().rx_error_frames, 2u);
  EXPECT_EQ(socket_->stats().rx_frames, 0u);
}

TEST_F(CanSocketOnSocketpair, SkipsWhatIsNoClassic11BitDataFrame) {
  put_on_bus(raw(CAN_EFF_FLAG | 0x12345, {1}));  // 29-bit identifier
  put_on_bus(raw(CAN_RTR_FLAG | 0x181, {}));     // remote request
  const std::array<std::uint8_t, 8> short_record{};
  ASSERT_EQ(::send(bus_, short_record.data(), short_record.size(), 0), 8);
  put_on_bus(raw(0x181, {9}));

  const Received r = socket_->receive(in(1s));
  ASSERT_EQ(r.status, RxStatus::frame);
  EXPECT_EQ(r.frame, frame(0x181, {9}));
  EXPECT_EQ(socket_->stats().rx_ignored, 3u);
}

// Found by fuzzing (tests/fuzz/can_codec): recv() into a can_frame cut a longer record to 16
// bytes without a word, and the rest passed for a classic frame.
TEST_F(CanSocketOnSocketpair, SkipsALongerRecordInsteadOfCuttingIt) {
  std::array<std::uint8_t, CANFD_MTU> fd_frame{};  // a CAN FD frame: COB-ID 0x181, 8 data bytes
  fd_frame[0] = 0x81;
  fd_frame[1] = 0x01;
  fd_frame[4] = 8;
  ASSERT_EQ(::send(bus_, fd_frame.data(), fd_frame.size(), 0), static_cast<ssize_t>(fd_frame.size()));
  put_on_bus(raw(0x181, {9}));

  const Received r = socket_->receive(in(1s));
  ASSERT_EQ(r.status, RxStatus::frame);
  EXPECT_EQ(r.frame, frame(0x181, {9}));
  EXPECT_EQ(socket_->stats().rx_ignored, 1u);
}

TEST_F(CanSocketOnSocketpair, FullQueueIsCountedNotWaitedOn) {
  const Frame f = frame(0x201, {0x0F, 0x00, 0x00, 0x00});
  std::uint64_t sent = 0;
  TxStatus status = TxStatus::sent;
  // The socketpair's buffer holds a few hundred records; the bound only guards against a hang.
  for (int i = 0; i < 1'000'000 && status == TxStatus::sent; ++i) {
    status = socket_->send(f);
    if (status == TxStatus::sent) ++sent;
  }
  ASSERT_EQ(status, TxStatus::queue_full);
  EXPECT_EQ(socket_->last_errno(), EAGAIN);
  EXPECT_EQ(socket_->stats().tx_frames, sent);
  EXPECT_EQ(socket_->stats().tx_queue_full, 1u);

  take_from_bus();  // room for one more
  EXPECT_EQ(socket_->send(f), TxStatus::sent);
}

TEST_F(CanSocketOnSocketpair, ClosedPeerFailsBothWays) {
  ::close(bus_);
  bus_ = -1;
  EXPECT_EQ(socket_->receive(in(1s)).status, RxStatus::failed);
  EXPECT_EQ(socket_->last_errno(), 0);
  EXPECT_EQ(socket_->send(frame(0x080, {})), TxStatus::failed);
  EXPECT_EQ(socket_->last_errno(), EPIPE);
  EXPECT_EQ(socket_->stats().rx_failed, 1u);
  EXPECT_EQ(socket_->stats().tx_failed, 1u);
}

TEST(CanSocketAdopt, RejectsAnInvalidDescriptor) { EXPECT_THROW(CanSocket::adopt(-1, "none"), CanError); }

// --- start-up errors ------------------------------------------------------------------------

std::string open_error(const std::string& interface, std::span<const std::uint16_t> cob_ids = {}) {
  try {
    CanSocket::open(interface, cob_ids);
  } catch (const CanError& e) {
    return e.what();
  }
  return "";
}

TEST(CanSocketOpen, MissingInterfaceSaysHowToMakeOne) {
  const std::string message = open_error("jointd-nocan0");
  EXPECT_THAT(message, HasSubstr("'jointd-nocan0' does not exist"));
  EXPECT_THAT(message, HasSubstr("ip link add dev jointd-nocan0 type vcan"));
}

TEST(CanSocketOpen, RejectsInvalidNames) {
  EXPECT_THAT(open_error(""), HasSubstr("is not a valid interface name"));
  EXPECT_THAT(open_error("a-name-longer-than-ifnamsiz"), HasSubstr("is not a valid interface name"));
}

TEST(CanSocketOpen, RejectsIdentifiersAbove11Bits) {
  const std::uint16_t ids[] = {0x181, 0x800};
  EXPECT_THAT(open_error("lo", ids), HasSubstr("COB-ID 0x800"));
}

TEST(CanSocketOpen, NonCanInterfaceFails) {
  // Without CAN in the kernel the socket cannot be made; with it, lo cannot be bound.
  const std::string message = open_error("lo");
  EXPECT_THAT(message, HasSubstr("'lo'"));
  EXPECT_THAT(message, ::testing::AnyOf(HasSubstr("no CAN support"), HasSubstr("CAN interface?")));
}

/// Whether this process may make a network namespace (root, or CAP_SYS_ADMIN).
bool can_unshare_network() {
  const pid_t child = ::fork();
  if (child == 0) _exit(::unshare(CLONE_NEWNET) == 0 ? 0 : 1);
  int status = 0;
  return child > 0 && ::waitpid(child, &status, 0) == child && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

TEST(CanSocketOpenDeathTest, DownInterfaceSaysHowToBringItUp) {
  if (!can_unshare_network()) GTEST_SKIP() << "needs CAP_SYS_ADMIN for a network namespace";
  // A new network namespace has only lo, and it is down: a down interface on any machine.
  EXPECT_EXIT(
      {
        if (::unshare(CLONE_NEWNET) != 0) std::exit(2);
        std::cerr << open_error("lo");
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "'lo' is down; bring it up with: ip link set up lo");
}

}  // namespace
}  // namespace jointd::can
