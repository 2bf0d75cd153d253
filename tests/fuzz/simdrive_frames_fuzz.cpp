// The simulated drive's frame handler (SimDrive::on_frame / on_time) on a fuzzed stream of frames
// with fuzzed time steps, lock-step or realtime, with or without injected faults. Besides "no
// crash, no UB": every frame it sends is a classic frame, it applies a torque only in operation
// enabled (the contract of sim_drive.hpp), and the plant stays finite.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "frame_script.hpp"
#include "hal/simdrive/sim_drive.hpp"

namespace {

using namespace jointd;

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "property violated: %s\n", what);
    std::abort();
  }
}

void check(const simdrive::SimDrive& d, std::span<const can::Frame> out, bool as_shipped) {
  for (const can::Frame& f : out) {
    require(f.cob_id <= can::kMaxCobId && f.dlc <= can::kMaxDataBytes, "classic frames out");
    for (std::size_t i = f.dlc; i < can::kMaxDataBytes; ++i) require(f.data[i] == 0, "bytes past dlc are zero");
  }
  // As shipped, a quick stop brakes the motor: torque in quick stop active too.
  require(d.applied_torque_permille() == 0 || d.power_state() == simdrive::PowerState::operation_enabled ||
              (as_shipped && d.power_state() == simdrive::PowerState::quick_stop_active),
          "torque only in operation enabled (or braking in a quick stop)");
  require(std::isfinite(d.plant_state().position_rad) && std::isfinite(d.plant_state().velocity_rad_s), "finite plant");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // Byte 0 chooses the clock, the injected faults and the profile.
  const std::uint8_t mode = data[0];
  simdrive::DriveTiming timing;
  timing.clock = (mode & 1) ? simdrive::PlantClock::realtime : simdrive::PlantClock::lockstep;
  timing.heartbeat_ms = (mode & 2) ? 10 : 0;
  simdrive::FaultPlan faults;
  if (mode & 4) faults.drive_faults.push_back({.at_s = 0.002, .error_code = 0x2310});
  if (mode & 8)
    faults.malformed.push_back(
        {.at_s = 0.0, .frame = static_cast<simdrive::MalformedFrame>((mode >> 4) % 3), .count = 3});
  if (mode & 64) faults.sdo_aborts.push_back({{0x6060, 0}, can::SdoAbortCode::invalid_value});
  if (mode & 128) faults.refuse_fault_reset = true;
  // Without malformed frames, bit 4 chooses the drive as shipped (drive_profile.hpp).
  const bool as_shipped = (mode & 8) == 0 && (mode & 16) != 0;
  simdrive::DriveSettings settings{.node_id = *can::NodeId::from(1)};
  if (as_shipped) settings.profile = simdrive::DriveProfile::as_shipped();
  simdrive::SimDrive drive(settings, timing, faults);

  simdrive::SimDrive::Time now{};
  check(drive, drive.power_on(now), as_shipped);
  fuzz::FrameScript script(data + 1, size - 1);
  while (const auto step = script.next()) {
    // aux: the time that passes before the frame, in 0.1 ms steps (up to 25.5 ms).
    // on_time() is due at next_deadline() at the latest: the time passes in steps that keep it.
    const simdrive::SimDrive::Time until = now + std::chrono::microseconds(100) * step->aux;
    while (drive.next_deadline() < until) {
      now = std::max(now, drive.next_deadline());
      check(drive, drive.on_time(now), as_shipped);
    }
    now = until;
    check(drive, drive.on_time(now), as_shipped);
    check(drive, drive.on_frame(step->frame, now), as_shipped);
  }
  return 0;
}
