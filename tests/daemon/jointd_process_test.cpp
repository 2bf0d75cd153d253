// jointd as a process: the run to completion, the summary, telemetry, signals, systemd notify,
// bad configs. JOINTD_EXE and JOINTSIM_EXE are the built binaries.
#include <sys/socket.h>
#include <sys/un.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_process.hpp"
#include "support/temp_dir.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

std::size_t count_lines(const std::string& path) {
  std::ifstream f(path);
  std::size_t n = 0;
  for (std::string line; std::getline(f, line);) ++n;
  return n;
}

TEST(JointdProcess, RunsTheTrajectoryAndMatchesJointsimOnTheSameFile) {
  const std::string summary = "/tmp/jointd-summary-" + std::to_string(::getpid()) + ".json";
  const std::string csv = "/tmp/jointd-telemetry-" + std::to_string(::getpid()) + ".csv";
  test::TempFile config("daemon.yaml", [&] {
    std::ifstream f("tests/data/daemon-short.yaml");
    std::stringstream s;
    s << f.rdbuf();
    std::string text = s.str();
    return text.replace(text.find("telemetry: {"), 12, "telemetry: {csv_path: " + csv + ", ");
  }());
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", summary});
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();
  EXPECT_THAT(jointd.out(), HasSubstr("Tracking (combined controller), run completed"));

  test::ChildProcess jointsim(JOINTSIM_EXE, {"--config", config.path(), "--format", "json"});
  ASSERT_EQ(jointsim.wait(), 0) << jointsim.err();
  const nlohmann::json offline = nlohmann::json::parse(jointsim.out())["runs"][0];
  const nlohmann::json s = read_json(summary);

  EXPECT_EQ(s["end"], "completed");
  EXPECT_EQ(s["cycles"].get<std::size_t>(), offline["samples"].get<std::size_t>());
  EXPECT_NEAR(s["e_max_rad"].get<double>(), offline["e_max_rad"].get<double>(), 1e-12);
  EXPECT_NEAR(s["rmse_rad"].get<double>(), offline["rmse_rad"].get<double>(), 1e-12);
  EXPECT_NEAR(s["percent_error"].get<double>(), offline["percent_error"].get<double>(), 1e-9);
  for (const char* key : {"overruns", "telemetry_dropped", "minor_faults_in_loop"})
    EXPECT_TRUE(s[key].is_number()) << key;
  for (const char* key : {"wake_latency_us", "compute_us"})
    for (const char* q : {"p50", "p99", "max"}) EXPECT_TRUE(s[key][q].is_number()) << key << "." << q;
  EXPECT_EQ(s["telemetry_dropped"], 0);
  EXPECT_EQ(s["minor_faults_in_loop"], 0);
  if (::geteuid() == 0) {
    EXPECT_EQ(s["sched_policy"], "SCHED_FIFO");
  }
  // Header, then one row per joint per tick.
  EXPECT_EQ(count_lines(csv), 1 + 2 * s["cycles"].get<std::size_t>());
  std::remove(summary.c_str());
  std::remove(csv.c_str());
}

// config/sim-adaptive.yaml: jointd adapts its feedforward in the loop, through the control step
// jointsim runs, and gives config/adaptive.yaml's adaptive figures; jointsim on the same file too.
TEST(JointdProcess, SimAdaptiveGivesTheAdaptiveScenariosFiguresAndJointsimAgrees) {
  const std::string summary = "/tmp/jointd-sim-adaptive-" + std::to_string(::getpid()) + ".json";
  const std::string csv = "/tmp/jointd-sim-adaptive-" + std::to_string(::getpid()) + ".csv";
  test::TempFile config("sim-adaptive.yaml", [&] {
    std::ifstream f("config/sim-adaptive.yaml");
    std::stringstream s;
    s << f.rdbuf();
    std::string text = s.str();
    const std::string key = "csv_path: ../out/sim-adaptive-telemetry.csv";
    return text.replace(text.find(key), key.size(), "csv_path: " + csv);
  }());
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", summary});
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();
  const nlohmann::json s = read_json(summary);
  EXPECT_EQ(s["end"], "completed");

  test::ChildProcess same_file(JOINTSIM_EXE, {"--config", config.path(), "--format", "json"});
  ASSERT_EQ(same_file.wait(), 0) << same_file.err();
  const nlohmann::json offline = nlohmann::json::parse(same_file.out())["runs"][0];
  test::ChildProcess scenarios(JOINTSIM_EXE, {"--config", "config/adaptive.yaml", "--format", "json"});
  ASSERT_EQ(scenarios.wait(), 0) << scenarios.err();
  const nlohmann::json all = nlohmann::json::parse(scenarios.out());
  nlohmann::json adaptive;
  for (const nlohmann::json& run : all["runs"])
    if (run["scenario"] == "adaptive") adaptive = run;
  ASSERT_FALSE(adaptive.is_null()) << scenarios.out();

  // The tracked ticks, then the controlled stop from rest: its 0.5 s deceleration
  // (faults.controlled_stop_s), then 0.1 s held at rest.
  EXPECT_EQ(s["cycles"].get<std::size_t>(), offline["samples"].get<std::size_t>() + 500 + 100);
  EXPECT_EQ(offline["samples"], adaptive["samples"]);
  EXPECT_NEAR(s["e_max_rad"].get<double>(), adaptive["e_max_rad"].get<double>(), 1e-9);
  EXPECT_NEAR(s["rmse_rad"].get<double>(), adaptive["rmse_rad"].get<double>(), 1e-9);
  EXPECT_NEAR(offline["e_max_rad"].get<double>(), s["e_max_rad"].get<double>(), 1e-12);
  EXPECT_NEAR(offline["rmse_rad"].get<double>(), s["rmse_rad"].get<double>(), 1e-12);
  // Adaptation matters here: the paper's controller under the same error and delay is worse.
  EXPECT_LT(s["e_max_rad"].get<double>(), 2e-4);
  std::remove(summary.c_str());
  std::remove(csv.c_str());
}

TEST(JointdProcess, SigtermStopsTheLoopAndExitsZero) {
  test::TempFile config("long.yaml", R"(controller: combined
control_period_s: 0.001
realtime: {policy: ignore}
overrun: {max_consecutive: 0, max_in_window: 0}
backend: sim
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 60}]}
)");
  const std::string summary = "/tmp/jointd-sigterm-" + std::to_string(::getpid()) + ".json";
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", summary});
  std::this_thread::sleep_for(700ms);
  jointd.signal(SIGTERM);
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();
  EXPECT_THAT(jointd.err(), HasSubstr("SIGTERM received"));
  const nlohmann::json s = read_json(summary);
  EXPECT_THAT(s["end"].get<std::string>(), HasSubstr("stop requested at tick"));
  EXPECT_EQ(s["fault"]["kind"], "stop_requested");
  EXPECT_EQ(s["fault"]["reaction"], "controlled_stop");
  EXPECT_GT(s["cycles"].get<int>(), 0);
  EXPECT_LT(s["cycles"].get<int>(), 61'000);
  std::remove(summary.c_str());
}

TEST(JointdProcess, NotifiesSystemdReadyStatusAndWatchdogOverARealSocket) {
  const std::string path = "/tmp/jointd-notify-proc-" + std::to_string(::getpid());
  const int sock = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  path.copy(addr.sun_path, sizeof addr.sun_path - 1);
  ::unlink(path.c_str());
  ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  timeval tv{0, 200'000};
  ::setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);

  test::ChildProcess jointd(JOINTD_EXE, {"--config", "tests/data/daemon-short.yaml"},
                            {"NOTIFY_SOCKET=" + path, "WATCHDOG_USEC=100000"});
  std::vector<std::string> got;
  char buf[512];
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < until) {
    const ssize_t n = ::recv(sock, buf, sizeof buf, 0);
    if (n > 0) got.emplace_back(buf, static_cast<std::size_t>(n));
    if (!got.empty() && got.back().find("STOPPING=1") != std::string::npos) break;
  }
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();
  ::close(sock);
  ::unlink(path.c_str());
  auto has = [&](const std::string& m) {
    return std::any_of(got.begin(), got.end(), [&](const std::string& g) { return g.find(m) != std::string::npos; });
  };
  EXPECT_TRUE(has("READY=1"));
  EXPECT_TRUE(has("STATUS=moving: tick"));  // the configured trajectory under way (daemon/daemon_state.hpp)
  EXPECT_TRUE(has("WATCHDOG=1"));
  EXPECT_TRUE(has("STOPPING=1"));
}

TEST(JointdProcess, BadConfigIsRejectedWithFileLineAndKeyBeforeAnythingStarts) {
  test::TempFile config("bad.yaml", "controller: combined\ncontrol_period_s: 0.001\nbackend: sim\njoints: []\n");
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path()});
  EXPECT_EQ(jointd.wait(), 2);
  EXPECT_THAT(jointd.err(), HasSubstr("bad.yaml:4:9: joints: expected 1 to 8 joints, got 0"));
  EXPECT_THAT(jointd.err(), ::testing::Not(HasSubstr("control loop running")));
}

TEST(JointdProcess, CheckConfigOnlyValidates) {
  test::ChildProcess ok(JOINTD_EXE, {"--check-config", "config/sim.yaml"});
  EXPECT_EQ(ok.wait(), 0);
  EXPECT_THAT(ok.out(), HasSubstr("config/sim.yaml: valid"));
  test::ChildProcess missing(JOINTD_EXE, {"--check-config", "/nonexistent.yaml"});
  EXPECT_EQ(missing.wait(), 2);
  EXPECT_THAT(missing.err(), HasSubstr("/nonexistent.yaml: cannot open the file"));
}

// tests/data/daemon-short.yaml with one line replaced: the short run the process tests vary.
std::string daemon_short_with(const std::string& from, const std::string& to) {
  std::ifstream in("tests/data/daemon-short.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find(from), from.size(), to);
  return s;
}

TEST(JointdProcess, TelemetryGoesBesideTheConfigFileAndItsFolderIsCreated) {
  const test::TempDir dir("relative-telemetry");
  const std::filesystem::path config = dir.path() / "run.yaml";
  std::ofstream(config) << daemon_short_with("telemetry: {ring_capacity_samples: 4096}",
                                             "telemetry: {csv_path: out/t.csv, ring_capacity_samples: 4096}\n"
                                             "flight_recorder: {directory: \"\"}");
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.string()});
  EXPECT_EQ(jointd.wait(), 0) << jointd.err();
  EXPECT_GT(count_lines((dir.path() / "out/t.csv").string()), 100u);  // not ./out/t.csv of the working directory
}

TEST(JointdProcess, CheckConfigTriesEachOutputDirectoryAndLeavesNothingBehind) {
  const test::TempDir dir("check-outputs");
  const std::filesystem::path config = dir.path() / "run.yaml";
  std::ofstream(config) << daemon_short_with("telemetry: {ring_capacity_samples: 4096}",
                                             "telemetry: {csv_path: /proc/nope/oc.csv, ring_capacity_samples: 4096}\n"
                                             "flight_recorder: {directory: records/flight}");
  test::ChildProcess check(JOINTD_EXE, {"--check-config", config.string(), "--summary-json", "/proc/nope2/s.json"});
  EXPECT_EQ(check.wait(), 2);
  EXPECT_EQ(check.out(), "");
  EXPECT_THAT(check.err(), HasSubstr("telemetry.csv_path: the directory /proc/nope cannot be created or written "
                                     "(/proc/nope cannot be created: No such file or directory)"));
  EXPECT_THAT(check.err(), HasSubstr("--summary-json: the directory /proc/nope2 cannot be created or written"));
  EXPECT_THAT(check.err(), ::testing::Not(HasSubstr("flight_recorder")));  // creatable: fine
  // Creatable and tried: nothing is left of the flight records' directory.
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "records"));
}

TEST(JointdProcess, CheckConfigFindsAnOutputDirectoryThatCannotBeCreated) {
  const test::TempDir dir("unwritable-telemetry");
  std::ofstream(dir.path() / "file") << "x";
  const std::filesystem::path config = dir.path() / "run.yaml";
  std::ofstream(config) << daemon_short_with("telemetry: {ring_capacity_samples: 4096}",
                                             "telemetry: {csv_path: file/t.csv, ring_capacity_samples: 4096}\n"
                                             "flight_recorder: {directory: \"\"}");
  test::ChildProcess check(JOINTD_EXE, {"--check-config", config.string()});
  EXPECT_EQ(check.wait(), 2);
  EXPECT_EQ(check.out(), "");
  EXPECT_THAT(check.err(),
              HasSubstr("telemetry.csv_path: the directory " + (dir.path() / "file").string() +
                        " cannot be created or written (" + (dir.path() / "file").string() + " is not a directory)"));
  test::ChildProcess run(JOINTD_EXE, {"--config", config.string()});
  EXPECT_EQ(run.wait(), 1);  // a start-up failure, named with the reason
  EXPECT_THAT(run.err(),
              HasSubstr("cannot create the directory " + (dir.path() / "file").string() + " (telemetry.csv_path): "));
}

TEST(Programs, VersionNamesTheReleaseAndTheCommit) {
  for (const auto& [exe, name] :
       std::vector<std::pair<std::string, std::string>>{{JOINTD_EXE, "jointd"},
                                                        {JOINTSIM_EXE, "jointsim"},
                                                        {JOINTCTL_EXE, "jointctl"},
                                                        {JOINTD_SIMDRIVE_EXE, "jointd-simdrive"}}) {
    test::ChildProcess p(exe, {"--version"});
    EXPECT_EQ(p.wait(), 0) << name;
    EXPECT_THAT(p.out(), ::testing::MatchesRegex(name + " [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-zA-Z.-]+\\)\n"))
        << name;
  }
}

TEST(Programs, HelpNamesTheProgramNotItsPath) {
  for (const auto& [exe, name] :
       std::vector<std::pair<std::string, std::string>>{{JOINTD_EXE, "jointd"},
                                                        {JOINTSIM_EXE, "jointsim"},
                                                        {JOINTCTL_EXE, "jointctl"},
                                                        {JOINTD_SIMDRIVE_EXE, "jointd-simdrive"}}) {
    test::ChildProcess p(exe, {"--help"});
    EXPECT_EQ(p.wait(), 0) << name;
    EXPECT_THAT(p.out(), HasSubstr("Usage: " + name + " ")) << name;
    EXPECT_THAT(p.out(), ::testing::Not(HasSubstr("/" + name))) << name;
  }
}

TEST(Programs, AUsageErrorExitsTwoWithOneLineNotCli11sCodes) {
  for (const auto& [exe, name] :
       std::vector<std::pair<std::string, std::string>>{{JOINTD_EXE, "jointd"},
                                                        {JOINTSIM_EXE, "jointsim"},
                                                        {JOINTCTL_EXE, "jointctl"},
                                                        {JOINTD_SIMDRIVE_EXE, "jointd-simdrive"}}) {
    test::ChildProcess p(exe, {"--no-such-option"});
    EXPECT_EQ(p.wait(), 2) << name;  // CLI11 would exit 109
    EXPECT_EQ(p.out(), "") << name;
    // One line: what is wrong (which CLI11 check comes first differs: jointctl wants its command,
    // jointd-simdrive its --config), then the hint.
    EXPECT_THAT(p.err(), ::testing::MatchesRegex(name + ": [^\n]+ \\(see " + name + " --help\\)\n")) << name;
  }
  test::ChildProcess unknown(JOINTD_EXE, {"--no-such-option"});
  EXPECT_EQ(unknown.wait(), 2);
  EXPECT_EQ(unknown.err(), "jointd: The following argument was not expected: --no-such-option (see jointd --help)\n");
  test::ChildProcess bad_value(JOINTSIM_EXE, {"--config", "config/paper.yaml", "--format", "xml"});
  EXPECT_EQ(bad_value.wait(), 2);  // CLI11: 105
  EXPECT_THAT(bad_value.err(), HasSubstr("(see jointsim --help)"));
  test::ChildProcess both(JOINTD_EXE, {"--config", "a", "--check-config", "b"});
  EXPECT_EQ(both.wait(), 2);  // CLI11: 107
  EXPECT_THAT(both.err(), HasSubstr("jointd: --config excludes --check-config"));
}

TEST(JointdProcess, CheckConfigOnAJointsimFileSaysSo) {
  test::ChildProcess check(JOINTD_EXE, {"--check-config", "config/paper.yaml"});
  EXPECT_EQ(check.wait(), 2);
  EXPECT_THAT(check.err(), HasSubstr("config/paper.yaml:"));
  EXPECT_THAT(check.err(), HasSubstr("this is a jointsim simulation config"));
  EXPECT_THAT(check.err(), ::testing::Not(HasSubstr("missing required key 'controller'")));
}

TEST(JointdProcess, CheckConfigOnAReportOrSimdriveFileNamesItsKindAndProgram) {
  for (const auto& [file, kind] : std::vector<std::pair<std::string, std::string>>{
           {"config/report.yaml", "this is a jointsim report config, read by jointsim report --sections"},
           {"config/simdrive.yaml", "this is a jointd-simdrive config, read by jointd-simdrive --config"}}) {
    test::ChildProcess check(JOINTD_EXE, {"--check-config", file});
    EXPECT_EQ(check.wait(), 2) << file;
    EXPECT_THAT(check.err(), HasSubstr(file + ":")) << file;
    EXPECT_THAT(check.err(), HasSubstr(kind + ", not a jointd config")) << file;
    EXPECT_THAT(check.err(), ::testing::Not(HasSubstr("missing required key"))) << file;
  }
}

TEST(JointsimProcess, AServiceConfigSaysItHasNoTrajectoryToSimulate) {
  test::ChildProcess sim(JOINTSIM_EXE, {"--config", "config/service.yaml"});
  EXPECT_EQ(sim.wait(), 2);
  EXPECT_EQ(sim.out(), "");  // no table
  EXPECT_THAT(sim.err(), HasSubstr("config/service.yaml:8:1: mode: this is a jointd service config"));
}

// A short oneshot run on the in-process plant; `extra` goes at the top level.
std::string short_run(const std::string& extra, const std::string& limits = "",
                      const std::string& realtime = "{policy: ignore}") {
  return R"(controller: combined
control_period_s: 0.001
overrun: {max_consecutive: 0, max_in_window: 0}
backend: sim
realtime: )" +
         realtime + "\n" + extra + R"(
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}
)" + limits +
         R"(
    trajectory: {moves: [{target_rad: 0.5, duration_s: 0.2, start_delay_s: 0.0}]}
)";
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(JointdProcess, OnCompleteHoldKeepsTheJointAtTheTargetUntilSigterm) {
  // An arm without brakes falls when the end of the trajectory stops the drives: hold is the
  // default. The issue's move without dwell (0.9 s with its filter tail) is over a
  // second before SIGTERM; a hold without the gravity term sags 17 mrad (E_max 1.7e-2, not ~1e-4).
  std::string text = short_run("");
  const std::string move = "{target_rad: 0.5, duration_s: 0.2, start_delay_s: 0.0}";
  text.replace(text.find(move), move.size(), "{target_rad: -0.4, duration_s: 0.8, start_delay_s: 0.0}");
  test::TempFile config("hold.yaml", text);
  const std::string summary = "/tmp/jointd-hold-" + std::to_string(::getpid()) + ".json";
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", summary});
  std::this_thread::sleep_for(2000ms);
  jointd.signal(SIGTERM);
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();
  EXPECT_THAT(jointd.err(), HasSubstr("then holding the target until SIGTERM"));
  const nlohmann::json s = read_json(summary);
  EXPECT_EQ(s["fault"]["kind"], "stop_requested");
  EXPECT_EQ(s["fault"]["reaction"], "controlled_stop");
  EXPECT_GT(s["fault"]["tick"].get<int>(), 1400);  // held well past the table's end
  EXPECT_LT(s["e_max_rad"].get<double>(), 1e-3);   // and the hold tracked as the move did
  std::remove(summary.c_str());
}

TEST(JointdProcess, OnCompleteQuickStopAndControlledStopEndTheRunByThemselves) {
  for (const std::string choice : {"quick_stop", "controlled_stop"}) {
    test::TempFile config("end.yaml", short_run("on_complete: " + choice));
    const std::string summary = "/tmp/jointd-end-" + std::to_string(::getpid()) + ".json";
    test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", summary});
    ASSERT_EQ(jointd.wait(), 0) << jointd.err();
    EXPECT_THAT(jointd.out(), HasSubstr("run completed")) << choice;
    EXPECT_THAT(jointd.err(),
                HasSubstr(choice == "quick_stop" ? "drives halted (quick stop)" : "drives halted (disable voltage)"));
    EXPECT_EQ(read_json(summary)["end"], "completed");
    std::remove(summary.c_str());
  }
}

TEST(JointdProcess, AFailedStartLeavesThePreviousTelemetryAsItWas) {
  // The CSV is opened only once start-up has succeeded: a failed start truncates nothing.
  const std::string csv = "/tmp/jointd-failed-start-" + std::to_string(::getpid()) + ".csv";
  std::ofstream(csv) << "the previous run\n";
  // A CPU the machine lacks, enforced: the loop thread cannot be started.
  test::TempFile config("affinity.yaml", short_run("on_complete: quick_stop\ntelemetry: {csv_path: " + csv + "}", "",
                                                   "{policy: enforce, cpu_affinity: [1000]}"));
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path()});
  EXPECT_NE(jointd.wait(), 0) << jointd.err();
  EXPECT_EQ(slurp(csv), "the previous run\n");
  EXPECT_FALSE(std::ifstream(csv + ".1").good());
  std::remove(csv.c_str());
}

TEST(JointdProcess, ARunKeepsThePreviousRunsTelemetryAsDot1) {
  const std::string csv = "/tmp/jointd-rotation-" + std::to_string(::getpid()) + ".csv";
  for (const char* suffix : {"", ".1", ".2", ".3"}) std::remove((csv + suffix).c_str());
  test::TempFile config("rotate.yaml", short_run("on_complete: quick_stop\ntelemetry: {csv_path: " + csv + "}"));
  std::ofstream(csv) << "the run before\n";
  test::ChildProcess first(JOINTD_EXE, {"--config", config.path()});
  ASSERT_EQ(first.wait(), 0) << first.err();
  const std::string first_run = slurp(csv);
  EXPECT_EQ(slurp(csv + ".1"), "the run before\n");
  test::ChildProcess second(JOINTD_EXE, {"--config", config.path()});
  ASSERT_EQ(second.wait(), 0) << second.err();
  EXPECT_EQ(slurp(csv + ".1"), first_run);
  EXPECT_EQ(slurp(csv + ".2"), "the run before\n");
  EXPECT_GT(count_lines(csv), 100u);
  for (const char* suffix : {"", ".1", ".2", ".3"}) std::remove((csv + suffix).c_str());
}

TEST(JointdProcess, ASummaryThatCannotBeWrittenKeepsTheFaultsExitCode) {
  // The summary's write threw after the run, and a fault's exit 6 became 1.
  test::TempFile config("fault.yaml",
                        short_run("on_complete: quick_stop", "    limits: {max_following_error_rad: 1e-6}"));
  test::ChildProcess jointd(JOINTD_EXE, {"--config", config.path(), "--summary-json", "/nonexistent-dir/summary.json"});
  EXPECT_EQ(jointd.wait(), 6) << jointd.err();
  EXPECT_THAT(jointd.err(), HasSubstr("cannot write the summary to /nonexistent-dir/summary.json"));
  EXPECT_THAT(jointd.out(), HasSubstr("following_error"));
}

}  // namespace
}  // namespace jointd
