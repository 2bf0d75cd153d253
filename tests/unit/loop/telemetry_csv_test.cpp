#include "loop/telemetry_csv.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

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
            "tick,wake_latency_us,compute_us,status,u_cmd_nm,limit_flags,fault\n");
}

TEST(TelemetryCsv, OneRowPerJointWithTheCommandBeforeLimitsItsFlagsAndTheFaultByName) {
  TelemetrySample s{};
  s.tick = 42;
  s.time_s = 0.042;
  s.wake_latency_ns = 12'345;
  s.compute_ns = 6'789;
  s.status = kTickOverrun | kTickFeedbackLate;
  s.joint_count = 2;
  s.fault = 1 + static_cast<std::uint8_t>(FaultKind::following_error);
  s.joints[0] = {0.5, 0.25, 1.0, 2.0, -0.5, 1.5, 1.5, 0};
  s.joints[1] = {0.0, 0.0, 0.0, 0.0, 9.0, 5.0, 9.0, kTorqueSaturated | kTorqueRateLimited};
  EXPECT_EQ(written([&](std::FILE* f) { write_telemetry_csv_rows(f, s); }),
            "0.042000,0,0.5,0.25,1,-0.25,2,-0.5,1.5,42,12.345,6.789,3,1.5,0,following_error\n"
            "0.042000,1,0,0,0,0,0,9,5,42,12.345,6.789,3,9,3,following_error\n");
}

TEST(TelemetryCsv, FaultColumnNamesEveryValue) {
  EXPECT_EQ(telemetry_fault_name(0), "none");
  EXPECT_EQ(telemetry_fault_name(1), "stop_requested");
  EXPECT_EQ(telemetry_fault_name(static_cast<std::uint8_t>(kFaultKindCount)), "command_not_finite");
  EXPECT_EQ(telemetry_fault_name(static_cast<std::uint8_t>(kFaultKindCount + 1)), "unknown");
}

}  // namespace
}  // namespace jointd
