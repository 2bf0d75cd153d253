#include "ctl/jointctl.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "service/control_client.hpp"
#include "service/server_fixture.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

struct Outcome {
  int code;
  std::string out, err;
};

// jointctl against a server serving on its own thread (real clock; no test here waits on it).
class Jointctl : public ::testing::Test {
 protected:
  Jointctl()
      : settings_(test::test_settings()),
        server_(settings_, handler_),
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

TEST_F(Jointctl, DrivesPrintsEachDrivesStateAndCounters) {
  const Outcome r = run({"drives"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "drives  joint            bus      node  state                  statusword mode  err  last EMCY\n"
            "        shoulder         can0        1  operation enabled          0x10B7   10 0x81  0x8110 CAN overrun "
            "(objects lost), 3.2 s ago\n"
            "        answers missed 0, late 1, duplicate 0, long 0, short 0, malformed 0; EMCYs 1, warnings 1; kernel "
            "drops 0; latency ms enabling 0.412, last 0.301, max 0.533\n"
            "        elbow            can0        2  switch on disabled         0x0250    0 0x00  none\n"
            "        answers missed 3, late 0, duplicate 2, long 0, short 0, malformed 0; EMCYs 0, warnings 0; kernel "
            "drops 5; latency ms enabling 0.000, last 0.000, max 0.000\n");
}

// --json: the drives alone, in the shape of status's `drives` field, nothing else of status.
TEST_F(Jointctl, DrivesJsonPrintsTheDrivesFieldAlone) {
  const Outcome r = run({"--json", "drives"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, json::parse(test::FakeCommandHandler::kDrives).dump() + "\n");
}

TEST(JointctlText, DrivesWithoutDrivesSaysSo) {
  std::ostringstream out;
  ctl::print_drives(out, {{"state", "holding"}, {"drives", json::array()}});
  EXPECT_EQ(out.str(), "drives  none (the in-process plant: backend sim)\n");
}

TEST_F(Jointctl, JsonPrintsTheRawReply) {
  const Outcome r = run({"--json", "stats"});
  EXPECT_EQ(r.code, 0);
  const json reply = json::parse(r.out);
  EXPECT_EQ(reply["id"], 1);
  EXPECT_EQ(reply["cycles"], 1234);
}

TEST_F(Jointctl, MoveSendsOneTargetPerJoint) {
  const Outcome r =
      run({"move", "--joint", "0", "--to", "0.5", "--in", "1.0", "--joint", "1", "--to", "-0.25", "--in", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("move started as #1"));
  const auto& h = stopped_handler();
  ASSERT_EQ(h.moves.size(), 1u);
  ASSERT_EQ(h.moves[0].joints.size(), 2u);
  EXPECT_EQ(h.moves[0].joints[1].joint, 1u);
  EXPECT_DOUBLE_EQ(h.moves[0].joints[1].target_rad, -0.25);
  EXPECT_DOUBLE_EQ(h.moves[0].joints[1].duration_s, 2.0);
}

TEST_F(Jointctl, TrajectorySendsTheWaypointsOfAJsonFile) {
  const test::TempFile yaml("named.json",
                            R"({"joint_names": ["elbow"], "waypoints": [{"t_s": 0, "positions_rad": [0.0]},
                                {"t_s": 1.5, "positions_rad": [0.4], "velocities_rad_s": [0]}]})");
  const test::TempFile json_file(
      "path.json", R"({"waypoints": [{"t_s": 0, "positions_rad": [0, 0]}, {"t_s": 2, "positions_rad": [1, 2]}]})");
  const Outcome a = run({"trajectory", yaml.path()});
  EXPECT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("trajectory started as #1, 1.500 s"));
  EXPECT_EQ(run({"trajectory", json_file.path()}).code, 0);
  const auto& h = stopped_handler();
  ASSERT_EQ(h.trajectories.size(), 2u);
  EXPECT_EQ(h.trajectories[0].joint_names, (std::vector<std::string>{"elbow"}));
  EXPECT_EQ(h.trajectories[0].waypoints[1].t_s, 1.5);
  EXPECT_EQ(h.trajectories[0].waypoints[1].positions_rad, (std::vector<double>{0.4}));
  EXPECT_EQ(h.trajectories[0].waypoints[1].velocities_rad_s, (std::vector<double>{0.0}));
  EXPECT_TRUE(h.trajectories[1].joint_names.empty());
  EXPECT_EQ(h.trajectories[1].waypoints[1].positions_rad, (std::vector<double>{1.0, 2.0}));
}

TEST_F(Jointctl, ABadTrajectoryFileIsAUsageErrorNamingTheField) {
  const test::TempFile bad("bad.json",
                           R"({"waypoints": [{"t_s": 0, "positions_rad": [0]}, {"t_s": 1, "positions": [1]}]})");
  const Outcome r = run({"trajectory", bad.path()});
  EXPECT_EQ(r.code, ctl::kExitUsage);
  EXPECT_THAT(r.err, HasSubstr("jointctl trajectory: " + bad.path() +
                               ": unknown field 'waypoints[1].positions' for a waypoint; allowed: t_s, positions_rad, "
                               "velocities_rad_s"));
  const Outcome missing = run({"trajectory", "/nonexistent/path.yaml"});
  EXPECT_EQ(missing.code, ctl::kExitUsage);
  EXPECT_THAT(missing.err, HasSubstr("/nonexistent/path.yaml: cannot open the file"));
  const test::TempFile yaml("path.yaml", "waypoints:\n  - {t_s: 0, positions_rad: [0]}\n");
  EXPECT_THAT(run({"trajectory", yaml.path()}).err, HasSubstr(yaml.path() + ": not valid JSON"));
  EXPECT_TRUE(stopped_handler().calls.empty());
}

TEST_F(Jointctl, ARefusalExitsNonZeroWithTheDaemonsMessage) {
  ASSERT_EQ(run({"move", "--trajectory", "wave"}).code, 0);
  const Outcome busy = run({"move", "--trajectory", "wave"});
  EXPECT_EQ(busy.code, ctl::kExitRefused);
  EXPECT_THAT(busy.err, HasSubstr("jointctl move: busy: a move is running"));
  // What only the daemon knows (how many joints it has) is its to refuse; --to 500 no longer
  // reaches it (BadJointsAnglesAndDurationsAreRefusedBeforeAnythingIsSent).
  const Outcome bad = run({"move", "--joint", "5", "--to", "0.5", "--in", "1"});
  EXPECT_EQ(bad.code, ctl::kExitRefused);
  EXPECT_THAT(bad.err, HasSubstr("jointctl move: rejected: joints[0].joint: allowed: 0 to 1"));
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

// A pipe (or a file) is fully buffered: each refresh's line must reach it while watch runs, not
// when it exits.
TEST_F(Jointctl, WatchIntoAPipeDeliversEachLineAsItIsMade) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  std::ofstream pipe_out("/proc/self/fd/" + std::to_string(fds[1]));  // a buffered stream, as stdout on a pipe
  ASSERT_TRUE(pipe_out.is_open());
  std::ostringstream err;
  std::jthread watcher([&] {
    const std::vector<std::string> args{"jointctl", "--socket", settings_.socket_path, "watch"};
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    ctl::run_jointctl(static_cast<int>(argv.size()), argv.data(), pipe_out, err, false, interrupted_);
  });
  std::string got;
  pollfd p{fds[0], POLLIN, 0};
  while (std::count(got.begin(), got.end(), '\n') < 2 && poll(&p, 1, 2000) == 1) {
    char buf[256];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  interrupted_ = true;  // only now may watch exit
  watcher.join();
  close(fds[0]);
  close(fds[1]);
  EXPECT_GE(std::count(got.begin(), got.end(), '\n'), 2) << "while watch ran, the pipe got: '" << got << "'";
  EXPECT_THAT(got, HasSubstr("holding | move none"));
}

// fault-reset's reply is `resetting` (the reset runs after it): jointctl waits for the outcome and
// prints the state status then reports; a second one, with no fault left, is refused.
TEST_F(Jointctl, FaultResetWaitsForTheResetAndPrintsTheStateItEndsIn) {
  ASSERT_EQ(run({"estop"}).code, 0);
  const Outcome r = run({"fault-reset"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "fault reset: state holding\n");
  const Outcome again = run({"fault-reset"});
  EXPECT_EQ(again.code, 1);
  EXPECT_THAT(again.err, HasSubstr("not_permitted"));
  EXPECT_THAT(stopped_handler().calls,
              ::testing::ElementsAre("estop", "fault-reset", "status", "status", "status", "fault-reset"));
}

TEST_F(Jointctl, TheSocketMayFollowTheCommandOrComeFromTheEnvironment) {
  std::vector<const char*> argv = {"jointctl", "status", "--socket", settings_.socket_path.c_str()};
  std::ostringstream out, err;
  EXPECT_EQ(ctl::run_jointctl(static_cast<int>(argv.size()), argv.data(), out, err, false, interrupted_), 0)
      << err.str();
  EXPECT_THAT(out.str(), HasSubstr("state   holding"));

  ::setenv("JOINTD_SOCKET", settings_.socket_path.c_str(), 1);
  std::vector<const char*> bare = {"jointctl", "status"};
  std::ostringstream out2, err2;
  const int code = ctl::run_jointctl(static_cast<int>(bare.size()), bare.data(), out2, err2, false, interrupted_);
  ::unsetenv("JOINTD_SOCKET");
  EXPECT_EQ(code, 0) << err2.str();
  EXPECT_THAT(out2.str(), HasSubstr("shoulder"));
}

TEST_F(Jointctl, BadJointsAnglesAndDurationsAreRefusedBeforeAnythingIsSent) {
  const Outcome negative = run({"move", "--joint", "-1", "--to", "0.5", "--in", "1"});
  EXPECT_EQ(negative.code, ctl::kExitUsage);
  EXPECT_THAT(negative.err, HasSubstr("--joint -1: allowed: a joint index 0 to 7 or a joint name"));
  EXPECT_THAT(negative.err, Not(HasSubstr("18446744073709551615")));
  const Outcome huge = run({"move", "--joint", "18446744073709551615", "--to", "0.5", "--in", "1"});
  EXPECT_EQ(huge.code, ctl::kExitUsage);
  EXPECT_THAT(huge.err, HasSubstr("allowed: a joint index 0 to 7"));
  const Outcome nan = run({"move", "--joint", "0", "--to", "nan", "--in", "1"});
  EXPECT_EQ(nan.code, ctl::kExitUsage);
  EXPECT_THAT(nan.err, HasSubstr("--to nan: allowed: a finite angle"));
  EXPECT_EQ(run({"move", "--joint", "0", "--to", "0.5", "--in", "inf"}).code, ctl::kExitUsage);
  EXPECT_EQ(run({"move", "--joint", "0", "--to", "0.5", "--in", "0"}).code, ctl::kExitUsage);
  EXPECT_EQ(run({"move", "--joint", "0", "--to", "500", "--in", "1"}).code, ctl::kExitUsage);
  EXPECT_EQ(run({"move", "--joint", "0", "--to", "1", "--in", "1", "--joint", "0", "--to", "2", "--in", "1"}).code,
            ctl::kExitUsage);
  EXPECT_TRUE(stopped_handler().calls.empty());  // nothing reached the daemon
}

TEST_F(Jointctl, AJointMayBeNamed) {
  const Outcome r =
      run({"move", "--joint", "elbow", "--to", "0.1", "--in", "1", "--joint", "shoulder", "--to", "0.2", "--in", "2"});
  EXPECT_EQ(r.code, 0) << r.err;
  const Outcome unknown = run({"move", "--joint", "wrist", "--to", "0.1", "--in", "1"});
  EXPECT_EQ(unknown.code, ctl::kExitUsage);
  EXPECT_THAT(unknown.err, HasSubstr("--joint wrist: no such joint; allowed: an index or one of shoulder, elbow"));
  const auto& h = stopped_handler();
  ASSERT_EQ(h.moves.size(), 1u);
  ASSERT_EQ(h.moves[0].joints.size(), 2u);
  EXPECT_EQ(h.moves[0].joints[0].joint, 1u);
  EXPECT_EQ(h.moves[0].joints[1].joint, 0u);
}

TEST_F(Jointctl, StatsAndEstopPrintTextNotJson) {
  const Outcome stats = run({"stats"});
  EXPECT_EQ(stats.code, 0) << stats.err;
  EXPECT_THAT(stats.out, HasSubstr("1234 cycles, 0 overruns"));
  EXPECT_THAT(stats.out, Not(HasSubstr("{")));
  EXPECT_THAT(stats.out, Not(HasSubstr("\"")));
  const Outcome estop = run({"estop"});
  EXPECT_EQ(estop.code, 0) << estop.err;
  EXPECT_THAT(estop.out, HasSubstr("emergency stop: faulted"));
  EXPECT_THAT(estop.out, Not(HasSubstr("{")));
}

TEST_F(Jointctl, AQueuedMoveSaysWhenItStartsNotADashForItsDuration) {
  test::FakeCommandHandler queueing(MoveWhileMoving::queue);
  ServiceSettings settings = test::test_settings();
  service::ControlServer server(settings, queueing);
  std::jthread thread([&](std::stop_token stop) { server.run(stop); });
  auto move = [&] {
    std::vector<const char*> argv = {"jointctl", "--socket",     settings.socket_path.c_str(),
                                     "move",     "--trajectory", "wave"};
    std::ostringstream out, err;
    EXPECT_EQ(ctl::run_jointctl(static_cast<int>(argv.size()), argv.data(), out, err, false, interrupted_), 0)
        << err.str();
    return out.str();
  };
  EXPECT_EQ(move(), "move started as #1, 1.000 s\n");
  const std::string queued = move();
  EXPECT_THAT(queued, HasSubstr("move queued as #2"));
  EXPECT_THAT(queued, Not(HasSubstr("- s")));
}

TEST_F(Jointctl, AFaultIsNamedOnceInStatusAndShortlyInWatch) {
  ASSERT_EQ(run({"estop"}).code, 0);  // the fake is faulted from now on
  const Outcome status = run({"status"});
  EXPECT_THAT(status.out, HasSubstr("fault   following_error on joint shoulder at tick 4211: quick_stop\n"));
  const Outcome watch = run({"watch", "--count", "1"});
  EXPECT_THAT(watch.out, HasSubstr("faulted | fault following_error shoulder | move none"));
  EXPECT_THAT(watch.out, Not(HasSubstr("tick 4211")));
}

TEST(JointctlText, AFaultWhoseMessageSpellsItsKindIsPrintedOnce) {
  // What jointd says after `estop` (loop/control_loop.cpp describe()): the kind in words.
  EXPECT_EQ(
      ctl::fault_text(
          {{"kind", "emergency_stop"}, {"joint", "shoulder"}, {"message", "emergency stop at tick 3884: quick_stop"}}),
      "emergency stop at tick 3884: quick_stop");
  EXPECT_EQ(ctl::fault_text({{"kind", "drive_fault"}, {"joint", "elbow"}, {"message", "0x2310 over-current"}}),
            "drive_fault on elbow: 0x2310 over-current");
}

TEST(JointctlText, WatchsLineIsCutToTheTerminalsWidth) {
  EXPECT_EQ(ctl::fit_to_width("short", 80), "short");
  const std::string cut = ctl::fit_to_width(std::string(200, 'x'), 80);
  EXPECT_EQ(cut.size(), 79u);
  EXPECT_EQ(cut.back(), '~');
  // θ is two bytes but one column.
  std::string thetas;
  for (int i = 0; i < 100; ++i) thetas += "θ";
  const std::string cut_utf8 = ctl::fit_to_width(thetas, 11);
  EXPECT_EQ(cut_utf8, "θθθθθθθθθ~");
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
