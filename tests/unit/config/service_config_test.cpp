#include "config/service_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

const std::vector<std::string> kJoints = {"shoulder", "elbow"};

ServiceSettings read(const std::string& yaml) {
  test::TempFile f("service.yaml", yaml);
  return read_service_settings(load_yaml_file(f.path()).map("service"), kJoints, 0.001);
}

std::string error_of(const std::string& yaml) {
  return test::config_error_of([&] { read(yaml); });
}

TEST(ServiceConfig, AnEmptyBlockGivesTheDocumentedDefaults) {
  const ServiceSettings s = read("service: {}\n");
  EXPECT_EQ(s.socket_path, "/run/jointd/control.sock");
  EXPECT_EQ(s.socket_group, "jointd");
  EXPECT_EQ(s.socket_mode, 0660u);
  EXPECT_EQ(s.max_clients, 8u);
  EXPECT_DOUBLE_EQ(s.idle_timeout_s, 30.0);
  EXPECT_EQ(s.move_while_moving, MoveWhileMoving::refuse);
  EXPECT_TRUE(s.trajectories.empty());
}

TEST(ServiceConfig, EveryKeyIsRead) {
  const ServiceSettings s = read(R"(service:
  socket_path: /tmp/j.sock
  socket_group: operators
  socket_mode: "0600"
  max_clients: 2
  idle_timeout_s: 5
  max_requests_per_s: 50
  request_burst: 10
  move_while_moving: queue
  max_queued_moves: 3
  trajectories:
    - name: wave
      joints:
        - joint: elbow
          moves: [{target_rad: 0.5, duration_s: 1.0}, {target_rad: 0.0, duration_s: 0.5, dwell_s: 1}]
        - joint: shoulder
          moves: [{target_rad: -0.2, duration_s: 2.0, start_delay_s: 0}]
)");
  EXPECT_EQ(s.socket_path, "/tmp/j.sock");
  EXPECT_EQ(s.socket_group, "operators");
  EXPECT_EQ(s.socket_mode, 0600u);
  EXPECT_EQ(s.max_clients, 2u);
  EXPECT_DOUBLE_EQ(s.idle_timeout_s, 5.0);
  EXPECT_DOUBLE_EQ(s.max_requests_per_s, 50.0);
  EXPECT_EQ(s.request_burst, 10u);
  EXPECT_EQ(s.move_while_moving, MoveWhileMoving::queue);
  EXPECT_EQ(s.max_queued_moves, 3u);
  const NamedTrajectory* wave = s.find_trajectory("wave");
  ASSERT_NE(wave, nullptr);
  ASSERT_EQ(wave->joints.size(), 2u);
  EXPECT_EQ(wave->joints[0].joint, 1u);  // elbow
  ASSERT_EQ(wave->joints[0].moves.size(), 2u);
  EXPECT_DOUBLE_EQ(wave->joints[0].moves[0].start_delay_s, 0.5);  // duration/2, as for any move
  EXPECT_DOUBLE_EQ(wave->joints[0].moves[1].dwell_s, 1.0);
  EXPECT_EQ(wave->joints[1].joint, 0u);
  EXPECT_EQ(s.find_trajectory("nope"), nullptr);
}

TEST(ServiceConfig, MistakesNameTheLineTheKeyAndWhatIsAllowed) {
  EXPECT_THAT(error_of("service:\n  socket_mode: \"0990\"\n"),
              HasSubstr(":2:3: service.socket_mode: value '0990' is not allowed; allowed: octal permission bits"));
  EXPECT_THAT(error_of("service:\n  socket_path: run/j.sock\n"),
              HasSubstr("service.socket_path: value 'run/j.sock' is not allowed; allowed: an absolute path"));
  EXPECT_THAT(error_of("service:\n  socket_path: /" + std::string(120, 'a') + "\n"), HasSubstr("at most 107 bytes"));
  EXPECT_THAT(error_of("service:\n  max_clients: 0\n"), HasSubstr("service.max_clients"));
  EXPECT_THAT(error_of("service:\n  move_while_moving: wait\n"), HasSubstr("allowed: one of refuse, queue"));
  EXPECT_THAT(error_of("service:\n  max_queued_moves: 2\n"), HasSubstr("only with move_while_moving: queue"));
  EXPECT_THAT(error_of("service:\n  socket: /x\n"), HasSubstr("unknown key 'socket'"));
  const std::string traj = "service:\n  trajectories:\n    - name: wave\n      joints:\n";
  EXPECT_THAT(error_of(traj + "        - {joint: wrist, moves: [{target_rad: 1, duration_s: 1}]}\n"),
              HasSubstr("allowed: one of shoulder, elbow"));
  EXPECT_THAT(error_of(traj + "        - {joint: elbow, moves: [{target_rad: 1, duration_s: 1}]}\n"
                              "        - {joint: elbow, moves: [{target_rad: 1, duration_s: 1}]}\n"),
              HasSubstr("joint 'elbow' appears twice"));
  EXPECT_THAT(error_of(traj + "        - {joint: elbow, moves: []}\n"), HasSubstr("at least one move"));
  EXPECT_THAT(error_of(traj + "        - {joint: elbow, moves: [{target_rad: 1, duration_s: 0.0001}]}\n"),
              HasSubstr("moves[0].duration_s"));
  EXPECT_THAT(error_of("service:\n  trajectories:\n    - name: 'a b'\n      joints: []\n"),
              HasSubstr("a-z A-Z 0-9 _ -"));
  const std::string one = "      joints: [{joint: elbow, moves: [{target_rad: 1, duration_s: 1}]}]\n";
  EXPECT_THAT(error_of("service:\n  trajectories:\n    - name: w\n" + one + "    - name: w\n" + one),
              HasSubstr("duplicate trajectory name 'w'"));
}

}  // namespace
}  // namespace jointd
