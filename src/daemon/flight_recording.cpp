#include "daemon/flight_recording.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "util/sha256.hpp"

namespace jointd {

namespace {

// Why records could not be written there, if they could not: the directory, or the nearest
// ancestor that exists, must be a writable directory. Checked rather than created, so that
// starting jointd leaves nothing behind; the first record creates it.
std::optional<std::string> unwritable(const std::filesystem::path& directory) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(directory, ec);
  while (!std::filesystem::exists(p, ec) && p.has_relative_path()) p = p.parent_path();
  if (!std::filesystem::is_directory(p, ec)) return p.string() + " is not a directory";
  if (::access(p.c_str(), W_OK | X_OK) != 0) return p.string() + ": " + std::strerror(errno);
  return std::nullopt;
}

}  // namespace

std::optional<FlightRecorder> make_flight_recorder(const DaemonConfig& config,
                                                   const std::vector<std::string>& joint_names) {
  const FlightRecorderSettings& s = config.flight_recorder;
  if (s.directory.empty()) {
    spdlog::info("flight recorder: off (flight_recorder.directory is empty)");
    return std::nullopt;
  }
  FlightRecorderSetup setup;
  setup.directory = s.directory;
  setup.period_s = config.control_period_s;
  setup.pre_fault_s = s.pre_fault_s;
  setup.post_fault_s = s.post_fault_s;
  std::error_code ec;  // absolute: the record is read later, from elsewhere
  const std::filesystem::path config_path = std::filesystem::absolute(config.path, ec);
  setup.config_path = ec ? config.path : config_path.string();
  // Re-read right after loading: the digest names the bytes that were parsed unless the file
  // was replaced in between.
  try {
    setup.config_sha256 = sha256_file_hex(config.path);
  } catch (const std::runtime_error& e) {
    spdlog::warn("flight recorder: {}", e.what());
    setup.config_sha256 = "unavailable";
  }
  setup.version = JOINTD_VERSION;
  setup.joint_names = joint_names;
  std::optional<FlightRecorder> recorder(std::in_place, std::move(setup));

  if (const std::optional<std::string> why = unwritable(s.directory))
    spdlog::warn("flight recorder: cannot write to {} ({}); each fault's record will fail", s.directory, *why);
  const double mib = static_cast<double>(recorder->capacity_samples() * sizeof(TelemetrySample)) / (1 << 20);
  spdlog::info("flight recorder: {}, {} s before a fault and {} s after ({} samples, {:.1f} MiB)", s.directory,
               s.pre_fault_s, s.post_fault_s, recorder->capacity_samples(), mib);
  return recorder;
}

void log_flight_record(const FlightRecord& record) {
  if (record.error.empty())
    spdlog::warn("{}", describe(record));
  else
    spdlog::error("{}", describe(record));
}

}  // namespace jointd
