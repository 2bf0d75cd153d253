#include "loop/telemetry_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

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
  s.fault = encode_optional(k >= 150 ? std::optional{FaultKind::following_error} : std::nullopt);
  for (std::uint32_t j = 0; j < 2; ++j)
    s.joints[j] = {{0.01 * static_cast<double>(k), 0.02 * static_cast<double>(k), 0.5, 1.0, 0.25 * j, 3.0, 1.25, 1}};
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
        EXPECT_TRUE(
            events.try_push({150, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::following_error), 1}));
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
    TelemetryWriter writer(
        rings.telemetry, rings.events, csv, [&](const LoopEvent& e) { events.push_back(e.kind); }, &recorder,
        [&](const FlightRecord& r) { records.push_back(r); });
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
    TelemetryWriter writer(
        rings.telemetry, rings.events, "", [](const LoopEvent&) {}, &recorder,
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
  TelemetryWriter writer(
      telemetry, events, "", [](const LoopEvent&) {}, &recorder,
      [&](const FlightRecord& r) {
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
  TelemetryWriter writer(
      telemetry, events, "", [](const LoopEvent&) {}, &recorder, [&](const FlightRecord& r) { records.push_back(r); });
  writer.finish();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].samples, 51u);  // 145..195: the loop ended at its fault
  writer.finish();                     // idempotent: no second record
  EXPECT_EQ(records.size(), 1u);
}

// A run's telemetry file replaced the previous one (and a start that then failed left
// only a header).
// Row `row`'s value in the column named `name` of the header (lines[0]).
std::string column(const std::vector<std::string>& lines, std::size_t row, const std::string& name) {
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> header = split(lines.at(0)), cells = split(lines.at(row));
  for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i)
    if (header[i] == name) return cells[i];
  return "(no column " + name + ")";
}

TEST(TelemetryWriter, ConstructedWithoutAPathItTouchesNoFileUntilOpened) {
  test::TempDir dir("writer-deferred");
  const std::string csv = (dir.path() / "t.csv").string();
  std::ofstream(csv) << "the previous run\n";
  Rings rings;
  {
    TelemetryWriter writer(rings.telemetry, rings.events, "", [](const LoopEvent&) {});
  }  // a start-up that fails here: the writer goes without having opened anything
  EXPECT_EQ(lines_of(csv), std::vector<std::string>{"the previous run"});
  EXPECT_FALSE(std::filesystem::exists(csv + ".1"));
}

TEST(TelemetryWriter, OpeningKeepsEarlierFilesAsNumberedGenerations) {
  test::TempDir dir("writer-rotation");
  const std::string csv = (dir.path() / "t.csv").string();
  const int kept = TelemetryWriter::kCsvGenerationsKept;
  for (int run = 0; run < kept + 2; ++run) {
    SpscRing<TelemetrySample> telemetry{16};
    SpscRing<LoopEvent> events{4};
    TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {});
    writer.open_csv(csv);
    ASSERT_TRUE(telemetry.try_push(sample(static_cast<std::uint64_t>(run))));
    writer.finish();
  }
  // t.csv is the last run (tick kept + 1), t.csv.1 the one before, … t.csv.3; older ones are gone.
  for (int n = 0; n <= kept; ++n) {
    const std::string path = n == 0 ? csv : csv + "." + std::to_string(n);
    const std::vector<std::string> lines = lines_of(path);
    ASSERT_EQ(lines.size(), 3u) << path;  // header, two joints
    EXPECT_EQ(column(lines, 1, "tick"), std::to_string(kept + 1 - n)) << path;
  }
  EXPECT_FALSE(std::filesystem::exists(csv + "." + std::to_string(kept + 1)));
}

// The ticks in a telemetry CSV, one per sample (its first joint's rows), and its size.
std::vector<std::uint64_t> ticks_in(const std::string& path) {
  const std::vector<std::string> lines = lines_of(path);
  std::vector<std::uint64_t> ticks;
  if (lines.empty()) return ticks;
  std::stringstream header(lines[0]);
  std::size_t tick_column = 0;
  for (std::string name; std::getline(header, name, ',') && name != "tick";) ++tick_column;
  for (std::size_t i = 1; i < lines.size(); i += 2) {  // two joints a tick
    std::stringstream row(lines[i]);
    std::string field;
    for (std::size_t c = 0; c <= tick_column; ++c) std::getline(row, field, ',');
    ticks.push_back(std::stoull(field));
  }
  return ticks;
}

// Rotation while the writer runs: the loop's samples arrive while files are closed, renamed and
// created; every one of them is in exactly one of the files, in order, and no file goes past the
// cap by more than one tick's rows.
TEST(TelemetryWriter, RotationAtMaxBytesKeepsEverySampleAcrossTheFiles) {
  test::TempDir dir("writer-cap");
  const std::string csv = (dir.path() / "t.csv").string();
  auto file_bytes = [&](int samples) {  // a file of the header and `samples` samples' rows
    const std::filesystem::path probe = dir.path() / ("probe" + std::to_string(samples) + ".csv");
    SpscRing<TelemetrySample> telemetry{128};
    SpscRing<LoopEvent> events{4};
    TelemetryWriter writer(telemetry, events, probe.string(), [](const LoopEvent&) {});
    for (int k = 0; k < samples; ++k) EXPECT_TRUE(telemetry.try_push(sample(1000 + static_cast<std::uint64_t>(k))));
    writer.finish();
    return std::filesystem::file_size(probe);
  };
  const std::uint64_t sample_bytes = (file_bytes(100) - file_bytes(0)) / 100;  // on average
  const std::uint64_t max_bytes = 500 * sample_bytes;                          // ~500 samples a file
  constexpr std::uint64_t kSamples = 1750;  // three and a half files: three rotations
  std::uint64_t rotations = 0;
  std::vector<std::string> problems;
  {
    SpscRing<TelemetrySample> telemetry{64};
    SpscRing<LoopEvent> events{4};
    TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {});
    writer.open_csv(csv, {max_bytes, 1, [&](const std::string& p) { problems.push_back(p); }});
    for (std::uint64_t k = 0; k < kSamples; ++k)  // as the loop: while the writer drains
      while (!telemetry.try_push(sample(1000 + k))) std::this_thread::yield();
    writer.finish();
    rotations = writer.rotations();
  }
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  EXPECT_EQ(rotations, 3u);
  std::vector<std::uint64_t> all;
  for (int n = 3; n >= 0; --n) {  // oldest first
    const std::string path = n == 0 ? csv : csv + "." + std::to_string(n);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_LE(std::filesystem::file_size(path), max_bytes + 2 * sample_bytes) << path;
    EXPECT_EQ(lines_of(path).at(0).substr(0, 6), lines_of(csv).at(0).substr(0, 6)) << path << ": no header";
    const std::vector<std::uint64_t> t = ticks_in(path);
    all.insert(all.end(), t.begin(), t.end());
  }
  ASSERT_EQ(all.size(), kSamples);
  for (std::uint64_t k = 0; k < kSamples; ++k) ASSERT_EQ(all[k], 1000 + k) << "sample " << k;
}

TEST(TelemetryWriter, EveryNTicksWritesTheTicksThatAreMultiplesOfN) {
  test::TempDir dir("writer-every");
  const std::string csv = (dir.path() / "t.csv").string();
  SpscRing<TelemetrySample> telemetry{256};
  SpscRing<LoopEvent> events{4};
  TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {});
  writer.open_csv(csv, {0, 10, {}});
  for (std::uint64_t k = 0; k < 200; ++k) ASSERT_TRUE(telemetry.try_push(sample(k)));
  writer.finish();
  std::vector<std::uint64_t> expected;
  for (std::uint64_t k = 0; k < 200; k += 10) expected.push_back(k);
  EXPECT_EQ(ticks_in(csv), expected);
}

TEST(TelemetryWriter, AFileThatCannotBeCreatedNamesTheReason) {
  SpscRing<TelemetrySample> telemetry{16};
  SpscRing<LoopEvent> events{4};
  TelemetryWriter writer(telemetry, events, "", [](const LoopEvent&) {});
  try {
    writer.open_csv("/nonexistent-dir/t.csv");
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("cannot create the telemetry file /nonexistent-dir/t.csv: No such file or directory"));
  }
}

TEST(TelemetrySample, ThePlanSampleIndexDoesNotWrapDuringALongHold) {
  // A uint32 index wrapped after 2³² ticks (49.7 days at 1 kHz), and service mode
  // then read a hold as a move again (plan_sample < plan_samples). A century at 10 kHz fits now.
  const double century_at_10khz = 100.0 * 365.25 * 86400.0 * 1e4;
  EXPECT_GE(static_cast<double>(std::numeric_limits<decltype(TelemetrySample::plan_sample)>::max()), century_at_10khz);
  EXPECT_GE(static_cast<double>(std::numeric_limits<decltype(TelemetrySample::plan_samples)>::max()), century_at_10khz);
}

}  // namespace
}  // namespace jointd
