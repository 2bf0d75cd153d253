// The joints' tables from per-joint specs (daemon/loop_config.hpp), as jointd's hold, resume and
// service moves build them.

#include "daemon/loop_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace jointd {
namespace {

TEST(MakeJointTables, BuildsOneTablePerJointFromItsSpecWithItsOwnModel) {
  const DaemonConfig config = load_daemon_config("tests/data/daemon-short.yaml");
  ASSERT_EQ(config.joints.size(), 2u);
  const std::vector<double> hold_rad = {0.3, -0.7};
  std::vector<std::size_t> asked;
  const std::vector<TrajectoryTable> tables = make_joint_tables(config, [&](std::size_t j) {
    asked.push_back(j);
    return hold_at(hold_rad[j]);
  });
  EXPECT_EQ(asked, (std::vector<std::size_t>{0, 1}));
  ASSERT_EQ(tables.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    const TrajectorySample& s = tables[j].at(tables[j].size());
    EXPECT_DOUBLE_EQ(s.position_rad, hold_rad[j]);
    EXPECT_DOUBLE_EQ(tables[j].period_s(), config.control_period_s);
    // The joint's own model holds it: shoulder mgl_e = 1 N·m, elbow 2 N·m.
    EXPECT_NEAR(s.feedforward_nm, config.joints[j].model.gravity_torque_nm * std::sin(hold_rad[j]), 1e-12);
  }
}

TEST(MakeLoopSetup, GivesTheTimerTheConfiguredSpinTail) {
  DaemonConfig config = load_daemon_config("tests/data/daemon-short.yaml");
  EXPECT_EQ(make_loop_setup(config).spin, std::chrono::nanoseconds::zero());
  config.realtime.spin_us = 150;
  EXPECT_EQ(make_loop_setup(config).spin, std::chrono::microseconds(150));
}

TEST(MakeJointTables, IsTheTableOfEachJointsSpecSampleBySample) {
  const DaemonConfig config = load_daemon_config("tests/data/daemon-short.yaml");
  // A resume after a fault, 0.1 s into each joint's trajectory, from made-up measured positions.
  const std::vector<double> now_rad = {0.2, 0.1};
  auto spec_of = [&](std::size_t j) { return resume_from(config.joints[j].trajectory, 0.1, now_rad[j]); };
  const std::vector<TrajectoryTable> tables = make_joint_tables(config, spec_of);
  ASSERT_EQ(tables.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    const TrajectoryTable direct(spec_of(j), config.joints[j].model, config.control_period_s, config.compensation);
    ASSERT_EQ(tables[j].size(), direct.size());
    for (std::size_t k = 0; k < direct.size(); ++k) {
      EXPECT_EQ(tables[j].at(k).position_rad, direct.at(k).position_rad) << "joint " << j << ", tick " << k;
      EXPECT_EQ(tables[j].at(k).feedforward_nm, direct.at(k).feedforward_nm) << "joint " << j << ", tick " << k;
    }
  }
}

TEST(DescribeRun, AOneshotRunSaysHowLongAndWhereItsOutputsGo) {
  const DaemonConfig config = load_daemon_config("config/sim.yaml");
  EXPECT_EQ(describe_run(config),
            "config/sim.yaml: 1 joint(s), combined controller, 1000 Hz, 4501 ticks (4.501 s), then a controlled stop; "
            "telemetry to config/../out/sim-telemetry.csv, flight records to config/../out/flight");
}

TEST(DescribeRun, ServiceModeSaysItMovesOnCommandNotATickCount) {
  const DaemonConfig config = load_daemon_config("config/service.yaml");
  const std::string line = describe_run(config);
  EXPECT_THAT(line, ::testing::HasSubstr("service mode: holds where the joints are and moves on command (socket "
                                         "/tmp/jointd-control.sock) until SIGTERM"));
  EXPECT_THAT(line, ::testing::Not(::testing::HasSubstr("ticks")));
  EXPECT_THAT(line, ::testing::HasSubstr("telemetry off (no telemetry.csv_path)"));
}

}  // namespace
}  // namespace jointd
