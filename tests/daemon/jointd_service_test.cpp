// jointd in service mode as a process, over its real control socket (docs/operating.md): status,
// a move and its completion within tolerance, a queued move, stop, estop and fault-reset, an
// injected fault (a following error) and its reset, two clients at once, a bad request.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/run_process.hpp"
#include "service/control_client.hpp"
#include "support/sim_config_text.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;
using service::ControlClient;
using ::testing::HasSubstr;

// One socket per jointd started: a killed one may leave its file behind.
int instance = 0;
std::string socket_path() {
  return "/tmp/jointd-svc-test-" + std::to_string(::getpid()) + "-" + std::to_string(instance) + ".sock";
}

// `extra`: more top-level keys, each line ending in a newline.
std::string service_config(const std::string& limits, const std::string& plant,
                           const std::string& socket = socket_path(), const std::string& extra = "") {
  return test::sim_config_text("service", {.realtime_policy = "ignore"}, extra + R"(compensation: {delay_ticks: 1}
faults: {controlled_stop_s: 0.2, max_enable_wait_s: 10}  # a released arm swings for seconds before a fault-reset may enable it
service:
  socket_path: )" + socket + R"(
  move_while_moving: queue
  trajectories:
    - name: up
      joints: [{joint: shoulder, moves: [{target_rad: 0.8, duration_s: 0.8, start_delay_s: 0.0}]}]
    - name: out
      joints: [{joint: shoulder, moves: [{target_rad: 1.0, duration_s: 0.5, start_delay_s: 0.0, dwell_s: 1.0}]}]
    - name: back
      joints: [{joint: shoulder, moves: [{target_rad: 0.0, duration_s: 0.5, start_delay_s: 0.0, dwell_s: 1.0}]}]
)",
                               R"(  - name: shoulder
    plant: )" + plant + R"(
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: )" + limits + "\n");
}

struct Service {
  explicit Service(const std::string& limits = "{max_torque_nm: 20.0, min_position_rad: -1.0, max_position_rad: 1.2}",
                   const std::string& plant = "{inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}",
                   const std::string& extra = "")
      : config("service.yaml", (++instance, service_config(limits, plant, socket_path(), extra))),
        jointd(JOINTD_EXE, {"--config", config.path()}) {
    for (int i = 0; i < 500 && ::access(socket_path().c_str(), F_OK) != 0; ++i) std::this_thread::sleep_for(10ms);
  }
  // A client, once jointd listens (its socket file appears at bind, before listen).
  ControlClient client() {
    for (int i = 0;; ++i) {
      try {
        return ControlClient(socket_path());
      } catch (const service::ClientError&) {
        if (i == 500) throw;
        std::this_thread::sleep_for(10ms);
      }
    }
  }
  // Polls status until `state`, up to `within`.
  nlohmann::json wait_for(ControlClient& c, const std::string& state, std::chrono::milliseconds within = 5s) {
    nlohmann::json s;
    const auto until = std::chrono::steady_clock::now() + within;
    do {
      s = c.request(service::StatusCommand{});
      if (s["state"] == state) return s;
      std::this_thread::sleep_for(100ms);  // 10 Hz, as jointctl watch: within the rate limit
    } while (std::chrono::steady_clock::now() < until);
    return s;
  }
  test::TempFile config;
  test::ChildProcess jointd;
};

service::MoveCommand inline_move(double to_rad, double in_s) {
  service::MoveCommand m;
  m.joints.push_back({0, to_rad, in_s});
  return m;
}

TEST(JointdService, HoldsThenMovesAndReachesTheTarget) {
  Service svc;
  ControlClient c = svc.client();
  nlohmann::json s = svc.wait_for(c, "holding");
  ASSERT_EQ(s["state"], "holding") << svc.jointd.err();
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), 0.0, 1e-6);
  const nlohmann::json m = c.request(inline_move(0.5, 0.5));
  ASSERT_TRUE(m["ok"]) << m.dump();
  EXPECT_EQ(m["queued"], false);
  EXPECT_EQ(svc.wait_for(c, "moving", 1s)["state"], "moving");
  const nlohmann::json st = c.request(service::StatsCommand{});
  EXPECT_EQ(st["end"], "running") << st.dump();  // not "completed": the run goes on
  EXPECT_EQ(st["fault"], nullptr);
  // The run's trajectory holds (each move has its own θ_max): no percent error, not a wrong 0.
  EXPECT_TRUE(st["percent_error"].is_null()) << st.dump();
  EXPECT_THAT(st.value("percent_error_null_because", ""), HasSubstr("service mode"));
  EXPECT_TRUE(st["joints"][0]["percent_error"].is_null()) << st.dump();
  s = svc.wait_for(c, "holding");
  // The compensated controller tracks to ~1e-6 rad: the target is reached to far better than 1e-3.
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), 0.5, 1e-3);
  svc.jointd.signal(SIGTERM);
  EXPECT_EQ(svc.jointd.wait(), 0) << svc.jointd.err();
}

TEST(JointdService, FollowsATrajectoryOfWaypointsAndRefusesOneBeyondALimit) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding") << svc.jointd.err();
  service::TrajectoryCommand path{{"shoulder"}, {{0.0, {0.0}, {}}, {0.5, {0.3}, {}}, {1.0, {0.6}, {0.0}}}};
  const nlohmann::json m = c.request(path);
  ASSERT_TRUE(m["ok"]) << m.dump();
  EXPECT_EQ(m["queued"], false);
  EXPECT_NEAR(m["duration_s"].get<double>(), 1.001, 1e-9);
  EXPECT_EQ(svc.wait_for(c, "moving", 1s)["state"], "moving");
  const nlohmann::json s = svc.wait_for(c, "holding");
  EXPECT_NEAR(s["joints"][0]["desired_rad"].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), 0.6, 1e-3);
  // From 0.6 rad: a waypoint above max_position_rad 1.2.
  const nlohmann::json refused = c.request(service::TrajectoryCommand{{}, {{0.0, {0.6}, {}}, {1.0, {1.3}, {}}}});
  EXPECT_EQ(refused["error"], "rejected") << refused.dump();
  EXPECT_EQ(refused["message"],
            "waypoint 1 (t_s 1): joint shoulder: positions_rad[0] 1.3 is above "
            "limits.max_position_rad 1.2; allowed: positions within [-1, 1.2]");
  svc.jointd.signal(SIGTERM);
  EXPECT_EQ(svc.jointd.wait(), 0) << svc.jointd.err();
}

TEST(JointdService, QueuesANamedMoveBehindTheCurrentOneAndAnswersTwoClients) {
  Service svc;
  ControlClient a = svc.client(), b = svc.client();
  ASSERT_EQ(svc.wait_for(a, "holding")["state"], "holding");
  ASSERT_TRUE(a.request(inline_move(-0.3, 0.4))["ok"]);
  service::MoveCommand up;
  up.trajectory = "up";
  const nlohmann::json q = b.request(up);
  ASSERT_TRUE(q["ok"]) << q.dump();
  EXPECT_EQ(q["queued"], true);
  EXPECT_EQ(b.request(service::StatusCommand{})["move"]["queued"], 1);
  // The queued move starts when the first is done.
  nlohmann::json s;
  for (int i = 0; i < 30; ++i, std::this_thread::sleep_for(100ms)) {
    s = a.request(service::StatusCommand{});
    if (s["move"].is_object() && s["move"]["move_id"] == q["move_id"]) break;
  }
  EXPECT_EQ(s["move"]["trajectory"], "up") << s.dump();
  s = svc.wait_for(a, "holding");
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), 0.8, 1e-3);
}

// Learning across repetitions (docs/operating.md): the plant's inertia is 1.2 and the model's 1.0,
// as in config/adaptive.yaml's learning scenario (where jointsim's E_max per repetition is 5.4e-2,
// 3.7e-3, 4.8e-4, 4.8e-5 rad). Each completed run of `out` (and of `back`) teaches the correction
// of its next run; status lists E_max per repetition, and it falls (seen here, the same in every
// run: 5.35e-2, 7.74e-3, 8.57e-4, 2.28e-4 rad: the PD's slow pole, 1.1 rad/s, leaves each run
// starting a little off rest after a dwell of 1 s, where jointsim's repetitions start at rest).
TEST(JointdService, LearningAcrossRepetitionsOfANamedTrajectoryLowersItsEMax) {
  Service svc("{max_torque_nm: 40.0, min_position_rad: -1.0, max_position_rad: 1.2}",
              "{inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}",
              "learning: {repetitions: 4, learning_gain: 1.0, q_filter_cutoff_hz: 50.0, max_correction_nm: 10.0}\n");
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding") << svc.jointd.err();
  EXPECT_EQ(c.request(service::StatusCommand{})["learning"], nlohmann::json::array());  // on, nothing run yet
  service::MoveCommand out, back;
  out.trajectory = "out";
  back.trajectory = "back";
  auto learned = [](const nlohmann::json& status, const std::string& name) {
    for (const nlohmann::json& t : status["learning"])
      if (t["trajectory"] == name) return t;
    return nlohmann::json{{"repetitions", 0}};
  };
  // Each run is queued while the one before it runs, as soon as the run of its own trajectory
  // before it has been learned from: every run then starts in the tick the one before it ends, so
  // the runs, and their errors, do not depend on when this test asks.
  nlohmann::json s;
  auto wait_learned = [&](const std::string& name, int repetitions) {
    const auto until = std::chrono::steady_clock::now() + 15s;
    do {
      s = c.request(service::StatusCommand{});
      if (learned(s, name)["repetitions"] >= repetitions) return true;
      std::this_thread::sleep_for(100ms);  // jointd answers up to 20 requests a second
    } while (std::chrono::steady_clock::now() < until);
    return false;
  };
  for (int rep = 1; rep <= 4; ++rep) {
    for (const service::MoveCommand* m : {&out, &back}) {
      ASSERT_TRUE(wait_learned(m->trajectory, rep - 1)) << s.dump() << svc.jointd.err();
      const nlohmann::json r = c.request(*m);
      ASSERT_TRUE(r["ok"]) << r.dump();
    }
  }
  ASSERT_TRUE(wait_learned("back", 4)) << s.dump() << svc.jointd.err();
  const nlohmann::json t = learned(s, "out");
  EXPECT_EQ(t["repetitions"], 4);
  EXPECT_EQ(t["learning"], false);  // repetition 4 of 4: the correction stays as learned
  const std::vector<double> e_max = t["joints"][0]["e_max_rad"].get<std::vector<double>>();
  ASSERT_EQ(e_max.size(), 4u) << t.dump();
  EXPECT_GT(e_max[0], 1e-2);  // the model error, uncorrected
  for (std::size_t i = 1; i < e_max.size(); ++i) EXPECT_LT(e_max[i], 0.5 * e_max[i - 1]) << "repetition " << i + 1;
  EXPECT_LT(e_max[3], 1e-2 * e_max[0]);
  EXPECT_EQ(t["joints"][0]["last_e_max_rad"], e_max[3]);
  EXPECT_THAT(svc.jointd.err(), HasSubstr("learning: trajectory 'out' repetition 4: E_max shoulder"));
  svc.jointd.signal(SIGTERM);
  EXPECT_EQ(svc.jointd.wait(), 0) << svc.jointd.err();
}

TEST(JointdService, RefusesMovesBeyondTheLimitsOrTheTorque) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  nlohmann::json r = c.request(inline_move(1.4, 1.0));  // above max_position_rad 1.2
  EXPECT_EQ(r["ok"], false);
  EXPECT_EQ(r["error"], "rejected");
  EXPECT_THAT(r["message"].get<std::string>(), HasSubstr("soft limits"));
  r = c.request(inline_move(1.0, 0.05));  // 1 rad in 50 ms needs far more than 20 N·m
  EXPECT_EQ(r["error"], "rejected");
  EXPECT_THAT(r["message"].get<std::string>(), HasSubstr("N·m"));
  service::MoveCommand unknown;
  unknown.trajectory = "nowhere";
  EXPECT_EQ(c.request(unknown)["error"], "rejected");
  EXPECT_EQ(c.request(service::StatusCommand{})["state"], "holding");  // nothing moved
}

TEST(JointdService, StopDuringAMoveHoldsAndEstopFaultsUntilReset) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  ASSERT_TRUE(c.request(inline_move(1.0, 1.0))["ok"]);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(c.request(service::StopCommand{})["state"], "stopping");
  nlohmann::json s = svc.wait_for(c, "holding");
  const double held = s["joints"][0]["position_rad"].get<double>();
  EXPECT_GT(held, 0.0);
  EXPECT_LT(held, 1.0);  // stopped short of the target
  const nlohmann::json e = c.request(service::EstopCommand{});
  EXPECT_EQ(e["state"], "faulted");
  EXPECT_EQ(e["reaction"], "quick_stop");
  s = svc.wait_for(c, "faulted");
  EXPECT_EQ(s["fault"]["kind"], "emergency_stop");
  EXPECT_EQ(c.request(inline_move(0.0, 1.0))["error"], "not_permitted");
  EXPECT_TRUE(c.request(service::FaultResetCommand{})["ok"]);
  EXPECT_EQ(svc.wait_for(c, "holding", 15s)["state"], "holding");  // once the released arm is at rest
  EXPECT_TRUE(c.request(inline_move(0.0, 1.0))["ok"]);             // moves again
}

// After `stop`, status says stopping until the desired trajectory is at rest
// (no phantom `moving`), then holding — with the joint at rest, not still swinging back to an
// older θ_d.
TEST(JointdService, StopReportsStoppingUntilAtRestThenHoldingAndNeverAPhantomMove) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding") << svc.jointd.err();
  ASSERT_TRUE(c.request(inline_move(1.0, 1.0))["ok"]);
  std::this_thread::sleep_for(450ms);  // near the peak velocity, 2 rad/s
  EXPECT_EQ(c.request(service::StopCommand{})["state"], "stopping");
  nlohmann::json s = c.request(service::StatusCommand{});
  EXPECT_EQ(s["state"], "stopping") << s.dump();
  std::vector<std::string> states{s["state"].get<std::string>()};
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (s["state"] != "holding" && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(60ms);
    s = c.request(service::StatusCommand{});
    states.push_back(s["state"].get<std::string>());
    EXPECT_NE(s["state"], "moving") << s.dump();
  }
  ASSERT_EQ(s["state"], "holding") << ::testing::PrintToString(states);
  EXPECT_LT(std::abs(s["joints"][0]["velocity_rad_s"].get<double>()), 0.02) << s.dump();
  const double held = s["joints"][0]["position_rad"].get<double>();
  EXPECT_GT(held, 0.05);  // on its way (a loaded machine's overruns delay the move, not jump it)
  EXPECT_LT(held, 1.0);
  std::this_thread::sleep_for(500ms);
  s = c.request(service::StatusCommand{});
  EXPECT_EQ(s["state"], "holding");
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), held, 1e-3);  // it was at rest
}

// A queued move is checked from where it will start (the end of the move before
// it), not from where the joint is when it is queued: one that fits from here but not from there
// is refused at once, instead of being accepted and then silently dropped.
TEST(JointdService, AQueuedMoveIsCheckedFromWhereItWillStart) {
  Service svc("{max_torque_nm: 30.0, min_position_rad: -1.0, max_position_rad: 1.2}");
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding") << svc.jointd.err();
  ASSERT_TRUE(c.request(inline_move(1.0, 1.0))["ok"]);
  // 0.3 rad in 0.3 s needs ~23 N·m from 0 rad, but 0.7 rad in 0.3 s (~50 N·m) from 1.0 rad.
  const nlohmann::json q = c.request(inline_move(0.3, 0.3));
  EXPECT_EQ(q["ok"], false) << q.dump();
  EXPECT_EQ(q["error"], "rejected") << q.dump();
  EXPECT_THAT(q.value("message", ""), HasSubstr("where the move before it ends"));
  const nlohmann::json s = svc.wait_for(c, "holding");
  EXPECT_NEAR(s["joints"][0]["position_rad"].get<double>(), 1.0, 1e-3);
  EXPECT_TRUE(s["refused"].is_null());
}

// fault-reset's reply says what status then says: `resetting` until the drives are enabled again
// and the loop runs, then `holding` — never `faulted` after the reset was accepted. With no fault
// left, a second fault-reset is refused, also right after the reset (when the snapshot still
// showed the old fault).
TEST(JointdService, TheFaultResetReplyAndEveryStatusAfterItAgreeAndASecondResetIsRefused) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding") << svc.jointd.err();
  ASSERT_EQ(c.request(service::EstopCommand{})["state"], "faulted");
  for (int i = 0; i < 50 && c.request(service::StatusCommand{})["loop"]["running"] == true; ++i)
    std::this_thread::sleep_for(50ms);  // halted: the main thread waits for a fault-reset
  const nlohmann::json r = c.request(service::FaultResetCommand{});
  ASSERT_TRUE(r["ok"]) << r.dump();
  EXPECT_EQ(r["state"], "resetting");
  std::vector<std::string> states;
  nlohmann::json s;
  const auto until = std::chrono::steady_clock::now() + 5s;
  do {
    s = c.request(service::StatusCommand{});
    states.push_back(s["state"].get<std::string>());
    if (s["state"] == "holding") break;
    std::this_thread::sleep_for(50ms);
  } while (std::chrono::steady_clock::now() < until);
  ASSERT_EQ(s["state"], "holding") << ::testing::PrintToString(states);
  for (const std::string& state : states) EXPECT_TRUE(state == "resetting" || state == "holding") << state;
  EXPECT_EQ(s["fault"], nullptr);
  const nlohmann::json again = c.request(service::FaultResetCommand{});
  EXPECT_EQ(again["error"], "not_permitted") << again.dump();
  EXPECT_EQ(c.request(service::StatusCommand{})["state"], "holding");
}

// While a fault's controlled stop runs, status names the fault at the tick it was detected, not
// at the tick the status is read.
TEST(JointdService, DuringAFaultsStopStatusGivesTheFaultsOwnTick) {
  Service svc("{max_torque_nm: 20.0, max_following_error_rad: 0.01}",
              "{inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 3.0}");
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  ASSERT_TRUE(c.request(inline_move(0.5, 1.0))["ok"]) << svc.jointd.err();
  std::vector<nlohmann::json> faults;
  nlohmann::json s;
  const auto until = std::chrono::steady_clock::now() + 6s;
  do {
    s = c.request(service::StatusCommand{});
    if (s["fault"].is_object()) faults.push_back(s["fault"]);
    std::this_thread::sleep_for(45ms);  // within the rate limit of 20 requests/s
  } while (s["state"] != "faulted" && std::chrono::steady_clock::now() < until);
  ASSERT_EQ(s["state"], "faulted") << svc.jointd.err();
  ASSERT_GE(faults.size(), 2u);  // seen during the stop (0.2 s) and after it
  const std::uint64_t tick = faults.back()["tick"].get<std::uint64_t>();
  for (const nlohmann::json& f : faults) {
    EXPECT_EQ(f["kind"], "following_error");
    EXPECT_EQ(f["tick"], tick) << f.dump();
    EXPECT_THAT(f["message"].get<std::string>(), HasSubstr("at tick " + std::to_string(tick))) << f.dump();
  }
}

TEST(JointdService, AnInjectedFollowingErrorFaultsAndIsReset) {
  // The arm is not what the model says: three times its gravity torque. Holding at 0 rad is
  // fine (no gravity there); moving up, the PD falls behind by more than the 0.01 rad allowed.
  Service svc("{max_torque_nm: 20.0, max_following_error_rad: 0.01}",
              "{inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 3.0}");
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  ASSERT_TRUE(c.request(inline_move(0.5, 1.0))["ok"]) << svc.jointd.err();
  const nlohmann::json s = svc.wait_for(c, "faulted", 6s);
  ASSERT_EQ(s["state"], "faulted") << svc.jointd.err();
  EXPECT_EQ(s["fault"]["kind"], "following_error");
  EXPECT_EQ(s["fault"]["joint"], "shoulder");
  // Stats says the run is faulted, and its counters are live, not frozen.
  const nlohmann::json st = c.request(service::StatsCommand{});
  EXPECT_THAT(st.value("end", ""), HasSubstr("faulted: following_error on joint shoulder")) << st.dump();
  EXPECT_EQ(st["fault"]["kind"], "following_error");
  EXPECT_EQ(st["wake_latency_us"]["count"], st["cycles"]);
  EXPECT_EQ(s["loop"]["running"], false);
  EXPECT_TRUE(c.request(service::FaultResetCommand{})["ok"]);
  EXPECT_EQ(svc.wait_for(c, "holding", 15s)["state"], "holding");  // once the released arm is at rest
  svc.jointd.signal(SIGTERM);
  EXPECT_EQ(svc.jointd.wait(), 0) << svc.jointd.err();
}

TEST(JointdService, AFaultResetWhileTheArmStillMovesIsRefusedNamingItsVelocity) {
  // No gravity, no damping in the plant: released by the estop mid-move, the arm coasts on for
  // ever, and status shows it moving; the reset waits faults.max_enable_wait_s (10 s), then refuses.
  Service svc("{max_torque_nm: 20.0}", "{inertia_kgm2: 1.0, damping_nms: 0.0, gravity_torque_nm: 0.0}");
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  ASSERT_TRUE(c.request(inline_move(1.0, 1.0))["ok"]);
  std::this_thread::sleep_for(400ms);
  EXPECT_EQ(c.request(service::EstopCommand{})["state"], "faulted");
  const nlohmann::json s = svc.wait_for(c, "faulted");
  EXPECT_GT(std::abs(s["joints"][0]["velocity_rad_s"].get<double>()), 0.1) << s.dump();
  c.request(service::FaultResetCommand{});
  std::this_thread::sleep_for(11s);
  EXPECT_EQ(c.request(service::StatusCommand{})["state"], "faulted");
  svc.jointd.signal(SIGTERM);
  svc.jointd.wait();
  EXPECT_THAT(svc.jointd.err(), HasSubstr("fault-reset refused: joint shoulder is still moving at "));
  EXPECT_THAT(svc.jointd.err(), HasSubstr("not enabling a moving joint"));
}

// A control socket that cannot be served is a start-up failure after the loop
// thread exists; jointd must release that thread, say why, and exit 1, never wait for ever.
void expect_startup_failure_within_bounds(const std::string& socket, const std::string& why) {
  const test::TempFile config(
      "unservable.yaml",
      service_config("{max_torque_nm: 20.0}", "{inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}", socket));
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path()});
  const std::optional<int> code = jointd.wait_for(10s);
  if (!code) {
    jointd.signal(SIGTERM);  // the old hang ignored this too: the destructor's SIGKILL ends it
    EXPECT_EQ(jointd.wait_for(2s), std::nullopt) << "jointd ignored the failure but obeyed SIGTERM";
    FAIL() << "jointd did not exit within 10 s; stderr:\n" << jointd.err();
  }
  EXPECT_EQ(*code, 1) << jointd.err();
  EXPECT_THAT(jointd.err(), HasSubstr(why));
}

TEST(JointdService, ExitsWithTheErrorWhenTheSocketDirectoryDoesNotExist) {
  expect_startup_failure_within_bounds("/tmp/jointd-no-such-dir-" + std::to_string(::getpid()) + "/control.sock",
                                       "does not exist");
}

TEST(JointdService, ExitsWithTheErrorWhenAnotherJointdServesTheSocket) {
  Service first;
  ControlClient c = first.client();
  ASSERT_EQ(first.wait_for(c, "holding")["state"], "holding") << first.jointd.err();
  expect_startup_failure_within_bounds(socket_path(), "another process answers on");
  EXPECT_EQ(c.request(service::StatusCommand{})["state"], "holding");  // the first one serves on
}

TEST(JointdService, ABadRequestGetsAnErrorAndTheServiceGoesOn) {
  Service svc;
  ControlClient c = svc.client();
  ASSERT_EQ(svc.wait_for(c, "holding")["state"], "holding");
  c.send_raw("{not json\n");
  EXPECT_EQ(c.read_reply(2s)["error"], "bad_json");
  c.send_raw("{\"id\": 7, \"cmd\": \"fly\"}\n");
  const nlohmann::json r = c.read_reply(2s);
  EXPECT_EQ(r["id"], 7);
  EXPECT_EQ(r["error"], "unknown_command");
  EXPECT_EQ(c.request(service::StatusCommand{})["state"], "holding");
}

}  // namespace
}  // namespace jointd
