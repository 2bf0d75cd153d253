#pragma once
// The simulated drives' log: one spdlog line (stderr) per change of a drive's NMT state, power
// state, error register or silence, and the first time each kind of ignored frame shows up;
// totals at the end. Never one line per frame. Not real-time safe (formats and allocates): the
// executable calls it between frames, where a few microseconds do not matter.

#include <span>
#include <vector>

#include "hal/can/can_socket.hpp"
#include "hal/simdrive/sim_drive.hpp"

namespace jointd::simdrive {

class DriveLog {
 public:
  explicit DriveLog(std::span<const SimDrive> drives);

  /// Logs what changed in each drive since the last call.
  void update();
  void summary(const can::SocketStats& socket) const;

 private:
  struct Seen {
    can::NmtState nmt;
    PowerState power;
    std::uint8_t error_register;
    bool silent;
    DriveCounters counters;
  };
  static Seen look(const SimDrive& drive);

  std::span<const SimDrive> drives_;
  std::vector<Seen> seen_;
};

}  // namespace jointd::simdrive
