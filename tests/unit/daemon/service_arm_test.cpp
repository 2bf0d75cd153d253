// Service mode with `arm:`: the two-link arm (config/two-link.urdf) on the in-process coupled
// plant, with one tick of delay and its compensation: a move, then a trajectory through
// waypoints, each held at its end with the whole arm's g(q) (a pendulum per joint would hold the
// elbow with the wrong gravity torque, 1e-2 rad off).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "model/urdf_arm.hpp"
#include "support/daemon_config_text.hpp"
#include "support/service_rig.hpp"

namespace jointd {
namespace {

using service::MoveCommand;
using service::TrajectoryCommand;

std::string urdf_path() { return (std::filesystem::current_path() / "config/two-link.urdf").string(); }

DaemonConfig config() {
  return test::load_daemon_text(test::sim_config_text("service", {.plant_substeps = 10},
                                                      "compensation: {delay_ticks: 1}\n"
                                                      "faults: {controlled_stop_s: 0.2}\n"
                                                      "service: {socket_path: /tmp/unused-arm.sock}\n"
                                                      "arm: {urdf: " +
                                                          urdf_path() + ", base_link: base_link, tip_link: tool}\n",
                                                      R"(  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
  - name: elbow
    gains: {kp_nm_per_rad: 50.0, kd_nms_per_rad: 10.0}
)"),
                                "service-arm.yaml");
}

struct Service : test::ServiceRig {
  Service() : ServiceRig(config()) {}

  // Held at (q1, q2): at rest there, each joint's torque the arm's gravity torque g(q).
  void expect_held_at(double q1_rad, double q2_rad) {
    const nlohmann::json st = status();
    EXPECT_EQ(st["state"], "holding");
    UrdfArm arm = UrdfArm::from_urdf_file(urdf_path(), "base_link", "tool");
    const std::vector<double> q{q1_rad, q2_rad};
    std::vector<double> g(2);
    arm.gravity(q, g);
    for (std::size_t j = 0; j < 2; ++j) {
      const nlohmann::json& joint = st["joints"][j];
      EXPECT_NEAR(joint["desired_rad"].get<double>(), q[j], 1e-12) << j;
      EXPECT_NEAR(joint["position_rad"].get<double>(), q[j], 1e-4) << j;
      EXPECT_NEAR(joint["velocity_rad_s"].get<double>(), 0.0, 1e-3) << j;
      EXPECT_NEAR(joint["torque_nm"].get<double>(), g[j], 1e-2) << j;
    }
  }
};

TEST(ServiceArm, AMoveThenAPathThroughWaypointsEachHeldWithTheArmsGravity) {
  Service s;
  ASSERT_TRUE(s.c.arm_model);
  s.start();
  s.wait_ticks(100);
  s.expect_held_at(0.0, 0.0);

  const auto move = s.handler->move(MoveCommand{"", {{0, 0.5, 1.0}, {1, 0.3, 1.0}}});
  ASSERT_TRUE(std::holds_alternative<nlohmann::json>(move));
  s.wait_ticks(200);
  EXPECT_EQ(s.status()["state"], "moving");
  s.wait_ticks(1500);
  s.expect_held_at(0.5, 0.3);

  const TrajectoryCommand path{{}, {{0.0, {0.5, 0.3}, {}}, {1.0, {0.9, 0.6}, {}}, {2.0, {1.2, -0.2}, {0.0, 0.0}}}};
  const auto reply = s.handler->trajectory(path);
  ASSERT_TRUE(std::holds_alternative<nlohmann::json>(reply));
  s.wait_ticks(200);
  EXPECT_EQ(s.status()["state"], "moving");
  s.wait_ticks(2500);
  s.expect_held_at(1.2, -0.2);
  const nlohmann::json st = s.status();
  EXPECT_EQ(st["fault"], nullptr) << st.dump();
}

}  // namespace
}  // namespace jointd
