// jointsim's config loader on arbitrary bytes (a scenario list, or a jointd config it accepts
// too): runs it can simulate, or ConfigError naming the file. Anything else is a bug.
#include <cstdlib>

#include "config/config_error.hpp"
#include "config/simulation_config.hpp"
#include "fuzz_input_file.hpp"
#include "model/joint_array.hpp"
#include "sim/simulator.hpp"
#include "trajectory/trajectory_bounds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const jointd::fuzz::InputFile file;
  const std::string& path = file.write(data, size);
  try {
    for (const jointd::SimRun& run : jointd::load_simulation_config(path)) {
      if (run.joints.empty() || run.joints.size() > jointd::kMaxJoints) std::abort();
      if (jointd::run_ticks(run) * run.joints.size() > jointd::kMaxRunSamples) std::abort();
    }
  } catch (const jointd::ConfigError& e) {
    jointd::fuzz::require_names_file(e.what(), path);
  }
  return 0;
}
