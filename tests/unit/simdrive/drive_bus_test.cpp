// run_drives() on a socketpair that carries struct can_frame records: the executable's loop with
// the test as the master, no CAN needed (over vcan: tests/hil).

#include "hal/simdrive/drive_bus.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <optional>
#include <thread>

#include "hal/can/can_error.hpp"
#include "sim_drive_testing.hpp"

namespace jointd::simdrive::test {
namespace {

using ::testing::ElementsAre;
using ::testing::UnorderedElementsAre;

class DriveBus : public ::testing::Test {
 protected:
  void start(std::vector<int> node_ids) {
    DriveTiming timing;
    timing.heartbeat_ms = 0;
    for (const int id : node_ids) {
      drives_.emplace_back(DriveSettings{.node_id = *can::NodeId::from(id)}, timing, FaultPlan{});
    }
    std::array<int, 2> fds{};
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds.data()), 0) << std::strerror(errno);
    bus_ = fds[1];
    loop_ = std::thread([this, fd = fds[0]] {
      try {
        can::CanSocket socket = can::CanSocket::adopt(fd, "pair0");
        run_drives(socket, drives_, stop_);
      } catch (...) {
        failure_ = std::current_exception();
      }
    });
  }
  void TearDown() override {
    stop_ = true;
    if (loop_.joinable()) loop_.join();
    if (bus_ >= 0) ::close(bus_);
  }

  void send(const Frame& f) const {
    can_frame cf{};
    cf.can_id = f.cob_id;
    cf.len = f.dlc;
    std::memcpy(cf.data, f.data.data(), f.dlc);
    ASSERT_EQ(::send(bus_, &cf, sizeof cf, MSG_DONTWAIT), static_cast<ssize_t>(sizeof cf));
  }
  /// The next frame the drives send, or std::nullopt after a second of silence.
  std::optional<Frame> next() const {
    pollfd p{.fd = bus_, .events = POLLIN, .revents = 0};
    if (::poll(&p, 1, 1000) != 1) return std::nullopt;
    can_frame cf{};
    if (::recv(bus_, &cf, sizeof cf, 0) != static_cast<ssize_t>(sizeof cf)) return std::nullopt;
    Frame f{.cob_id = static_cast<std::uint16_t>(cf.can_id), .dlc = cf.len};
    std::memcpy(f.data.data(), cf.data, cf.len);
    return f;
  }
  Frames next(std::size_t count) const {
    Frames frames;
    while (frames.size() < count) {
      const auto f = next();
      if (!f) break;
      frames.push_back(*f);
    }
    return frames;
  }

  std::vector<SimDrive> drives_;
  std::atomic<bool> stop_{false};
  std::thread loop_;
  std::exception_ptr failure_;
  int bus_ = -1;
};

TEST_F(DriveBus, BootsAnswersSdoAndSendsPdosAfterStartAndSync) {
  start({1});
  EXPECT_EQ(next(), frame(0x701, {0x00}));  // power-on
  send(can::encode_nmt_all(can::NmtCommand::reset_communication));
  EXPECT_EQ(next(), frame(0x701, {0x00}));
  send(can::encode_sdo_read_request(kNode, can::cia402::kMotorRatedTorque));
  EXPECT_EQ(next(), frame(0x581, {0x43, 0x76, 0x60, 0x00, 0x10, 0x27, 0x00, 0x00}));
  send(can::encode_nmt(can::NmtCommand::start, kNode));
  send(can::encode_sync());
  EXPECT_THAT(next(2), ElementsAre(frame(0x181, {0x70, 0x02, 0, 0, 0, 0, 0, 0}), frame(0x281, {0, 0, 0, 0, 0})));
  stop_ = true;
  loop_.join();
  EXPECT_FALSE(failure_);
}

TEST_F(DriveBus, SeveralNodesShareTheBus) {
  start({1, 5});
  EXPECT_THAT(next(2), UnorderedElementsAre(frame(0x701, {0x00}), frame(0x705, {0x00})));
  send(can::encode_nmt_all(can::NmtCommand::start));
  send(can::encode_sync());
  const Frames answers = next(4);
  EXPECT_EQ(answers.size(), 4u);
  send(can::encode_sdo_read_request(*can::NodeId::from(5), {0x1018, 4}));  // serial number = node-ID
  EXPECT_EQ(next(), frame(0x585, {0x43, 0x18, 0x10, 0x04, 5, 0, 0, 0}));
}

TEST_F(DriveBus, StopsWithinThePollPeriod) {
  start({1});
  next();
  const auto asked = std::chrono::steady_clock::now();
  stop_ = true;
  loop_.join();
  EXPECT_LT(std::chrono::steady_clock::now() - asked, 5 * kStopPollPeriod);
}

TEST_F(DriveBus, ASocketFailureEndsTheLoopWithACanError) {
  start({1});
  next();
  ::close(bus_);
  bus_ = -1;
  loop_.join();
  ASSERT_TRUE(failure_);
  try {
    std::rethrow_exception(failure_);
  } catch (const can::CanError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CAN interface 'pair0'"));
  }
}

TEST(DriveCobIds, NmtSyncEachNodesSdoRequestAndRpdosAndTheOtherNodesHeartbeats) {
  std::vector<SimDrive> drives;
  for (const int id : {1, 7}) {
    DriveSettings settings{.node_id = *can::NodeId::from(id)};
    if (id == 7) settings.profile.rpdos[1].cob_id = 0x1F0;  // RPDO2 stored on another COB-ID
    drives.emplace_back(settings, DriveTiming{}, FaultPlan{});
  }
  const std::vector<std::uint16_t> ids = drive_cob_ids(drives);
  ASSERT_EQ(ids.size(), 2u + 5u + 6u + 125u);
  EXPECT_THAT(
      std::vector<std::uint16_t>(ids.begin(), ids.begin() + 14),
      ElementsAre(0x000, 0x080, 0x601, 0x201, 0x301, 0x401, 0x501, 0x607, 0x207, 0x307, 0x1F0, 0x407, 0x507, 0x702));
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 0x701), 0);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 0x707), 0);
  EXPECT_EQ(ids.back(), 0x77F);
}

}  // namespace
}  // namespace jointd::simdrive::test
