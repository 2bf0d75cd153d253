#include "loop/watchdog_supervisor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "support/notify_socket.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using testing::NotifySocket;

constexpr auto kCheckPeriod = 10ms;
constexpr auto kWait = 5s;  // only reached if the expected event does not happen

template <typename Condition>
bool eventually(Condition condition) {
  const auto give_up = std::chrono::steady_clock::now() + kWait;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// The test thread plays the RT loop: it beats about every millisecond while it waits for a ping.
std::optional<std::string> beat_until_message(Heartbeat& heartbeat, const NotifySocket& systemd) {
  const auto give_up = std::chrono::steady_clock::now() + kWait;
  while (std::chrono::steady_clock::now() < give_up) {
    heartbeat.beat();
    if (auto message = systemd.receive(1ms)) return message;
  }
  return std::nullopt;
}

TEST(WatchdogSupervisor, PingsOnlyWhileTheHeartbeatAdvances) {
  const NotifySocket systemd;
  const SystemdNotifier notifier(systemd.name(), 2 * kCheckPeriod);
  Heartbeat heartbeat;
  std::atomic<int> stalls{0};
  std::atomic<std::uint64_t> stalled_at_beat{~std::uint64_t{0}};
  const WatchdogSupervisor supervisor(notifier, heartbeat, kCheckPeriod, [&] {
    stalled_at_beat = heartbeat.count();
    ++stalls;
  });

  // Alive: pings arrive.
  for (int i = 0; i < 3; ++i) ASSERT_EQ(beat_until_message(heartbeat, systemd), "WATCHDOG=1");

  // Stalled. Once the supervisor has reported the stall at the last beat, a ping may still be
  // queued from the check that saw that beat, but nothing is sent while the heartbeat stands.
  heartbeat.beat();
  const std::uint64_t last_beat = heartbeat.count();
  ASSERT_TRUE(eventually([&] { return stalled_at_beat.load() == last_beat; }));
  EXPECT_TRUE(supervisor.stalled());
  while (systemd.receive(0ms)) {
  }
  const int stalls_reported = stalls.load();
  EXPECT_FALSE(systemd.receive(10 * kCheckPeriod));
  EXPECT_TRUE(supervisor.stalled());
  EXPECT_EQ(stalls.load(), stalls_reported);  // reported once, not at every check

  // Alive again: pings resume; stopping again is reported again.
  EXPECT_EQ(beat_until_message(heartbeat, systemd), "WATCHDOG=1");
  const std::uint64_t second_last_beat = heartbeat.count();
  EXPECT_TRUE(eventually([&] { return stalled_at_beat.load() == second_last_beat; }));
  EXPECT_GT(stalls.load(), stalls_reported);
}

TEST(WatchdogSupervisor, StopsWithoutWaitingForTheNextCheck) {
  const SystemdNotifier notifier("");
  const Heartbeat heartbeat;
  // Would take an hour to return if the destructor waited for the check.
  const WatchdogSupervisor supervisor(notifier, heartbeat, std::chrono::hours{1});
  EXPECT_FALSE(supervisor.stalled());
}

TEST(WatchdogSupervisor, RejectsNonPositivePeriod) {
  const SystemdNotifier notifier("");
  const Heartbeat heartbeat;
  EXPECT_THROW(WatchdogSupervisor(notifier, heartbeat, 0ms), std::invalid_argument);
}

TEST(Heartbeat, CountsBeats) {
  Heartbeat heartbeat;
  EXPECT_EQ(heartbeat.count(), 0u);
  heartbeat.beat();
  heartbeat.beat();
  EXPECT_EQ(heartbeat.count(), 2u);
}

}  // namespace
}  // namespace jointd
