#include "loop/flight_recorder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "hal/joint_bus.hpp"
#include "loop/overrun_policy.hpp"
#include "loop/telemetry_csv.hpp"
#include "safety/fault.hpp"
#include "support/alloc_counter.hpp"
#include "support/temp_dir.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr std::uint32_t kJoints = 2;

TelemetrySample sample(std::uint64_t k) {
  TelemetrySample s{};
  s.tick = k;
  s.time_s = 0.001 * static_cast<double>(k);
  s.wake_latency_ns = 1000 + static_cast<std::int64_t>(k);
  s.compute_ns = 2000;
  s.joint_count = kJoints;
  for (std::uint32_t j = 0; j < kJoints; ++j)
    s.joints[j] = {{0.001 * static_cast<double>(k), 0.001 * static_cast<double>(k) - 0.01 * j, 0.1, 1.0, 0.5, 2.0 + j,
                    1.5 + j, static_cast<std::uint8_t>(j)}};
  return s;
}

LoopEvent fault_event(std::uint64_t k, FaultKind kind, std::uint32_t joint) {
  return {k, LoopEventKind::fault, static_cast<std::int64_t>(kind), joint};
}

// 2026-12-13 08:30:05 UTC, so that file names are known in advance.
std::chrono::system_clock::time_point fixed_time() {
  using namespace std::chrono;
  return sys_days{year{2026} / 12 / 13} + hours{8} + minutes{30} + seconds{5};
}

FlightRecorderSetup setup_in(const std::filesystem::path& directory) {
  FlightRecorderSetup s;
  s.directory = directory.string();
  s.period_s = 0.001;
  s.pre_fault_s = 0.1;    // 100 ticks
  s.post_fault_s = 0.02;  // 20 ticks
  s.config_path = "config/test.yaml";
  s.config_sha256 = "00112233";
  s.version = "9.9.9";
  s.joint_names = {"shoulder", "elbow"};
  s.wall_clock = fixed_time;
  return s;
}

// Feeds ticks [from, to); returns the records that came back.
std::vector<FlightRecord> feed(FlightRecorder& r, std::uint64_t from, std::uint64_t to) {
  std::vector<FlightRecord> out;
  for (std::uint64_t k = from; k < to; ++k)
    if (auto record = r.record(sample(k))) out.push_back(*record);
  return out;
}

struct FlightFile {
  std::vector<std::string> comments;  // the "# " lines, without the "# "
  std::string columns;
  std::vector<std::string> rows;
  std::vector<std::uint64_t> row_ticks;

  std::set<std::uint64_t> ticks() const { return {row_ticks.begin(), row_ticks.end()}; }
  std::string comment(const std::string& key) const {
    for (const std::string& c : comments)
      if (c.rfind(key + ": ", 0) == 0) return c.substr(key.size() + 2);
    return "absent";
  }
};

FlightFile read_flight_file(const std::string& path) {
  std::ifstream in(path);
  FlightFile f;
  std::string line;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) f.comments.push_back(line.substr(2));
  f.columns = line;
  std::size_t tick_column = 0;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',') && name != "tick";) ++tick_column;
  while (std::getline(in, line)) {
    f.rows.push_back(line);
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i <= tick_column; ++i) std::getline(row, cell, ',');
    f.row_ticks.push_back(std::stoull(cell));
  }
  return f;
}

std::string telemetry_columns() {
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* f = ::open_memstream(&text, &size);
  write_telemetry_csv_header(f);
  std::fclose(f);
  std::string columns(text, size - 1);  // without the line end
  std::free(text);
  return columns;
}

TEST(FlightRecorder, CapacityIsThePreWindowTheFaultTickAndThePostWindow) {
  test::TempDir dir("flight-capacity");
  const FlightRecorder r(setup_in(dir.path()));
  EXPECT_EQ(r.pre_fault_ticks(), 100u);
  EXPECT_EQ(r.post_fault_ticks(), 20u);
  EXPECT_EQ(r.capacity_samples(), 121u);
}

TEST(FlightRecorder, WritesThePreWindowBeforeTheFaultTickAndThePostWindowAfter) {
  test::TempDir dir("flight-window");
  FlightRecorder r(setup_in(dir.path()));
  EXPECT_TRUE(feed(r, 0, 301).empty());  // the loop pushes tick 300's sample, then its fault
  EXPECT_FALSE(r.on_event(fault_event(300, FaultKind::following_error, 1)));
  EXPECT_TRUE(feed(r, 301, 321).empty());  // 301..320: the post window, still open
  const std::vector<FlightRecord> records = feed(r, 321, 600);
  ASSERT_EQ(records.size(), 1u);
  const FlightRecord& rec = records[0];

  EXPECT_EQ(rec.error, "");
  EXPECT_EQ(rec.path, (dir.path() / "jointd-flight-20261213T083005Z-tick300.csv").string());
  EXPECT_EQ(rec.samples, 121u);
  EXPECT_EQ(describe(rec), "flight recorder: wrote " + rec.path + " (121 samples, fault following_error at tick 300)");

  const FlightFile f = read_flight_file(rec.path);
  std::set<std::uint64_t> expected;
  for (std::uint64_t k = 200; k <= 320; ++k) expected.insert(k);
  EXPECT_EQ(f.ticks(), expected);
  EXPECT_EQ(f.rows.size(), 121u * kJoints);
  EXPECT_EQ(f.columns, telemetry_columns());
  EXPECT_EQ(f.comments.at(0), "jointd flight record");
  EXPECT_EQ(f.comment("version"), "jointd 9.9.9");
  EXPECT_EQ(f.comment("config"), "config/test.yaml");
  EXPECT_EQ(f.comment("config_sha256"), "00112233");
  EXPECT_EQ(f.comment("fault"), "following_error, tick 300, time_s 0.300000, joint 1 (elbow)");
  EXPECT_EQ(f.comment("utc"), "2026-12-13T08:30:05Z (the writer saw the first fault)");
  EXPECT_EQ(f.comment("window"), "ticks 200 to 320 (pre_fault_s 0.1, post_fault_s 0.02, period_s 0.001)");
  EXPECT_EQ(f.comment("samples"), "121, 100 before the fault's tick");
}

TEST(FlightRecorder, AFaultReportedBeforeItsTicksSampleIsRecordedTheSame) {
  test::TempDir dir("flight-early-event");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 300);
  EXPECT_FALSE(r.on_event(fault_event(300, FaultKind::velocity_limit, 0)));
  const std::vector<FlightRecord> records = feed(r, 300, 400);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].samples, 121u);
  EXPECT_EQ(read_flight_file(records[0].path).ticks().size(), 121u);
}

TEST(FlightRecorder, AFaultBeforeTheBufferFilledKeepsEverySampleSinceTheStart) {
  test::TempDir dir("flight-early");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 31);
  r.on_event(fault_event(30, FaultKind::position_limit, 0));
  const std::vector<FlightRecord> records = feed(r, 31, 100);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].samples, 51u);  // 0..29, the fault's tick, 31..50
  const FlightFile f = read_flight_file(records[0].path);
  EXPECT_EQ(*f.ticks().begin(), 0u);
  EXPECT_EQ(*f.ticks().rbegin(), 50u);
  EXPECT_EQ(f.comment("samples"), "51, 30 before the fault's tick");
  EXPECT_EQ(f.comment("window"), "ticks 0 to 50 (pre_fault_s 0.1, post_fault_s 0.02, period_s 0.001)");
}

TEST(FlightRecorder, ASecondFaultInTheWindowIsListedInTheSameFile) {
  test::TempDir dir("flight-two");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 301);
  r.on_event(fault_event(300, FaultKind::following_error, 1));
  feed(r, 301, 311);
  EXPECT_FALSE(r.on_event(fault_event(310, FaultKind::drive_fault, 0)));
  const std::vector<FlightRecord> records = feed(r, 311, 600);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_THAT(describe(records[0]),
              HasSubstr("(121 samples, fault following_error at tick 300, then drive_fault at tick 310)"));
  const FlightFile f = read_flight_file(records[0].path);
  EXPECT_EQ(f.comments.at(4), "fault: following_error, tick 300, time_s 0.300000, joint 1 (elbow)");
  EXPECT_EQ(f.comments.at(5), "fault: drive_fault, tick 310, time_s 0.310000, joint 0 (shoulder)");
  EXPECT_EQ(f.ticks().size(), 121u);  // the first fault's window
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator{}), 1);
}

TEST(FlightRecorder, AFaultAfterTheWindowGetsAFileOfItsOwnWithItsOwnPreWindow) {
  test::TempDir dir("flight-apart");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 301);
  r.on_event(fault_event(300, FaultKind::following_error, 1));
  std::vector<FlightRecord> records = feed(r, 301, 351);
  ASSERT_EQ(records.size(), 1u);
  r.on_event({350, LoopEventKind::overrun_fault, static_cast<std::int64_t>(OverrunFault::consecutive)});  // detail only
  r.on_event(fault_event(350, FaultKind::overrun, 0));
  const std::vector<FlightRecord> later = feed(r, 351, 400);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].path, (dir.path() / "jointd-flight-20261213T083005Z-tick350.csv").string());
  const FlightFile f = read_flight_file(later[0].path);
  EXPECT_EQ(*f.ticks().begin(), 250u);  // overlaps the first file: each file stands on its own
  EXPECT_EQ(*f.ticks().rbegin(), 370u);
  EXPECT_EQ(f.comment("fault"), "overrun, tick 350, time_s 0.350000, joint 0 (shoulder)");
}

TEST(FlightRecorder, FinishWritesTheWindowOfALoopThatEndedAtItsFault) {
  test::TempDir dir("flight-finish");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 251);
  r.on_event(fault_event(250, FaultKind::feedback_lost, 0));
  const std::optional<FlightRecord> rec = r.finish();
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->samples, 101u);
  EXPECT_EQ(read_flight_file(rec->path).comment("samples"), "101, 100 before the fault's tick");
  EXPECT_FALSE(r.finish());  // nothing open any more
}

TEST(FlightRecorder, ARequestedStopAndOtherEventsOpenNoWindow) {
  test::TempDir dir("flight-stop");
  FlightRecorder r(setup_in(dir.path()));
  feed(r, 0, 100);
  r.on_event(fault_event(99, FaultKind::stop_requested, 0));
  r.on_event({99, LoopEventKind::overrun, 2});
  r.on_event({99, LoopEventKind::io_status_changed, static_cast<std::int64_t>(hal::IoStatus::bus_error)});
  r.on_event({99, LoopEventKind::overrun_fault, static_cast<std::int64_t>(OverrunFault::window)});
  r.on_event({99, LoopEventKind::halted, static_cast<std::int64_t>(hal::DriveStop::quick_stop)});
  EXPECT_TRUE(feed(r, 100, 300).empty());
  EXPECT_FALSE(r.finish());
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(FlightRecorder, AnUnwritableDirectoryIsReportedNotThrown) {
  test::TempDir dir("flight-unwritable");
  std::ofstream(dir.path() / "a-file") << "not a directory";  // fails for root too, unlike permissions
  FlightRecorderSetup setup = setup_in(dir.path() / "a-file" / "flight");
  FlightRecorder r(std::move(setup));
  feed(r, 0, 11);
  r.on_event(fault_event(10, FaultKind::drive_fault, 0));
  std::optional<FlightRecord> rec;
  ASSERT_NO_THROW(rec = r.finish());
  ASSERT_TRUE(rec);
  EXPECT_THAT(rec->error, HasSubstr("Not a directory"));
  EXPECT_THAT(describe(*rec),
              StartsWith("flight recorder: cannot write " + (dir.path() / "a-file" / "flight").string() +
                         "/jointd-flight-20261213T083005Z-tick10.csv: cannot create "));
  EXPECT_THAT(describe(*rec), HasSubstr("(11 samples, fault drive_fault at tick 10)"));
}

TEST(FlightRecorder, NeverOverwritesAnEarlierRecordOfTheSameNameAndSecond) {
  test::TempDir dir("flight-same-name");
  std::vector<std::string> paths;
  for (int run = 0; run < 2; ++run) {  // a daemon restarted within a second that faults at the same tick
    FlightRecorder r(setup_in(dir.path()));
    feed(r, 0, 6);
    r.on_event(fault_event(5, FaultKind::heartbeat_lost, 0));
    paths.push_back(r.finish()->path);
  }
  EXPECT_EQ(paths[0], (dir.path() / "jointd-flight-20261213T083005Z-tick5.csv").string());
  EXPECT_EQ(paths[1], (dir.path() / "jointd-flight-20261213T083005Z-tick5-2.csv").string());
  EXPECT_EQ(read_flight_file(paths[0]).rows.size(), 6u * kJoints);
  EXPECT_EQ(read_flight_file(paths[1]).rows.size(), 6u * kJoints);
}

TEST(FlightRecorder, KeepingSamplesAllocatesNothing) {
  test::TempDir dir("flight-no-alloc");
  FlightRecorder r(setup_in(dir.path()));
  const TelemetrySample s = sample(0);
  const LoopEvent overrun{0, LoopEventKind::overrun, 1};
  test::start_counting_allocations();
  for (std::uint64_t k = 0; k < 1000; ++k) {  // around the buffer several times
    TelemetrySample next = s;
    next.tick = k;
    (void)r.record(next);
    (void)r.on_event(overrun);
  }
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
}

TEST(FlightRecorder, RejectsANonPositivePeriod) {
  FlightRecorderSetup setup;
  setup.period_s = 0.0;
  EXPECT_THROW(FlightRecorder{setup}, std::invalid_argument);
}

}  // namespace
}  // namespace jointd
