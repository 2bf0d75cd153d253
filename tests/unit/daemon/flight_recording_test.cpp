#include "daemon/flight_recording.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "safety/fault.hpp"
#include "support/temp_dir.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::StartsWith;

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
  const std::string flight = (dir.path() / "flight").string();  // created at start-up
  test::TempFile config("flight-recording.yaml",
                        daemon_config_with("flight_recorder: {directory: " + flight + ", pre_fault_s: 0.01, post_fault_s: 0}\n"));
  std::optional<FlightRecorder> recorder = make_flight_recorder(load_daemon_config(config.path()), {"shoulder", "elbow"});
  ASSERT_TRUE(recorder);
  EXPECT_TRUE(std::filesystem::is_directory(flight));
  EXPECT_EQ(recorder->capacity_samples(), 11u);  // 10 ticks at 1 kHz, and the fault's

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

  std::ifstream in(rec->path);
  std::vector<std::string> header;
  for (std::string line; std::getline(in, line) && line.rfind("# ", 0) == 0;) header.push_back(line);
  ASSERT_GE(header.size(), 5u);
  EXPECT_THAT(header[1], StartsWith("# version: jointd "));
  EXPECT_EQ(header[2], "# config: " + config.path());
  const std::string digest = sha256sum_of(config.path());
  ASSERT_EQ(digest.size(), 64u);
  EXPECT_EQ(header[3], "# config_sha256: " + digest);
  EXPECT_EQ(header[4], "# fault: feedback_stale, tick 20, time_s 0.020000, joint 0 (shoulder)");
}

TEST(FlightRecording, AnEmptyDirectoryTurnsItOff) {
  test::TempFile config("flight-off.yaml", daemon_config_with("flight_recorder: {directory: \"\"}\n"));
  EXPECT_FALSE(make_flight_recorder(load_daemon_config(config.path()), {}));
}

TEST(FlightRecording, ADirectoryThatCannotBeCreatedIsNoStartUpError) {
  test::TempDir dir("flight-recording-bad");
  std::ofstream(dir.path() / "a-file") << "x";
  test::TempFile config("flight-bad.yaml", daemon_config_with("flight_recorder: {directory: " +
                                                               (dir.path() / "a-file" / "flight").string() + "}\n"));
  EXPECT_TRUE(make_flight_recorder(load_daemon_config(config.path()), {}));
}

}  // namespace
}  // namespace jointd
