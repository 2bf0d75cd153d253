#pragma once
// jointsim's configuration: a list of scenarios, each run once per listed controller.
// See config/paper.yaml for a commented example and docs/config.md for every key.

#include <string>
#include <vector>

#include "config/daemon_config.hpp"
#include "sim/simulator.hpp"

namespace jointd {

/// Loads and validates the whole file, then expands it into one SimRun per scenario × controller,
/// in file order. A jointd config (one that names a backend) is accepted too: its one
/// experiment becomes one run, so jointsim and jointd can run the same file. Throws ConfigError.
std::vector<SimRun> load_simulation_config(const std::string& path);

/// A jointd config's experiment on the offline simulator: jointsim and jointd on one file. For
/// backend can, whose plant is the real arm, the plant is taken to be the model.
SimRun to_sim_run(const DaemonConfig& config);

}  // namespace jointd
