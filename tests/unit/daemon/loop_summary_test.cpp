// The end-of-run summary as text: a drive's line, from the drive's raw state through its JSON
// (daemon/drive_report.hpp) to the text, golden.
#include "daemon/loop_summary.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "daemon/drive_report.hpp"

namespace jointd {
namespace {

TEST(LoopSummaryText, EachDriveHasALineWithItsStateLastEmcyCountersAndLatency) {
  DaemonConfig config;
  config.joints.resize(1);
  config.joints[0].name = "shoulder";
  config.can.buses.resize(1);
  config.can.buses[0].interface = "vcan0";
  hal::DriveState d;
  d.node = 1;
  d.statusword = 0x02B7;
  d.mode_display = 10;
  d.error_register = 0x09;
  d.last_emcy_code = 0x4310;
  d.last_emcy_at_ns = 1'000'000'000;
  d.emcys = 2;
  d.warnings = 1;
  d.missed_answers = 3;
  d.late_answers = 1;
  d.duplicate_tpdos = 4;
  d.rx_dropped = 5;
  d.enabling_latency_max_ns = 412'000;
  d.latency_last_ns = 301'000;
  d.latency_max_ns = 533'000;
  const MonotonicClock::time_point now{std::chrono::milliseconds(3'300)};
  const nlohmann::json drives = drives_json(config, {&d, 1}, now);

  LoopStats stats;
  stats.cycles = 1000;
  const LoopSummary summary{LoopOutcome{}, ControllerMode::combined, "SCHED_FIFO 80", {}, &stats};
  std::ostringstream out;
  print_summary(out, summary, std::nullopt, drives);
  const std::string text = out.str();
  const std::string drive_line =
      "Drive shoulder         vcan0 node 1: operation enabled (statusword 0x02B7, mode 10, error register 0x09), "
      "last EMCY 0x4310 temperature, 2.3 s ago; answers missed 3, late 1, duplicate 4, long 0, short 0, "
      "malformed 0; EMCYs 2, warnings 1; kernel drops 5; latency ms enabling 0.412, last 0.301, max 0.533\n";
  ASSERT_GE(text.size(), drive_line.size());
  EXPECT_EQ(text.substr(text.size() - drive_line.size()), drive_line) << text;
}

TEST(LoopSummaryText, WithoutDrivesNoDriveLine) {
  LoopStats stats;
  const LoopSummary summary{LoopOutcome{}, ControllerMode::combined, "SCHED_OTHER", {}, &stats};
  std::ostringstream out;
  print_summary(out, summary);
  EXPECT_EQ(out.str().find("Drive "), std::string::npos) << out.str();
}

}  // namespace
}  // namespace jointd
