#include "identification/pendulum_identification.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "config/joint_config.hpp"
#include "config/simulation_config.hpp"
#include "sim/simulator.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

const PendulumParams kTruth{1.2, 0.8, 1.5};

// A record of the combined controller on a plant with known parameters, moving back and forth
// (accelerating, at speed, away from θ = 0), with a command delay of one tick.
SimRun exciting_run(const TrajectorySpec& trajectory, const PendulumParams& model = {1.0, 1.0, 1.0}) {
  SimRun run;
  run.scenario = "identify";
  run.controller = ControllerMode::combined;
  run.delay_ticks = 1;
  run.joints.push_back({kTruth, model, {10.0, 10.0}, trajectory});
  return run;
}

const TrajectorySpec kBackAndForth{
    0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 0.2}, MoveSpec{-0.5, 0.4, 0.1, 0.2}, MoveSpec{0.8, 0.6, 0.1, 0.5}}};

std::vector<TrackingCsvRow> record(const SimRun& run, double position_noise_rad, double velocity_noise_rad_s) {
  const SimResult r = simulate(run, true);
  std::mt19937 rng(20261213);
  std::normal_distribution<double> pos(0.0, position_noise_rad > 0 ? position_noise_rad : 1.0);
  std::normal_distribution<double> vel(0.0, velocity_noise_rad_s > 0 ? velocity_noise_rad_s : 1.0);
  std::vector<TrackingCsvRow> rows;
  for (const TickRecord& t : r.ticks) {
    const StepOutput& s = t.joints[0];
    const double theta = s.position_rad + (position_noise_rad > 0 ? pos(rng) : 0.0);
    const double omega = s.velocity_rad_s + (velocity_noise_rad_s > 0 ? vel(rng) : 0.0);
    rows.push_back({t.time_s, 0, s.desired_rad, theta, omega, theta - s.desired_rad, s.feedforward_nm, s.feedback_nm,
                    s.torque_nm});
  }
  return rows;
}

TEST(Identification, NoisyRecordGivesTheTruthWithinThe95PercentIntervalAndFindsTheDelay) {
  const std::vector<TrackingCsvRow> rows = record(exciting_run(kBackAndForth), 1e-4, 2e-3);
  const JointIdentification id = identify_joint(rows, {});
  EXPECT_EQ(id.delay_ticks, 1);
  EXPECT_TRUE(id.delay_found);
  const double truth[3] = {kTruth.inertia_kgm2, kTruth.damping_nms, kTruth.gravity_torque_nm};
  for (int c = 0; c < 3; ++c) {
    const ParameterEstimate& e = id.estimates[c];
    EXPECT_LE(std::abs(e.value - truth[c]), e.half_width_95) << kPendulumParameterNames[c] << " " << e.value;
    // … and the interval means something: well under a tenth of the value.
    EXPECT_LT(e.half_width_95, 0.1 * truth[c]) << kPendulumParameterNames[c];
    EXPECT_GT(e.half_width_95, 0.0);
  }
  EXPECT_GT(id.residual_rms_nm, 0.0);
}

TEST(Identification, TheWrongDelayIsWorseThanTheFoundOne) {
  const std::vector<TrackingCsvRow> rows = record(exciting_run(kBackAndForth), 0.0, 0.0);
  const JointIdentification found = identify_joint(rows, {});
  IdentificationOptions zero;
  zero.delay_ticks = 0;
  const JointIdentification forced = identify_joint(rows, zero);
  EXPECT_EQ(found.delay_ticks, 1);
  EXPECT_NEAR(found.params.inertia_kgm2, kTruth.inertia_kgm2, 1e-5);
  EXPECT_GT(forced.residual_rms_nm, 100.0 * found.residual_rms_nm);
}

TEST(Identification, AJointHeldStillIsRejectedAsNotExciting) {
  // A record of a joint held at θ = 0.5 by exactly its gravity torque: θ̇ = θ̈ = 0 throughout.
  // Without noise the regressor loses rank; with noise it has full rank, but the inertia is not
  // determined.
  for (const double noise : {0.0, 1.0}) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<TrackingCsvRow> rows;
    for (int k = 0; k < 3000; ++k) {
      const double theta = 0.5 + 1e-4 * noise * n(rng), omega = 2e-3 * noise * n(rng);
      const double u = kTruth.gravity_torque_nm * std::sin(0.5);
      rows.push_back({1e-3 * k, 0, 0.5, theta, omega, theta - 0.5, u, 0.0, u});
    }
    try {
      identify_joint(rows, {});
      ADD_FAILURE() << "noise " << noise << ": expected IdentificationError";
    } catch (const IdentificationError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("do not excite the model")) << e.what();
      EXPECT_THAT(e.what(), ::testing::HasSubstr("inertia_kgm2")) << e.what();
    }
  }
}

TEST(Identification, TooFewRowsIsAClearError) {
  std::vector<TrackingCsvRow> rows = record(exciting_run(kBackAndForth), 0.0, 0.0);
  rows.resize(100);
  try {
    identify_joint(rows, {});
    FAIL() << "expected IdentificationError";
  } catch (const IdentificationError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("too few rows: 100")) << e.what();
  }
  EXPECT_THROW(identify_joints({}, {}), IdentificationError);
}

TEST(TrackingCsv, AMissingColumnIsNamedWithFileAndLine) {
  const test::TempFile file("no-torque.csv",
                            "time_s,joint,theta_d_rad,theta_rad,theta_dot_rad_s,error_rad,u_ff_nm,u_fb_nm\n"
                            "0.000000,0,0,0,0,0,0,0\n");
  try {
    read_tracking_csv(file.path());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(file.path() + ":1: missing column 'u_nm'")) << e.what();
  }
}

TEST(TrackingCsv, ABadFieldIsNamedWithItsLineAndExtraColumnsAreAccepted) {
  const std::string header = std::string(kTrackingCsvColumns) + ",tick,wake_latency_us\n";
  const test::TempFile good("extra.csv", header + "0.001000,1,0.5,0.4,2,-0.1,1,2,3,7,12.5\n");
  const std::vector<TrackingCsvRow> rows = read_tracking_csv(good.path());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].joint, 1u);
  EXPECT_DOUBLE_EQ(rows[0].velocity_rad_s, 2.0);
  EXPECT_DOUBLE_EQ(rows[0].torque_nm, 3.0);

  const test::TempFile bad("bad.csv", header + "0.000000,0,0,0,0,0,0,0,0\n0.001000,0,0,x,0,0,0,0,0\n");
  try {
    read_tracking_csv(bad.path());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(bad.path() + ":3: theta_rad: 'x' is not a finite number")) << e.what();
  }
}

TEST(TrackingCsv, AFlightRecordsCommentLinesAreSkippedAndLinesStillCount) {
  // The head of a flight record as loop/flight_recorder.cpp writes it (docs/config.md), then
  // telemetry's header with its extra columns.
  const std::string head =
      "# jointd flight record\n# version: jointd 0.1.0\n# config: /etc/jointd/jointd.yaml\n"
      "# config_sha256: 00\n# fault: following_error, tick 4211, time_s 4.211000, joint 0 (shoulder)\n"
      "# samples: 2, 1 before the fault's tick\n" +
      std::string(kTrackingCsvColumns) + ",tick,wake_latency_us\n";
  const test::TempFile record("flight.csv", head +
                                                "4.210000,0,0.5,0.4,2,-0.1,1,2,3,4210,12\n"
                                                "4.211000,0,0.5,0.41,2,-0.09,1,2,3,4211,12\n");
  const std::vector<TrackingCsvRow> rows = read_tracking_csv(record.path());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[1].time_s, 4.211);
  EXPECT_DOUBLE_EQ(rows[1].position_rad, 0.41);

  const test::TempFile bad("flight-bad.csv", head + "4.210000,0,0.5,x,2,-0.1,1,2,3,4210,12\n");
  try {
    read_tracking_csv(bad.path());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {  // 6 comment lines, the header, then line 8
    EXPECT_THAT(e.what(), ::testing::HasSubstr(bad.path() + ":8: theta_rad: 'x'")) << e.what();
  }
  const test::TempFile only_comments("flight-empty.csv", "# jointd flight record\n");
  EXPECT_THROW(read_tracking_csv(only_comments.path()), std::runtime_error);
}

TEST(Identification, ModelFileHoldsEachJointsModelMap) {
  const JointIdentification id = identify_joint(record(exciting_run(kBackAndForth), 0.0, 0.0), {});
  const YAML::Node root = YAML::Load(model_yaml({id}, "run.csv"));
  // Read back as every config reads a model map.
  const PendulumParams p = read_pendulum(
      YamlMap(root["joints"][0]["model"], YamlLocation(std::make_shared<std::string>("model.yaml"), "model")));
  EXPECT_NEAR(p.inertia_kgm2, kTruth.inertia_kgm2, 1e-6);
  EXPECT_NEAR(p.damping_nms, kTruth.damping_nms, 1e-6);
  EXPECT_NEAR(p.gravity_torque_nm, kTruth.gravity_torque_nm, 1e-6);
  EXPECT_EQ(root["joints"].size(), 1u);
}

TEST(Identification, AConfigLoadsTheModelFileByModelFile) {
  const JointIdentification id = identify_joint(record(exciting_run(kBackAndForth), 0.0, 0.0), {});
  const test::TempFile model("identified.yaml", model_yaml({id}, "run.csv"));
  const std::string relative = std::filesystem::path(model.path()).filename().string();
  const std::string joint =
      "{plant: {inertia_kgm2: 1.2, damping_nms: 0.8, gravity_torque_nm: 1.5}, model_file: " + relative +
      ", gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}, trajectory: {moves: [{target_rad: 1, duration_s: 0.5}]}}";
  const test::TempFile config("uses-model.yaml",
                              "scenarios:\n  - name: s\n    controllers: [combined]\n    joints: [" + joint + "]\n");
  const std::vector<SimRun> runs = load_simulation_config(config.path());
  EXPECT_NEAR(runs.at(0).joints.at(0).model.inertia_kgm2, 1.2, 1e-6);
  EXPECT_NEAR(runs.at(0).joints.at(0).model.gravity_torque_nm, 1.5, 1e-6);

  const test::TempFile two(
      "uses-model-twice.yaml",
      "scenarios:\n  - name: s\n    controllers: [combined]\n    joints: [" + joint + ", " + joint + "]\n");
  try {
    load_simulation_config(two.path());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no entry for joint 1")) << e.what();
  }
}

}  // namespace
}  // namespace jointd
