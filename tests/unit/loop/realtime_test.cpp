#include "loop/realtime.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

RealtimeThreadConfig test_config(RealtimePolicy policy) {
  RealtimeThreadConfig config;
  config.name = "jointd-rt-test";
  config.priority = 10;
  config.policy = policy;
  return config;
}

// Whether this process may create SCHED_FIFO threads at all (root, CAP_SYS_NICE or RLIMIT_RTPRIO),
// asked of the kernel directly rather than through the code under test.
bool fifo_permitted() {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
  const sched_param param{.sched_priority = 10};
  pthread_attr_setschedparam(&attr, &param);
  pthread_t thread;
  const int error = pthread_create(
      &thread, &attr, [](void*) -> void* { return nullptr; }, nullptr);
  pthread_attr_destroy(&attr);
  if (error == 0) pthread_join(thread, nullptr);
  return error == 0;
}

// Drops what could grant a resource despite a zero limit: the limit itself and, for root, the
// capabilities (an unprivileged user has none).
void become_unprivileged(int resource) {
  const rlimit none{0, 0};
  if (setrlimit(resource, &none) != 0) std::exit(10);
  if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) std::exit(11);
}

std::string comm_of_task(const std::filesystem::path& task) {
  std::ifstream file(task / "comm");
  std::string name;
  std::getline(file, name);
  return name;
}

bool some_task_is_named(const std::string& name) {
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task"))
    if (comm_of_task(task.path()) == name) return true;
  return false;
}

TEST(RealtimeThread, RunsWithSchedFifo) {
  if (!fifo_permitted()) GTEST_SKIP() << "this process may not use SCHED_FIFO (no CAP_SYS_NICE, RLIMIT_RTPRIO 0)";
  std::atomic<int> policy_in_body{-1};
  RealtimeThread thread(test_config(RealtimePolicy::enforce), [&](std::stop_token) {
    sched_param param{};
    int policy = -1;
    pthread_getschedparam(pthread_self(), &policy, &param);
    policy_in_body = policy;
  });
  thread.join();
  EXPECT_EQ(thread.report().sched_policy, "SCHED_FIFO");
  EXPECT_EQ(thread.report().priority, 10);
  EXPECT_TRUE(thread.report().shortfalls.empty());
  EXPECT_EQ(policy_in_body.load(), SCHED_FIFO);
}

TEST(RealtimeThread, IsNamedBeforeTheConstructorReturns) {
  const RealtimeThread thread(test_config(RealtimePolicy::ignore), [](std::stop_token stop) {
    while (!stop.stop_requested()) sched_yield();
  });
  EXPECT_TRUE(some_task_is_named("jointd-rt-test"));
}

TEST(RealtimeThread, RunsOnTheRequestedCpu) {
  RealtimeThreadConfig config = test_config(RealtimePolicy::ignore);
  config.cpus = {0};
  cpu_set_t cpus_in_body;
  CPU_ZERO(&cpus_in_body);
  RealtimeThread thread(
      config, [&](std::stop_token) { pthread_getaffinity_np(pthread_self(), sizeof cpus_in_body, &cpus_in_body); });
  thread.join();
  EXPECT_EQ(CPU_COUNT(&cpus_in_body), 1);
  EXPECT_TRUE(CPU_ISSET(0, &cpus_in_body));
}

TEST(RealtimeThread, StopsWhenDestroyed) {
  std::atomic<bool> body_returned{false};
  {
    const RealtimeThread thread(test_config(RealtimePolicy::ignore), [&](std::stop_token stop) {
      while (!stop.stop_requested()) sched_yield();
      body_returned = true;
    });
  }
  EXPECT_TRUE(body_returned.load());
}

TEST(RealtimeThread, JoinIsIdempotent) {
  RealtimeThread thread(test_config(RealtimePolicy::ignore), [](std::stop_token) {});
  thread.join();
  thread.join();
}

// The deterministic way to be refused SCHED_FIFO, even as root: a priority the policy does not
// have (1..99 on Linux). pthread_attr_setschedparam rejects it with EINVAL.
TEST(RealtimeThread, IgnorePolicyFallsBackWhenFifoIsRefused) {
  RealtimeThreadConfig config = test_config(RealtimePolicy::ignore);
  config.priority = 100;
  std::atomic<bool> ran{false};
  RealtimeThread thread(config, [&](std::stop_token) { ran = true; });
  thread.join();
  EXPECT_TRUE(ran.load());
  EXPECT_EQ(thread.report().sched_policy, "SCHED_OTHER");
  EXPECT_EQ(thread.report().priority, 0);
  ASSERT_EQ(thread.report().shortfalls.size(), 1u);
  EXPECT_THAT(thread.report().shortfalls[0], HasSubstr("SCHED_FIFO priority 100: out of range 1..99"));
}

TEST(RealtimeThread, NonePolicyDoesNotAskForFifo) {
  RealtimeThreadConfig config = test_config(RealtimePolicy::none);
  std::atomic<bool> ran{false};
  RealtimeThread thread(config, [&](std::stop_token) { ran = true; });
  thread.join();
  EXPECT_TRUE(ran.load());
  EXPECT_EQ(thread.report().sched_policy, "SCHED_OTHER");  // even where FIFO would be granted
  EXPECT_TRUE(thread.report().shortfalls.empty());
}

TEST(RealtimeThread, EnforcePolicyThrowsWhenFifoIsRefused) {
  RealtimeThreadConfig config = test_config(RealtimePolicy::enforce);
  config.priority = 0;
  std::atomic<bool> ran{false};
  try {
    const RealtimeThread thread(config, [&](std::stop_token) { ran = true; });
    FAIL() << "no RealtimeError";
  } catch (const RealtimeError& error) {
    EXPECT_THAT(error.what(), HasSubstr("'jointd-rt-test' cannot run with SCHED_FIFO priority 0"));
  }
  EXPECT_FALSE(ran.load());
}

// CPU_SETSIZE − 1 (1023) is a valid CPU number that no test machine has.
TEST(RealtimeThread, UnavailableCpuFollowsThePolicy) {
  RealtimeThreadConfig config = test_config(RealtimePolicy::enforce);
  config.cpus = {0, CPU_SETSIZE - 1};
  EXPECT_THROW(RealtimeThread(config, [](std::stop_token) {}), RealtimeError);

  config.policy = RealtimePolicy::ignore;
  RealtimeThread thread(config, [](std::stop_token) {});
  ASSERT_FALSE(thread.report().shortfalls.empty());
  EXPECT_THAT(thread.report().shortfalls[0], HasSubstr("CPU 1023 is not available"));
}

TEST(RealtimeThread, RejectsBadConfiguration) {
  const auto body = [](std::stop_token) {};
  RealtimeThreadConfig config = test_config(RealtimePolicy::ignore);
  config.name = "a-name-too-long-for-linux";
  EXPECT_THROW(RealtimeThread(config, body), std::invalid_argument);
  config = test_config(RealtimePolicy::ignore);
  config.cpus = {-1};
  EXPECT_THROW(RealtimeThread(config, body), std::invalid_argument);
  config = test_config(RealtimePolicy::ignore);
  config.prefault_stack_bytes = config.stack_bytes;
  EXPECT_THROW(RealtimeThread(config, body), std::invalid_argument);
  config = test_config(RealtimePolicy::ignore);
  config.stack_bytes = 1024;
  config.prefault_stack_bytes = 0;
  EXPECT_THROW(RealtimeThread(config, body), std::invalid_argument);
  EXPECT_THROW(RealtimeThread(test_config(RealtimePolicy::ignore), RealtimeThread::Body{}), std::invalid_argument);
}

// The refusal a deployment meets: no right to real-time priority at all. In a child process that
// has dropped RLIMIT_RTPRIO to 0 and, if root, its capabilities. The child prints its findings.
TEST(RealtimeThreadDeathTest, WithoutPrivilegeIgnoreFallsBackAndEnforceExplains) {
  EXPECT_EXIT(
      {
        become_unprivileged(RLIMIT_RTPRIO);
        {  // joined before std::exit below (ThreadSanitizer reports a thread left running at exit)
          const RealtimeThread fallback(test_config(RealtimePolicy::ignore), [](std::stop_token) {});
          std::cerr << fallback.report().sched_policy << "\n" << fallback.report().shortfalls.at(0) << "\n";
        }
        try {
          const RealtimeThread enforced(test_config(RealtimePolicy::enforce), [](std::stop_token) {});
        } catch (const RealtimeError& error) {
          std::cerr << "enforce: " << error.what() << "\n";
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0),
      "SCHED_OTHER\n.*Operation not permitted.*LimitRTPRIO=10.*CAP_SYS_NICE.*\nenforce: .*LimitRTPRIO=10");
}

TEST(LockMemoryDeathTest, WithoutPrivilegeIgnoreReportsAndEnforceExplains) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "AddressSanitizer and ThreadSanitizer replace mlockall with a no-op that always succeeds";
#endif
  EXPECT_EXIT(
      {
        become_unprivileged(RLIMIT_MEMLOCK);
        const auto shortfall = lock_memory(RealtimePolicy::ignore);
        std::cerr << (shortfall ? *shortfall : "locked") << "\n";
        try {
          (void)lock_memory(RealtimePolicy::enforce);
        } catch (const RealtimeError& error) {
          std::cerr << "enforce: " << error.what() << "\n";
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "cannot lock.*LimitMEMLOCK=infinity.*CAP_IPC_LOCK\nenforce: .*LimitMEMLOCK");
}

// In a child, so that the rest of this test program does not run with locked memory.
TEST(LockMemoryDeathTest, LocksWhenPermitted) {
  rlimit limit{};
  getrlimit(RLIMIT_MEMLOCK, &limit);
  if (geteuid() != 0 && limit.rlim_cur != RLIM_INFINITY) GTEST_SKIP() << "needs CAP_IPC_LOCK or LimitMEMLOCK=infinity";
  EXPECT_EXIT(std::exit(lock_memory(RealtimePolicy::enforce) ? 1 : 0), ::testing::ExitedWithCode(0), "");
}

// A regular file stands in for the device: what is written to it, and how long it stays open.
class CpuDmaLatencyRequestTest : public ::testing::Test {
 protected:
  std::int32_t written_value() const {
    std::ifstream in(file_.path(), std::ios::binary);
    std::int32_t value = -1;
    in.read(reinterpret_cast<char*>(&value), sizeof value);
    EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(sizeof value));
    return value;
  }

  // How many of this process's descriptors are open on the file.
  int open_count() const {
    int count = 0;
    for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
      std::error_code error;
      if (std::filesystem::read_symlink(fd.path(), error) == file_.path()) ++count;
    }
    return count;
  }

  const test::TempFile file_{"cpu_dma_latency", ""};
};

TEST_F(CpuDmaLatencyRequestTest, WritesTheBinaryValueAndHoldsTheFileOpen) {
  {
    const CpuDmaLatencyRequest request(std::chrono::microseconds{0}, file_.path());
    EXPECT_TRUE(request.active());
    EXPECT_FALSE(request.shortfall());
    EXPECT_EQ(written_value(), 0);
    EXPECT_EQ(open_count(), 1);
  }
  EXPECT_EQ(open_count(), 0);
}

TEST_F(CpuDmaLatencyRequestTest, WritesOtherLatencies) {
  const CpuDmaLatencyRequest request(std::chrono::microseconds{25}, file_.path());
  EXPECT_EQ(written_value(), 25);
}

TEST(CpuDmaLatencyRequest, ReportsWhatItCouldNotOpen) {
  const CpuDmaLatencyRequest request(std::chrono::microseconds{0}, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(request.active());
  ASSERT_TRUE(request.shortfall());
  EXPECT_THAT(*request.shortfall(), HasSubstr("cannot open /nonexistent/cpu_dma_latency"));
  EXPECT_THAT(*request.shortfall(), HasSubstr("udev rule"));
}

TEST(CpuDmaLatencyRequest, HoldsTheKernelDeviceWhenPermitted) {
  if (access(CpuDmaLatencyRequest::kDevicePath, W_OK) != 0) GTEST_SKIP() << "no write access to /dev/cpu_dma_latency";
  const CpuDmaLatencyRequest request;
  EXPECT_TRUE(request.active());
}

}  // namespace
}  // namespace jointd
