#include "config/flight_recorder_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/daemon_config.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

FlightRecorderSettings read(const std::string& yaml) {
  test::TempFile f("flight.yaml", yaml);
  YamlMap root = load_yaml_file(f.path());
  FlightRecorderSettings s = read_flight_recorder_settings(root.map("flight_recorder"));
  root.finish();
  return s;
}

std::string error_of(const std::string& yaml) {
  return test::config_error_of([&] { read(yaml); });
}

TEST(FlightRecorderConfig, DefaultsAreOnUnderTheServicesStateDirectory) {
  const FlightRecorderSettings s = read("flight_recorder: {}\n");
  EXPECT_EQ(s.directory, "/var/lib/jointd/flight");
  EXPECT_DOUBLE_EQ(s.pre_fault_s, 5.0);
  EXPECT_DOUBLE_EQ(s.post_fault_s, 0.5);
}

TEST(FlightRecorderConfig, ReadsEveryKeyAndAnEmptyDirectoryTurnsItOff) {
  const FlightRecorderSettings s =
      read("flight_recorder: {directory: out/flight, pre_fault_s: 2.5, post_fault_s: 0}\n");
  // Relative to the config file's folder (the temporary directory here), not the working one.
  EXPECT_EQ(s.directory, (std::filesystem::temp_directory_path() / "out/flight").string());
  EXPECT_DOUBLE_EQ(s.pre_fault_s, 2.5);
  EXPECT_DOUBLE_EQ(s.post_fault_s, 0.0);
  EXPECT_EQ(read("flight_recorder: {directory: \"\"}\n").directory, "");
}

TEST(FlightRecorderConfig, RejectsBadValuesAndUnknownKeys) {
  EXPECT_THAT(
      error_of("flight_recorder: {pre_fault_s: -1}\n"),
      HasSubstr("flight_recorder.pre_fault_s: value '-1' is out of range; allowed: a finite number in [0, 60]"));
  EXPECT_THAT(error_of("flight_recorder: {post_fault_s: 11}\n"), HasSubstr("flight_recorder.post_fault_s: value '11'"));
  EXPECT_THAT(error_of("flight_recorder: {pre_fault: 1}\n"),
              HasSubstr("flight_recorder.pre_fault: unknown key 'pre_fault'"));
  EXPECT_THAT(error_of("flight_recorder: {directory: [a]}\n"),
              HasSubstr("flight_recorder.directory: expected a string"));
}

TEST(FlightRecorderConfig, IsPartOfTheDaemonConfig) {
  std::ifstream in("tests/data/daemon-short.yaml");
  std::stringstream text;
  text << in.rdbuf() << "flight_recorder: {directory: /tmp/x, pre_fault_s: 1}\n";
  test::TempFile f("daemon-flight.yaml", text.str());
  const DaemonConfig c = load_daemon_config(f.path());
  EXPECT_EQ(c.flight_recorder.directory, "/tmp/x");
  EXPECT_DOUBLE_EQ(c.flight_recorder.pre_fault_s, 1.0);
  EXPECT_DOUBLE_EQ(c.flight_recorder.post_fault_s, 0.5);
  EXPECT_EQ(load_daemon_config("tests/data/daemon-short.yaml").flight_recorder.directory, "/var/lib/jointd/flight");
}

}  // namespace
}  // namespace jointd
