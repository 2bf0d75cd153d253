// jointd's config loader (jointd --check-config) on arbitrary bytes: it either returns a config
// that jointd can start with or throws ConfigError naming the file. Anything else escaping (a
// yaml-cpp exception, std::bad_alloc, ...), UB or a crash is a bug.
#include <cstdlib>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "fuzz_input_file.hpp"
#include "model/joint_array.hpp"
#include "sim/simulator.hpp"
#include "trajectory/trajectory_bounds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const jointd::fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  try {
    const jointd::DaemonConfig config = jointd::load_daemon_config(path);
    // What validation promises the start-up: 1..8 joints and a trajectory table it can precompute.
    if (config.joints.empty() || config.joints.size() > jointd::kMaxJoints) std::abort();
    if (config.total_ticks() * config.joints.size() > jointd::kMaxRunSamples) std::abort();
  } catch (const jointd::ConfigError& e) {
    jointd::fuzz::require_names_file(e.what(), path);
  }
  return 0;
}
