// jointd: the real-time joint control daemon. See README.md and docs/.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "daemon/daemon.hpp"
#include "daemon/logging.hpp"

int main(int argc, char** argv) {
  CLI::App app{"jointd: makes robot-arm joints follow a planned trajectory (SCHED_FIFO loop)"};
  std::string config_path, check_path;
  jointd::DaemonOptions options;
  auto* run = app.add_option("--config", config_path, "config file (YAML) to run");
  auto* check = app.add_option("--check-config", check_path, "only validate this config file");
  run->excludes(check);
  app.add_option("--summary-json", options.summary_json_path, "write the end-of-run summary here as JSON");
  CLI11_PARSE(app, argc, argv);
  if (config_path.empty() && check_path.empty()) {
    std::cerr << app.help() << "\njointd: --config FILE or --check-config FILE is required\n";
    return jointd::kExitConfigError;
  }

  jointd::setup_logging();
  jointd::block_stop_signals();  // before any thread starts: only the main thread takes them
  try {
    if (!check_path.empty()) {
      jointd::load_daemon_config(check_path);
      std::cout << check_path << ": valid\n";
      return jointd::kExitOk;
    }
    return jointd::run_daemon(jointd::load_daemon_config(config_path), options);
  } catch (const jointd::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return jointd::kExitConfigError;
  } catch (const std::exception& e) {
    spdlog::error("failed: {}", e.what());
    return jointd::kExitStartupFailure;
  }
}
