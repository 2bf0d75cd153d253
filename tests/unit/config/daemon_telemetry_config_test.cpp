// jointd's telemetry keys: the file's size cap (rotation) and its decimation, with their ranges.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/daemon_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string config_with(const std::string& telemetry) {
  return "controller: combined\ncontrol_period_s: 0.001\nbackend: sim\ntelemetry: " + telemetry +
         "\njoints:\n"
         "  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n"
         "    trajectory:\n      moves:\n        - {target_rad: 1.0, duration_s: 1.0}\n";
}

DaemonConfig load(const std::string& telemetry) { return test::load_daemon_text(config_with(telemetry), "t.yaml"); }
std::string error_of(const std::string& telemetry) {
  return test::daemon_config_error_of(config_with(telemetry), "t.yaml");
}

TEST(TelemetryConfig, NoCapAndEveryTickByDefault) {
  const DaemonConfig c = load("{ring_capacity_samples: 4096}");
  EXPECT_EQ(c.telemetry.max_bytes, 0u);
  EXPECT_EQ(c.telemetry.every_n_ticks, 1u);
}

TEST(TelemetryConfig, ReadsTheCapAndTheDecimation) {
  const DaemonConfig c = load("{max_bytes: 268435456, every_n_ticks: 10}");
  EXPECT_EQ(c.telemetry.max_bytes, 268435456u);
  EXPECT_EQ(c.telemetry.every_n_ticks, 10u);
}

TEST(TelemetryConfig, ACapBelowOneMebibyteIsRefusedWithTheAllowedRange) {
  const std::string e = error_of("{max_bytes: 1000}");
  EXPECT_THAT(e, HasSubstr("t.yaml:4"));
  EXPECT_THAT(e, HasSubstr("max_bytes"));
  EXPECT_THAT(e, HasSubstr("0 (no cap) or 1048576 (1 MiB)"));
  EXPECT_THAT(error_of("{max_bytes: -1}"), HasSubstr("max_bytes"));
}

TEST(TelemetryConfig, EveryNTicksIsAtLeastOne) {
  EXPECT_THAT(error_of("{every_n_ticks: 0}"), HasSubstr("every_n_ticks"));
}

}  // namespace
}  // namespace jointd
