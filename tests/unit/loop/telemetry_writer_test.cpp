#include "loop/telemetry_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "safety/fault.hpp"
#include "support/temp_dir.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

TelemetrySample sample(std::uint64_t k) {
  TelemetrySample s{};
  s.tick = k;
  s.time_s = 0.001 * static_cast<double>(k);
  s.joint_count = 2;
  s.fault = k >= 150 ? 1 + static_cast<std::uint8_t>(FaultKind::following_error) : 0;
  for (std::uint32_t j = 0; j < 2; ++j)
    s.joints[j] = {0.01 * static_cast<double>(k), 0.02 * static_cast<double>(k), 0.5, 1.0, 0.25 * j, 1.25, 3.0, 1};
  return s;
}

FlightRecorderSetup setup_in(const std::filesystem::path& directory) {
  FlightRecorderSetup s;
  s.directory = directory.string();
  s.period_s = 0.001;
  s.pre_fault_s = 0.05;   // 50 ticks
  s.post_fault_s = 0.01;  // 10 ticks
  return s;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Ticks 0..199 with a fault at 150, pushed the way the loop does (the fault's event after its
// tick's sample), all before the writer starts: what it drains does not depend on timing.
struct Rings {
  SpscRing<TelemetrySample> telemetry{256};
  SpscRing<LoopEvent> events{16};
  Rings() {
    for (std::uint64_t k = 0; k < 200; ++k) {
      EXPECT_TRUE(telemetry.try_push(sample(k)));
      if (k == 150) {
        EXPECT_TRUE(events.try_push({150, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::following_error), 1}));
      }
    }
  }
};

TEST(TelemetryWriter, FlightRecordRowsAreTheTelemetryCsvRowsOfTheSameTicks) {
  test::TempDir dir("writer-rows");
  const std::string csv = (dir.path() / "telemetry.csv").string();
  Rings rings;
  FlightRecorder recorder(setup_in(dir.path() / "flight"));
  std::vector<FlightRecord> records;
  std::vector<LoopEventKind> events;
  {
    TelemetryWriter writer(rings.telemetry, rings.events, csv, [&](const LoopEvent& e) { events.push_back(e.kind); },
                           &recorder, [&](const FlightRecord& r) { records.push_back(r); });
    writer.finish();
    EXPECT_EQ(writer.samples_written(), 200u);
  }
  EXPECT_EQ(events, std::vector<LoopEventKind>{LoopEventKind::fault});  // the logger still sees every event
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].error, "");
  EXPECT_EQ(records[0].samples, 61u);

  const std::vector<std::string> telemetry = lines_of(csv);
  ASSERT_EQ(telemetry.size(), 1u + 2 * 200);
  std::vector<std::string> flight = lines_of(records[0].path);
  while (!flight.empty() && flight.front().rfind("# ", 0) == 0) flight.erase(flight.begin());
  ASSERT_EQ(flight.size(), 1u + 2 * 61);
  EXPECT_EQ(flight[0], telemetry[0]);  // the same columns
  // Ticks 100..160 are the telemetry file's lines 1 + 2·100 on.
  for (std::size_t i = 1; i < flight.size(); ++i) EXPECT_EQ(flight[i], telemetry[2 * 100 + i]) << "row " << i;
  EXPECT_THAT(flight.back(), HasSubstr(",following_error"));
}

TEST(TelemetryWriter, TheFlightRecorderKeepsThePreFaultHistoryWithoutATelemetryFile) {
  test::TempDir dir("writer-no-csv");
  Rings rings;
  FlightRecorder recorder(setup_in(dir.path()));
  std::vector<FlightRecord> records;
  {
    TelemetryWriter writer(rings.telemetry, rings.events, "", [](const LoopEvent&) {}, &recorder,
                           [&](const FlightRecord& r) { records.push_back(r); });
  }  // the destructor finishes
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].samples, 61u);
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) files.insert(entry.path().string());
  EXPECT_EQ(files, std::set<std::string>{records[0].path});
}

// An event that appears while the writer is amid a batch of samples must reach the recorder
// before the samples after it, or its window's pre-fault part is gone by the time it arrives.
// The event is pushed from the record callback of an earlier fault, i.e. at a known point of the
// batch (the test thread pushes nothing once the writer runs: still one producer at a time).
TEST(TelemetryWriter, AnEventPushedAmidABatchReachesTheRecorderBeforeTheLaterSamples) {
  test::TempDir dir("writer-amid");
  SpscRing<TelemetrySample> telemetry(256);
  SpscRing<LoopEvent> events(16);
  for (std::uint64_t k = 0; k < 200; ++k) ASSERT_TRUE(telemetry.try_push(sample(k)));
  ASSERT_TRUE(events.try_push({10, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::velocity_limit), 0}));
  FlightRecorder recorder(setup_in(dir.path()));
  std::vector<FlightRecord> records;
  TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {}, &recorder, [&](const FlightRecord& r) {
    if (records.empty()) {  // the first window closed at sample 21: the loop reports a fault at tick 21
      (void)events.try_push({21, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::following_error), 1});
    }
    records.push_back(r);
  });
  writer.finish();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].samples, 21u);  // 0..20
  EXPECT_EQ(records[1].faults.at(0).tick, 21u);
  EXPECT_EQ(records[1].samples, 32u);  // 0..31: nothing of its pre-fault part was lost
}

TEST(TelemetryWriter, WritesTheOpenWindowWhenItFinishesBeforeThePostWindowEnds) {
  test::TempDir dir("writer-finish");
  SpscRing<TelemetrySample> telemetry(256);
  SpscRing<LoopEvent> events(16);
  for (std::uint64_t k = 0; k <= 195; ++k) ASSERT_TRUE(telemetry.try_push(sample(k)));
  ASSERT_TRUE(events.try_push({195, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::drive_fault), 0}));
  FlightRecorder recorder(setup_in(dir.path()));
  std::vector<FlightRecord> records;
  TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {}, &recorder,
                         [&](const FlightRecord& r) { records.push_back(r); });
  writer.finish();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].samples, 51u);  // 145..195: the loop ended at its fault
  writer.finish();  // idempotent: no second record
  EXPECT_EQ(records.size(), 1u);
}

}  // namespace
}  // namespace jointd
