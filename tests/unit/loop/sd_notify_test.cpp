#include "loop/sd_notify.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "support/notify_socket.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using testing::NotifySocket;

constexpr auto kWait = 5s;  // only reached if a message is missing

// Sets (or unsets, for nullptr) the notification variables for one test and restores them.
class NotifyEnvironment {
 public:
  NotifyEnvironment(const char* socket, const char* watchdog_usec, const char* watchdog_pid) {
    set("NOTIFY_SOCKET", socket);
    set("WATCHDOG_USEC", watchdog_usec);
    set("WATCHDOG_PID", watchdog_pid);
  }
  ~NotifyEnvironment() {
    for (const char* name : {"NOTIFY_SOCKET", "WATCHDOG_USEC", "WATCHDOG_PID"}) unsetenv(name);
  }

 private:
  static void set(const char* name, const char* value) {
    if (value == nullptr)
      unsetenv(name);
    else
      setenv(name, value, 1);
  }
};

TEST(SystemdNotifier, SendsEachNotificationAsOneDatagram) {
  const NotifySocket systemd;
  const SystemdNotifier notifier(systemd.name());
  ASSERT_TRUE(notifier.enabled());
  EXPECT_TRUE(notifier.ready());
  EXPECT_TRUE(notifier.status("tracking, 1000 Hz"));
  EXPECT_TRUE(notifier.watchdog());
  EXPECT_TRUE(notifier.stopping());
  EXPECT_EQ(systemd.receive(kWait), "READY=1");
  EXPECT_EQ(systemd.receive(kWait), "STATUS=tracking, 1000 Hz");
  EXPECT_EQ(systemd.receive(kWait), "WATCHDOG=1");
  EXPECT_EQ(systemd.receive(kWait), "STOPPING=1");
}

TEST(SystemdNotifier, StatusEndsAtTheFirstNewline) {
  const NotifySocket systemd;
  const SystemdNotifier notifier(systemd.name());
  EXPECT_TRUE(notifier.status("fault: overrun\nREADY=1"));
  EXPECT_EQ(systemd.receive(kWait), "STATUS=fault: overrun");
  EXPECT_TRUE(notifier.status(""));
  EXPECT_EQ(systemd.receive(kWait), "STATUS=");
}

TEST(SystemdNotifier, ReachesAnAbstractSocket) {
  const NotifySocket systemd(NotifySocket::Kind::abstract);
  ASSERT_EQ(systemd.name().front(), '@');
  const SystemdNotifier notifier(systemd.name());
  EXPECT_TRUE(notifier.ready());
  EXPECT_EQ(systemd.receive(kWait), "READY=1");
}

TEST(SystemdNotifier, ReadsTheEnvironment) {
  const NotifySocket systemd;
  const std::string pid = std::to_string(getpid());
  const NotifyEnvironment environment(systemd.name().c_str(), "2000000", pid.c_str());
  const SystemdNotifier notifier = SystemdNotifier::from_environment();
  EXPECT_EQ(notifier.watchdog_interval(), 2s);
  EXPECT_TRUE(notifier.watchdog());
  EXPECT_EQ(systemd.receive(kWait), "WATCHDOG=1");
}

TEST(SystemdNotifier, WithoutNotifySocketIsDisabled) {
  const NotifyEnvironment environment(nullptr, nullptr, nullptr);
  const SystemdNotifier notifier = SystemdNotifier::from_environment();
  EXPECT_FALSE(notifier.enabled());
  EXPECT_FALSE(notifier.watchdog_interval());
  EXPECT_FALSE(notifier.ready());
  EXPECT_FALSE(notifier.watchdog());
}

TEST(SystemdNotifier, IgnoresAWatchdogMeantForAnotherProcess) {
  const NotifyEnvironment environment(nullptr, "2000000", "1");
  EXPECT_FALSE(SystemdNotifier::from_environment().watchdog_interval());
}

TEST(SystemdNotifier, WatchdogWithoutPidIsOurs) {
  const NotifyEnvironment environment(nullptr, "500000", nullptr);
  EXPECT_EQ(SystemdNotifier::from_environment().watchdog_interval(), 500ms);
}

TEST(SystemdNotifier, RejectsMalformedEnvironment) {
  for (const char* usec : {"", "0", "2s", "-1", "99999999999999999999999"}) {
    const NotifyEnvironment environment(nullptr, usec, nullptr);
    EXPECT_THROW(SystemdNotifier::from_environment(), SystemdNotifyError) << "WATCHDOG_USEC=" << usec;
  }
  EXPECT_THROW(SystemdNotifier("run/notify"), SystemdNotifyError);
  EXPECT_THROW(SystemdNotifier("/" + std::string(200, 'x')), SystemdNotifyError);
}

TEST(SystemdNotifier, ReportsASocketNobodyListensOn) {
  const SystemdNotifier notifier("/nonexistent/jointd/notify");
  EXPECT_TRUE(notifier.enabled());
  EXPECT_FALSE(notifier.ready());
}

}  // namespace
}  // namespace jointd
