// The service handler's trajectory command against a real loop on the in-process plant: a path
// through waypoints runs to its last waypoint, the joints not named hold, and every bad path is
// rejected naming the waypoint, the joint and the limit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/daemon_config_text.hpp"
#include "support/service_rig.hpp"

namespace jointd {
namespace {

using service::ErrorCode;
using service::TrajectoryCommand;
using ::testing::HasSubstr;

DaemonConfig config() {
  return test::load_daemon_text(test::sim_config_text("service", {.delay_ticks = 0},
                                                      "faults: {controlled_stop_s: 0.05}\n"
                                                      "service: {socket_path: /tmp/unused.sock}\n",
                                                      std::string(test::kShoulder) +
                                                          R"(    limits: {max_velocity_rad_s: 1.5, max_torque_nm: 20}
  - name: elbow
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_position_rad: 0.8}
)"),
                                "trajectory.yaml");
}

struct Service : test::ServiceRig {
  Service() : ServiceRig(config()) {}
  std::string refusal(const TrajectoryCommand& t, ErrorCode code = ErrorCode::rejected) {
    const service::CommandResult r = handler->trajectory(t);
    const service::ProtocolError* e = test::refusal_of(r);
    if (!e) return "accepted";
    EXPECT_EQ(service::to_string(e->code), service::to_string(code)) << e->message;
    return e->message;
  }
};

TEST(ServiceTrajectory, APathRunsToItsLastWaypointAndHolds) {
  Service s;
  s.start();
  s.wait_ticks(100);
  const TrajectoryCommand path{{}, {{0.0, {0.0, 0.0}, {}}, {1.0, {0.5, 0.3}, {}}, {2.0, {0.8, 0.6}, {0.0, 0.0}}}};
  const auto reply = std::get<nlohmann::json>(s.handler->trajectory(path));
  EXPECT_EQ(reply["move_id"], 1);
  EXPECT_EQ(reply["queued"], false);
  EXPECT_NEAR(reply["duration_s"].get<double>(), 2.001, 1e-9);  // ticks 0 … 2000
  s.wait_ticks(200);
  EXPECT_EQ(s.status()["state"], "moving");
  s.wait_ticks(2000);
  const nlohmann::json st = s.status();
  EXPECT_EQ(st["state"], "holding");
  EXPECT_NEAR(st["joints"][0]["desired_rad"].get<double>(), 0.8, 1e-12);
  EXPECT_NEAR(st["joints"][1]["desired_rad"].get<double>(), 0.6, 1e-12);
  EXPECT_NEAR(st["joints"][1]["position_rad"].get<double>(), 0.6, 1e-3);
}

TEST(ServiceTrajectory, TheJointsNotNamedHold) {
  Service s;
  s.start();
  s.wait_ticks(100);
  ASSERT_TRUE(
      std::holds_alternative<nlohmann::json>(s.handler->trajectory({{"elbow"}, {{0.0, {0.0}, {}}, {1.0, {0.4}, {}}}})));
  s.wait_ticks(600);
  const nlohmann::json st = s.status();
  EXPECT_EQ(st["joints"][0]["desired_rad"], 0.0);
  EXPECT_GT(st["joints"][1]["desired_rad"].get<double>(), 0.1);
}

TEST(ServiceTrajectory, ABadPathIsRejectedNamingTheWaypointTheJointAndTheLimit) {
  Service s;
  s.start();
  s.wait_ticks(100);
  EXPECT_EQ(s.refusal({{"wrist"}, {{0.0, {0.0}, {}}, {1.0, {0.4}, {}}}}),
            "joint_names[0] 'wrist' is not a joint of " + s.c.path + "; allowed: shoulder, elbow");
  EXPECT_EQ(s.refusal({{"elbow"}, {{0.0, {0.2}, {}}, {1.0, {0.4}, {}}}}),
            "waypoint 0 (t_s 0): joint elbow: positions_rad[0] 0.2 is not where the joint is (θ_d 0); allowed: "
            "within 0.01 rad of it");
  EXPECT_EQ(s.refusal({{"elbow"}, {{0.0, {0.0}, {}}, {1.0, {0.9}, {}}}}),
            "waypoint 1 (t_s 1): joint elbow: positions_rad[1] 0.9 is above limits.max_position_rad 0.8; allowed: "
            "positions within [-inf, 0.8]");
  EXPECT_THAT(s.refusal({{"shoulder"}, {{0.0, {0.0}, {}}, {0.5, {0.5}, {}}}}),
              HasSubstr("between waypoint 0 (t_s 0) and 1 (t_s 0.5): joint shoulder: |θ̇_d| reaches 1.5"));
  EXPECT_THAT(s.refusal({{}, {{0.0, {0.0, 0.0}, {}}, {0.5, {0.1}, {}}}}, ErrorCode::bad_field),
              HasSubstr("waypoint 1 (t_s 0.5): 1 positions_rad and 0 velocities_rad_s; allowed: 2 of each"));
  EXPECT_THAT(s.refusal({{}, {{0.0, {0.0, 0.0}, {}}, {0.5, {0.1, 0.1}, {}}, {0.2, {0.1, 0.1}, {}}}}),
              HasSubstr("waypoint 2 (t_s 0.2): t_s is not at least one control period"));
  EXPECT_EQ(s.status()["state"], "holding");  // nothing was offered
}

TEST(ServiceTrajectory, ATrajectoryDuringAMoveIsRefusedAsAMoveIs) {
  Service s;
  s.start();
  s.wait_ticks(100);
  ASSERT_TRUE(std::holds_alternative<nlohmann::json>(s.handler->move(service::MoveCommand{"", {{0, 0.2, 1.0}}})));
  EXPECT_THAT(s.refusal({{"elbow"}, {{0.0, {0.0}, {}}, {1.0, {0.4}, {}}}}, ErrorCode::busy),
              HasSubstr("a move is under way (move_id 1)"));
}

}  // namespace
}  // namespace jointd
