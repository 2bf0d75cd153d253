// Paths in a config are relative to the config file, output
// directories are checked (--check-config) or created with the reason when they cannot be, a
// CPU the machine lacks and a jointsim file given to jointd are config errors.
#include "config/config_paths.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "config/daemon_config.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_dir.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string short_config() {
  std::ifstream in("tests/data/daemon-short.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string error_of(const std::string& path) {
  return test::config_error_of([&] { load_daemon_config(path); });
}

TEST(ConfigPaths, ARelativePathIsRelativeToTheConfigFilesDirectory) {
  EXPECT_EQ(resolve_config_path("config/sim.yaml", "../out/x.csv"), "config/../out/x.csv");
  EXPECT_EQ(resolve_config_path("/etc/jointd/jointd.yaml", "t.csv"), "/etc/jointd/t.csv");
  EXPECT_EQ(resolve_config_path("jointd.yaml", "t.csv"), "t.csv");  // in the working directory
  EXPECT_EQ(resolve_config_path("config/sim.yaml", "/var/lib/jointd/t.csv"), "/var/lib/jointd/t.csv");
  EXPECT_EQ(resolve_config_path("config/sim.yaml", ""), "");  // empty: off, stays off
}

TEST(ConfigPaths, TelemetryAndFlightRecorderPathsFollowTheConfigFileNotTheWorkingDirectory) {
  const test::TempDir dir("config-paths");
  const std::filesystem::path file = dir.path() / "run.yaml";
  // The fixture already has a telemetry block: replace it rather than duplicate the key.
  std::string text = short_config();
  text.replace(
      text.find("telemetry: {ring_capacity_samples: 4096}"), 40,
      "telemetry: {csv_path: out/t.csv, ring_capacity_samples: 4096}\nflight_recorder: {directory: ../flight}");
  std::ofstream(file) << text;
  const DaemonConfig c = load_daemon_config(file.string());
  EXPECT_EQ(c.telemetry.csv_path, (dir.path() / "out/t.csv").string());
  EXPECT_EQ(c.flight_recorder.directory, (dir.path() / "../flight").string());
}

TEST(ConfigPaths, AnOutputDirectoryThatCannotBeCreatedIsFoundLeavingNothingBehind) {
  const test::TempDir dir("config-paths-out");
  EXPECT_EQ(output_directory_problem(dir.path()), std::nullopt);
  EXPECT_EQ(output_directory_problem(dir.path() / "a/b/c"), std::nullopt);  // can be created
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));                       // neither a/b/c nor the file tried in it
  // Permissions say yes (root may write to /proc), creating says no: it is tried.
  const auto proc = output_directory_problem("/proc/nope");
  ASSERT_TRUE(proc.has_value());
  EXPECT_THAT(*proc, HasSubstr("/proc/nope cannot be created: "));
  std::ofstream(dir.path() / "file") << "x";
  const auto problem = output_directory_problem(dir.path() / "file/sub");
  ASSERT_TRUE(problem.has_value());
  EXPECT_THAT(*problem, HasSubstr((dir.path() / "file").string() + " is not a directory"));
  if (::geteuid() != 0) {  // root may write anywhere
    std::filesystem::create_directories(dir.path() / "ro");
    std::filesystem::permissions(dir.path() / "ro",
                                 std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    const auto denied = output_directory_problem(dir.path() / "ro/x");
    ASSERT_TRUE(denied.has_value());
    EXPECT_THAT(*denied, HasSubstr("Permission denied"));
    std::filesystem::permissions(dir.path() / "ro", std::filesystem::perms::owner_all);
  }
}

TEST(ConfigPaths, MakingAnOutputDirectoryCreatesParentsOrNamesItWithTheReason) {
  const test::TempDir dir("config-paths-make");
  make_output_directory(dir.path() / "x/y", "telemetry.csv_path");
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "x/y"));
  make_output_directory(dir.path() / "x/y", "telemetry.csv_path");  // exists: nothing to do
  std::ofstream(dir.path() / "file") << "x";
  try {
    make_output_directory(dir.path() / "file/sub", "telemetry.csv_path");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot create the directory " + (dir.path() / "file/sub").string() +
                                    " (telemetry.csv_path): Not a directory"));
  }
}

TEST(DaemonConfigChecks, ACpuTheMachineDoesNotHaveIsAConfigErrorWithItsPosition) {
  const long cpus = ::sysconf(_SC_NPROCESSORS_CONF);
  ASSERT_GT(cpus, 0);
  if (cpus > 1023) GTEST_SKIP() << "this machine has every CPU number the config allows";
  const test::TempDir dir("config-cpus");
  const std::filesystem::path file = dir.path() / "cpus.yaml";
  std::string text = short_config();
  text.replace(text.find("realtime: {policy: ignore, priority: 80}"), 40,
               "realtime: {policy: ignore, priority: 80, cpu_affinity: [0, " + std::to_string(cpus) + "]}");
  std::ofstream(file) << text;
  EXPECT_THAT(error_of(file.string()), HasSubstr("realtime.cpu_affinity[1]: CPU " + std::to_string(cpus) +
                                                 " is not on this machine; allowed: 0 to " + std::to_string(cpus - 1)));
}

TEST(DaemonConfigChecks, AJointsimScenariosFileGivenToJointdSaysSo) {
  const std::string e = error_of("config/paper.yaml");
  EXPECT_THAT(e, HasSubstr("scenarios: this is a jointsim simulation config"));
  EXPECT_THAT(e, HasSubstr("jointsim --config"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("missing required key 'controller'")));
}

TEST(DaemonConfigChecks, LookingForScenariosDoesNotMakeItAnAllowedKey) {
  const test::TempDir dir("config-allowed");
  const std::filesystem::path file = dir.path() / "typo.yaml";
  std::ofstream(file) << short_config() << "overun: {}\n";
  const std::string e = error_of(file.string());
  EXPECT_THAT(e, HasSubstr("unknown key 'overun'"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("scenarios")));
}

}  // namespace
}  // namespace jointd
