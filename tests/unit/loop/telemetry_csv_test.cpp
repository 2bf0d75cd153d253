#include "loop/telemetry_csv.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "control/adaptive_feedforward.hpp"
#include "control/joint_limits.hpp"
#include "safety/fault.hpp"

namespace jointd {
namespace {

template <typename Write>
std::string written(Write&& write) {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* f = ::open_memstream(&text, &size);
  write(f);
  std::fclose(f);
  std::string out(text, size);
  std::free(text);
  return out;
}

TEST(TelemetryCsv, HeaderKeepsTheTrackingColumnsFirstAndAddsTheLoopOnes) {
  EXPECT_EQ(written([](std::FILE* f) { write_telemetry_csv_header(f); }),
            "time_s,joint,theta_d_rad,theta_rad,theta_dot_rad_s,error_rad,u_ff_nm,u_fb_nm,u_nm,"
            "tick,wake_latency_us,compute_us,status,u_cmd_nm,limit_flags,fault,"
            "inertia_hat_kgm2,damping_hat_nms,gravity_torque_hat_nm,adaptation,u_learn_nm\n");
}

TEST(TelemetryCsv, OneRowPerJointWithTheCommandBeforeLimitsItsFlagsAndTheFaultByName) {
  TelemetrySample s{};
  s.tick = 42;
  s.time_s = 0.042;
  s.wake_latency_ns = 12'345;
  s.compute_ns = 6'789;
  s.status = kTickOverrun | kTickFeedbackLate;
  s.joint_count = 2;
  s.fault = encode_optional(std::optional{FaultKind::following_error});
  s.joints[0] = {{0.5, 0.25, 1.0, 2.0, -0.5, 1.5, 1.5, 0}, 0, false, 0.0};
  s.joints[1] = {{0.0, 0.0, 0.0, 0.0, 9.0, 9.0, 5.0, kTorqueSaturated | kTorqueRateLimited}, 0, false, 0.0};
  // Neither joint adapts nor learns: those five columns are empty.
  EXPECT_EQ(written([&](std::FILE* f) { write_telemetry_csv_rows(f, s); }),
            "0.042000,0,0.5,0.25,1,-0.25,2,-0.5,1.5,42,12.345,6.789,3,1.5,0,following_error,,,,,\n"
            "0.042000,1,0,0,0,0,0,9,5,42,12.345,6.789,3,9,3,following_error,,,,,\n");
}

TEST(TelemetryCsv, AdaptiveAndLearningJointsShowTheirEstimateStateAndCorrection) {
  TelemetrySample s{};
  s.tick = 7;
  s.time_s = 0.007;
  s.joint_count = 3;
  const std::uint8_t adapting = encode_optional(std::optional{AdaptationState::adapting});
  const std::uint8_t fallen_back = encode_optional(std::optional{AdaptationState::fallen_back});
  s.joints[0] = {{1.0, 1.0, 0.0, 3.0, 0.0, 3.0, 3.0, 0, {1.1875, 0.96875, 1.015625}}, adapting, false, 0.0};
  s.joints[1] = {{1.0, 1.0, 0.0, 2.0, 0.0, 2.0, 2.0, 0, {1.0, 1.0, 1.0}}, fallen_back, false, 0.0};
  s.joints[2] = {{1.0, 1.0, 0.0, 2.25, 0.0, 2.25, 2.25, 0}, 0, true, -0.125};
  EXPECT_EQ(written([&](std::FILE* f) { write_telemetry_csv_rows(f, s); }),
            "0.007000,0,1,1,0,0,3,0,3,7,0.000,0.000,0,3,0,none,1.1875,0.96875,1.015625,adapting,\n"
            "0.007000,1,1,1,0,0,2,0,2,7,0.000,0.000,0,2,0,none,1,1,1,fallen_back,\n"
            "0.007000,2,1,1,0,0,2.25,0,2.25,7,0.000,0.000,0,2.25,0,none,,,,,-0.125\n");
}

TEST(TelemetryCsv, AdaptationColumnNamesEveryValue) {
  EXPECT_EQ(telemetry_adaptation_name(0), "");
  EXPECT_EQ(telemetry_adaptation_name(1), "adapting");
  EXPECT_EQ(telemetry_adaptation_name(2), "fallen_back");
  EXPECT_EQ(telemetry_adaptation_name(3), "unknown");
}

TEST(TelemetryCsv, FaultColumnNamesEveryValue) {
  EXPECT_EQ(telemetry_fault_name(0), "none");
  EXPECT_EQ(telemetry_fault_name(1), "stop_requested");
  EXPECT_EQ(telemetry_fault_name(static_cast<std::uint8_t>(kFaultKindCount)), "drive_rebooted");
  EXPECT_EQ(telemetry_fault_name(static_cast<std::uint8_t>(kFaultKindCount + 1)), "unknown");
}

}  // namespace
}  // namespace jointd
