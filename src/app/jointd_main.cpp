// jointd: the real-time joint control daemon. See README.md and docs/.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/command_line.hpp"
#include "config/config_error.hpp"
#include "config/config_paths.hpp"
#include "config/daemon_config.hpp"
#include "daemon/commission.hpp"
#include "daemon/daemon.hpp"
#include "daemon/logging.hpp"

namespace {

// The output directories a run writes into (relative ones in the config already resolved against
// the config file), with the setting that names each: telemetry, flight records, the summary.
std::vector<std::pair<std::filesystem::path, std::string>> output_directories(const jointd::DaemonConfig& c,
                                                                              const jointd::DaemonOptions& options) {
  std::vector<std::pair<std::filesystem::path, std::string>> dirs;
  auto file_in = [&](const std::string& file, const char* setting) {
    if (file.empty()) return;
    const std::filesystem::path parent = std::filesystem::path(file).parent_path();
    dirs.emplace_back(parent.empty() ? std::filesystem::path(".") : parent, setting);
  };
  file_in(c.telemetry.csv_path, "telemetry.csv_path");
  if (!c.flight_recorder.directory.empty()) dirs.emplace_back(c.flight_recorder.directory, "flight_recorder.directory");
  file_in(options.summary_json_path, "--summary-json");
  return dirs;
}

// --check-config: what loading cannot see, because it touches no files — an output directory
// that cannot be created or written (each is tried, and nothing left behind). Returns the exit code.
int check_config(const std::string& path, const jointd::DaemonOptions& options) {
  const jointd::DaemonConfig config = jointd::load_daemon_config(path);
  int code = jointd::kExitOk;
  for (const auto& [dir, setting] : output_directories(config, options))
    if (const std::optional<std::string> why = jointd::output_directory_problem(dir)) {
      spdlog::error("config error: {}: {}: the directory {} cannot be created or written ({})", path, setting,
                    dir.string(), *why);
      code = jointd::kExitConfigError;
    }
  for (const std::string& note : config.notes) std::cout << path << ": " << note << "\n";
  for (const std::string& warning : config.warnings) std::cout << path << ": warning: " << warning << "\n";
  if (code == jointd::kExitOk) std::cout << path << ": valid\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointd: makes robot-arm joints follow a planned trajectory (SCHED_FIFO loop)", "jointd"};
  std::string config_path, check_path, commission_path;
  jointd::DaemonOptions options;
  auto* run = app.add_option("--config", config_path, "config file (YAML) to run");
  auto* check = app.add_option("--check-config", check_path, "only validate this config file");
  auto* commission =
      app.add_option("--commission", commission_path,
                     "commission the drives of this config (backend can) without enabling them, and report");
  run->excludes(check);
  commission->excludes(run)->excludes(check);
  app.add_option("--summary-json", options.summary_json_path, "write the end-of-run summary here as JSON");
  jointd::add_version_flag(app, "jointd");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return jointd::command_line_exit(app, e, "jointd", std::cout, std::cerr);
  }
  if (config_path.empty() && check_path.empty() && commission_path.empty()) {
    std::cerr << "jointd: --config FILE, --check-config FILE or --commission FILE is required (see jointd --help)\n";
    return jointd::kExitUsage;
  }

  jointd::setup_logging();
  jointd::block_stop_signals();  // before any thread starts: only the main thread takes them
  try {
    if (!check_path.empty()) return check_config(check_path, options);
    if (!commission_path.empty()) return jointd::run_commission(jointd::load_daemon_config(commission_path), std::cout);
    const jointd::DaemonConfig config = jointd::load_daemon_config(config_path);
    for (const std::string& note : config.notes) spdlog::info("{}", note);
    for (const std::string& warning : config.warnings) spdlog::warn("{}", warning);
    // The telemetry file's directory, created now so that a missing out/ is no start-up failure
    // (the flight recorder creates its own at the first record).
    if (!config.telemetry.csv_path.empty())
      jointd::make_output_directory(std::filesystem::path(config.telemetry.csv_path).parent_path(),
                                    "telemetry.csv_path");
    return jointd::run_daemon(config, options);
  } catch (const jointd::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return jointd::kExitConfigError;
  } catch (const std::exception& e) {
    spdlog::error("failed: {}", e.what());
    return jointd::kExitStartupFailure;
  }
}
