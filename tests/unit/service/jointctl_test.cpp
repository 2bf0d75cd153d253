#include "ctl/jointctl.hpp"

#include <cerrno>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "service/control_client.hpp"
#include "service/server_fixture.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

struct Outcome {
  int code;
  std::string out, err;
};

// jointctl against a server serving on its own thread (real clock; no test here waits on it).
class Jointctl : public ::testing::Test {
 protected:
  Jointctl() : settings_(test::test_settings()), server_(settings_, handler_),
               thread_([this](std::stop_token stop) { server_.run(stop); }) {}

  Outcome run(std::vector<std::string> args) {
    args.insert(args.begin(), {"jointctl", "--socket", settings_.socket_path});
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = ctl::run_jointctl(static_cast<int>(argv.size()), argv.data(), out, err, false, interrupted_);
    return {code, out.str(), err.str()};
  }

  // The handler is only touched by the server thread while it runs: read it after stopping.
  test::FakeCommandHandler& stopped_handler() {
    thread_.request_stop();
    thread_.join();
    return handler_;
  }

  test::FakeCommandHandler handler_;
  ServiceSettings settings_;
  service::ControlServer server_;
  std::atomic<bool> interrupted_{false};
  std::jthread thread_;
};

TEST_F(Jointctl, StatusPrintsStateJointsAndMove) {
  const Outcome r = run({"status"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("state   holding"));
  EXPECT_THAT(r.out, HasSubstr("shoulder"));
  EXPECT_THAT(r.out, HasSubstr("0.5000"));
  EXPECT_THAT(r.out, HasSubstr("1234 cycles"));
}

TEST_F(Jointctl, JsonPrintsTheRawReply) {
  const Outcome r = run({"--json", "stats"});
  EXPECT_EQ(r.code, 0);
  const json reply = json::parse(r.out);
  EXPECT_EQ(reply["id"], 1);
  EXPECT_EQ(reply["cycles"], 1234);
}

TEST_F(Jointctl, MoveSendsOneTargetPerJoint) {
  const Outcome r = run({"move", "--joint", "0", "--to", "0.5", "--in", "1.0", "--joint", "1", "--to", "-0.25", "--in", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("move started as #1"));
  const auto& h = stopped_handler();
  ASSERT_EQ(h.moves.size(), 1u);
  ASSERT_EQ(h.moves[0].joints.size(), 2u);
  EXPECT_EQ(h.moves[0].joints[1].joint, 1u);
  EXPECT_DOUBLE_EQ(h.moves[0].joints[1].target_rad, -0.25);
  EXPECT_DOUBLE_EQ(h.moves[0].joints[1].duration_s, 2.0);
}

TEST_F(Jointctl, ARefusalExitsNonZeroWithTheDaemonsMessage) {
  ASSERT_EQ(run({"move", "--trajectory", "wave"}).code, 0);
  const Outcome busy = run({"move", "--trajectory", "wave"});
  EXPECT_EQ(busy.code, ctl::kExitRefused);
  EXPECT_THAT(busy.err, HasSubstr("jointctl move: busy: a move is running"));
  const Outcome bad = run({"move", "--joint", "0", "--to", "500", "--in", "1"});
  EXPECT_EQ(bad.code, ctl::kExitRefused);
  EXPECT_THAT(bad.err, HasSubstr("bad_field: 'joints[0].target_rad' is 500"));
}

TEST_F(Jointctl, UsageErrorsAreCaughtBeforeConnecting) {
  EXPECT_EQ(run({"move", "--joint", "0", "--to", "1"}).code, ctl::kExitUsage);
  EXPECT_EQ(run({"move"}).code, ctl::kExitUsage);
  EXPECT_EQ(run({"dance"}).code, ctl::kExitUsage);
  EXPECT_TRUE(stopped_handler().calls.empty());
}

TEST_F(Jointctl, WatchPrintsOneLinePerRefreshUntilDone) {
  const Outcome r = run({"watch", "--count", "3"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
  EXPECT_THAT(r.out, HasSubstr("holding | move none | shoulder +0.500 rad"));
  interrupted_ = true;  // Ctrl-C before the first refresh: a clean exit
  EXPECT_EQ(run({"watch"}).code, 0);
}

TEST(JointctlErrors, ADaemonThatIsNotRunningOrNotPermittedIsNamed) {
  std::atomic<bool> no{false};
  std::ostringstream out, err;
  const std::string path = test::unique_socket_path();
  const char* argv[] = {"jointctl", "--socket", path.c_str(), "status"};
  EXPECT_EQ(ctl::run_jointctl(4, argv, out, err, false, no), ctl::kExitUnreachable);
  EXPECT_EQ(err.str(), "jointctl: jointd is not running: no socket at " + path + "\n");
  // Root passes every permission check, so EACCES cannot be provoked here: its message directly.
  EXPECT_EQ(service::connect_error_message(EACCES, "/run/jointd/control.sock"),
            "permission denied on /run/jointd/control.sock: add your user to group jointd");
  EXPECT_THAT(service::connect_error_message(ECONNREFUSED, "/x"), HasSubstr("jointd is not running"));
}

}  // namespace
}  // namespace jointd
