#include "daemon/flight_recording.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "safety/fault.hpp"
#include "support/temp_dir.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// What spdlog's default logger says while it lives.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    auto logger = std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_));
    logger->set_pattern("%l %v");
    spdlog::set_default_logger(logger);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::ostringstream text_;
};

// sha256sum's digest of the file: computed independently of jointd's own SHA-256.
std::string sha256sum_of(const std::string& path) {
  std::FILE* p = ::popen(("sha256sum '" + path + "'").c_str(), "r");
  char hex[65] = {};
  const std::size_t n = p ? std::fread(hex, 1, 64, p) : 0;
  if (p) ::pclose(p);
  return std::string(hex, n);
}

std::string daemon_config_with(const std::string& flight_recorder_block) {
  std::ifstream in("tests/data/daemon-short.yaml");
  std::stringstream text;
  text << in.rdbuf() << flight_recorder_block;
  return text.str();
}

TEST(FlightRecording, TheRecordNamesTheConfigWithItsSha256AndTheVersion) {
  test::TempDir dir("flight-recording");
  const std::string flight = (dir.path() / "flight" / "records").string();  // created by the first record
  test::TempFile config("flight-recording.yaml", daemon_config_with("flight_recorder: {directory: " + flight +
                                                                    ", pre_fault_s: 0.01, post_fault_s: 0}\n"));
  std::optional<FlightRecorder> recorder =
      make_flight_recorder(load_daemon_config(config.path()), {"shoulder", "elbow"});
  ASSERT_TRUE(recorder);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "flight"));  // starting leaves nothing behind
  EXPECT_EQ(recorder->capacity_samples(), 11u);                  // 10 ticks at 1 kHz, and the fault's

  for (std::uint64_t k = 0; k <= 20; ++k) {
    TelemetrySample s{};
    s.tick = k;
    s.joint_count = 2;
    recorder->record(s);
  }
  recorder->on_event({20, LoopEventKind::fault, static_cast<std::int64_t>(FaultKind::feedback_stale), 0});
  const std::optional<FlightRecord> rec = recorder->finish();
  ASSERT_TRUE(rec);
  ASSERT_EQ(rec->error, "");
  EXPECT_EQ(rec->samples, 11u);
  EXPECT_EQ(std::filesystem::path(rec->path).parent_path(), flight);

  std::ifstream in(rec->path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line) && line.rfind("# ", 0) == 0;) header.push_back(line);
  ASSERT_GE(header.size(), 5u);
  EXPECT_THAT(header[1], StartsWith("# version: jointd "));
  EXPECT_EQ(header[2], "# config: " + config.path());  // absolute already; relative ones are made absolute
  const std::string digest = sha256sum_of(config.path());
  ASSERT_EQ(digest.size(), 64u);
  EXPECT_EQ(header[3], "# config_sha256: " + digest);
  EXPECT_EQ(header[4], "# fault: feedback_stale, tick 20, time_s 0.020000, joint 0 (shoulder)");
}

TEST(FlightRecording, AnEmptyDirectoryTurnsItOff) {
  test::TempFile config("flight-off.yaml", daemon_config_with("flight_recorder: {directory: \"\"}\n"));
  EXPECT_FALSE(make_flight_recorder(load_daemon_config(config.path()), {}));
}

TEST(FlightRecording, ADirectoryThatCannotBeCreatedIsAWarningNotAStartUpError) {
  test::TempDir dir("flight-recording-bad");
  std::ofstream(dir.path() / "a-file") << "x";
  test::TempFile config(
      "flight-bad.yaml",
      daemon_config_with("flight_recorder: {directory: " + (dir.path() / "a-file" / "flight").string() + "}\n"));
  CapturedLog log;
  EXPECT_TRUE(make_flight_recorder(load_daemon_config(config.path()), {}));
  EXPECT_THAT(log.text(),
              HasSubstr("warning flight recorder: cannot write to " + (dir.path() / "a-file" / "flight").string() +
                        " (" + (dir.path() / "a-file").string() + " is not a directory)"));
}

TEST(FlightRecording, StartUpLogsWhatIsKeptAndRecordsAreLoggedWithTheirPath) {
  test::TempDir dir("flight-recording-log");
  test::TempFile config("flight-log.yaml",
                        daemon_config_with("flight_recorder: {directory: " + dir.path().string() + "}\n"));
  CapturedLog log;
  std::optional<FlightRecorder> recorder = make_flight_recorder(load_daemon_config(config.path()), {});
  EXPECT_THAT(log.text(), HasSubstr("info flight recorder: " + dir.path().string() +
                                    ", 5 s before a fault and 0.5 s after (5501 samples, "));
  EXPECT_THAT(log.text(), ::testing::Not(HasSubstr("warning")));
  FlightRecord written{"/x/jointd-flight-20261213T083005Z-tick7.csv", 8, {{7, "bus_off", 0}}, ""};
  log_flight_record(written);
  EXPECT_THAT(log.text(), HasSubstr("warning flight recorder: wrote /x/jointd-flight-20261213T083005Z-tick7.csv "
                                    "(8 samples, fault bus_off at tick 7)"));
  written.error = "No space left on device";
  log_flight_record(written);
  EXPECT_THAT(log.text(), HasSubstr("error flight recorder: cannot write /x/"));
}

}  // namespace
}  // namespace jointd
