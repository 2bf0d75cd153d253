// jointd-simdrive: simulated CiA 402 drives (cyclic synchronous torque, a pendulum as each one's
// load, or one coupled arm behind all of them) answering on one or several CAN interfaces, for
// testing the master without hardware: one thread per interface (the nodes whose `interface` names
// it; the others on --interface). See sim_drive.hpp for the drive's behaviour and
// config/simdrive.yaml for the configuration. Runs until SIGTERM or SIGINT; with --write-eds FILE
// it writes the drives' EDS (hal/simdrive/eds_writer.hpp) and exits.
// Exit status: 0 after a signal, 1 unexpected error, 2 configuration error, 3 CAN error
// (the interface cannot be opened, or the socket fails while running); CLI11's own codes (> 100)
// for a bad command line.

#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/command_line.hpp"
#include "config/config_error.hpp"
#include "config/config_kind.hpp"
#include "config/simdrive_config.hpp"
#include "hal/can/can_error.hpp"
#include "hal/can/can_socket.hpp"
#include "hal/simdrive/arm_plant.hpp"
#include "hal/simdrive/drive_bus.hpp"
#include "hal/simdrive/eds_writer.hpp"

namespace {

std::atomic<bool> g_stop{false};

extern "C" void request_stop(int) { g_stop.store(true, std::memory_order_relaxed); }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
}

/// The drives of one interface, on their socket.
struct Bus {
  std::string interface;
  std::vector<jointd::simdrive::SimDrive> drives;
};

/// Each bus on a thread of its own (the first on this one) until g_stop; the first exception of
/// any stops the others and is rethrown here.
void run_buses(std::vector<Bus>& buses) {
  std::vector<jointd::can::CanSocket> sockets;
  for (Bus& bus : buses) {
    sockets.push_back(jointd::can::CanSocket::open(bus.interface, jointd::simdrive::drive_cob_ids(bus.drives)));
  }
  install_stop_handlers();
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto run = [&](std::size_t i) {
    try {
      jointd::simdrive::run_drives(sockets[i], buses[i].drives, g_stop);
    } catch (...) {
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      g_stop.store(true, std::memory_order_relaxed);
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t i = 1; i < buses.size(); ++i) threads.emplace_back(run, i);
  run(0);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

constexpr int kExitOk = 0;
constexpr int kExitUnexpected = 1;
constexpr int kExitConfigError = 2;
constexpr int kExitCanError = 3;

// --write-eds: one EDS for the config's drives, which must share a profile and, where the drive
// has it from the start, a rated torque (an EDS is per device type, its node-ID is $NODEID).
int write_eds_file(const jointd::simdrive::SimDriveConfig& config, const std::string& config_path,
                   const std::string& path) {
  const jointd::simdrive::DriveSettings& first = config.nodes.front();
  for (const jointd::simdrive::DriveSettings& n : config.nodes) {
    const char* differs =
        !(n.profile == first.profile) ? "profile"
        : !first.profile.rated_torque_written_by_master && n.rated_torque_mnm != first.rated_torque_mnm
            ? "rated_torque_mnm (0x6076's DefaultValue)"
            : nullptr;
    if (differs) {
      spdlog::error(
          "config error: {}: node {} has another {} than node {}; --write-eds writes one EDS for drives "
          "that share it (write one config per kind of drive)",
          config_path, n.node_id.value(), differs, first.node_id.value());
      return kExitConfigError;
    }
  }
  std::ofstream out(path);
  out << jointd::simdrive::write_eds(first.profile, {first.rated_torque_mnm, config.timing.heartbeat_ms});
  out.close();
  if (!out) {
    spdlog::error("cannot write the EDS to {}", path);
    return kExitUnexpected;
  }
  spdlog::info("EDS of {} written to {}", first.profile.device_name, path);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointd-simdrive: simulated CiA 402 torque drives with a pendulum load, on SocketCAN",
               "jointd-simdrive"};
  std::string config_path;
  std::string interface = "vcan0";
  std::vector<std::string> injections;
  std::string eds_path;
  app.add_option("--config", config_path, "configuration file (YAML), see config/simdrive.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--interface", interface, "CAN interface to answer on")->capture_default_str();
  app.add_option("--inject", injections,
                 "an extra fault, as a YAML mapping with the keys of a 'faults' entry, e.g. "
                 "'{kind: drive_fault, at_s: 2.5}'; repeatable");
  app.add_option("--write-eds", eds_path,
                 "write the EDS (CiA 306) of the configured drives' profile to this file and exit (no CAN)");
  jointd::add_version_flag(app, "jointd-simdrive");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return jointd::command_line_exit(app, e, "jointd-simdrive", std::cout, std::cerr);  // usage: exit 2
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("simdrive"));
  try {
    jointd::expect_config_kind(config_path, jointd::ConfigKind::simdrive);  // a jointd config says so
    jointd::simdrive::SimDriveConfig config = jointd::simdrive::load_simdrive_config(config_path);
    for (const std::string& fault : injections) jointd::simdrive::add_injected_fault(config, fault);
    if (!eds_path.empty()) return write_eds_file(config, config_path, eds_path);

    std::unique_ptr<jointd::simdrive::ArmPlant> arm;
    if (config.arm) {
      arm = std::make_unique<jointd::simdrive::ArmPlant>(std::move(config.arm->model), config.arm->initial_rad,
                                                         config.timing.period_s, config.timing.plant_substeps);
    }
    std::vector<Bus> buses;
    for (std::size_t i = 0; i < config.nodes.size(); ++i) {
      const std::string& name = config.interfaces[i].empty() ? interface : config.interfaces[i];
      auto bus = std::find_if(buses.begin(), buses.end(), [&](const Bus& b) { return b.interface == name; });
      if (bus == buses.end()) bus = buses.insert(buses.end(), Bus{name, {}});
      bus->drives.emplace_back(config.nodes[i], config.timing, config.faults[i], arm.get());
    }
    for (const Bus& bus : buses) {
      spdlog::info("{} drive(s) on {} ({} mode, period {} s{})", bus.drives.size(), bus.interface,
                   config.timing.clock == jointd::simdrive::PlantClock::lockstep ? "lockstep" : "realtime",
                   config.timing.period_s, arm ? ", one coupled arm of " + std::to_string(arm->dof()) + " joints" : "");
    }
    run_buses(buses);
    spdlog::info("stopped");
    return kExitOk;
  } catch (const jointd::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return kExitConfigError;
  } catch (const jointd::can::CanError& e) {
    spdlog::error("{}", e.what());
    return kExitCanError;
  } catch (const std::exception& e) {
    spdlog::error("failed: {}", e.what());
    return kExitUnexpected;
  }
}
