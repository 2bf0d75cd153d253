#pragma once
// jointd --commission CONFIG (docs/drives.md, "The commissioning run"): the start-up up to and
// including the drives' configuration (hal/can/drive_commissioning.hpp, by SDO), then
// every drive's identity (0x1018) and PDO mapping read back by SDO (hal/can/drive_readback.hpp) —
// a drive that holds another mapping than written fails here, named object by object, before any
// SYNC —, then kCommissionObserve of SYNC in operational with every drive sent disable voltage
// and zero torque (Cia402Arm::observe_disabled: nothing is ever enabled), then the stop a run
// ends with; per drive it prints what commissioning found (device name, identity, units, the
// objects absent or read-only), the mapping the drive holds, its state and the position it reads
// now in joint units, and the SYNC → TPDO latency measured with the budget it gives. Not real-time.

#include <chrono>
#include <iosfwd>

#include "config/daemon_config.hpp"
#include "hal/can/cia402_arm.hpp"

namespace jointd {

inline constexpr std::chrono::seconds kCommissionObserve{2};

/// Runs the commissioning of `config` (backend can) and prints its report on `out`. Returns 0 when
/// every drive could be driven by the config, 1 with the reason on `out` otherwise; a config that
/// is not backend can is 2.
int run_commission(const DaemonConfig& config, std::ostream& out);
/// The same on `arm`, the config's joints' drives (tests: over a socketpair); backend can.
int run_commission(const DaemonConfig& config, can::Cia402Arm& arm, std::ostream& out);

}  // namespace jointd
