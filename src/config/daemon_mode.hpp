#pragma once
// The daemon's mode (the config's `mode:`), apart from the rest of DaemonConfig so that the
// supervisor (daemon/supervisor.hpp) knows it without the whole config.

namespace jointd {

/// oneshot: run the joints' trajectories once and exit. service: enable, hold the measured
/// position and take commands on the control socket (docs/operating.md).
enum class DaemonMode { oneshot, service };

}  // namespace jointd
