#include "hal/simdrive/drive_profile.hpp"

namespace jointd::simdrive {
namespace {

using namespace can::pdo_object;

StoredPdo pdo(bool valid, std::uint8_t type, std::initializer_list<can::MappedObject> objects,
              std::uint16_t inhibit_100us = 0, std::uint16_t event_timer_ms = 0) noexcept {
  StoredPdo p{
      .valid = valid, .transmission_type = type, .inhibit_100us = inhibit_100us, .event_timer_ms = event_timer_ms};
  for (const can::MappedObject& o : objects) p.objects[p.count++] = o;
  return p;
}

}  // namespace

// docs/design.md's default mapping, every SYNC; the other PDOs of the predefined connection set
// exist, not valid, with an empty mapping.
StoredPdos DriveProfile::friendly_rpdos() noexcept {
  return {pdo(true, can::kTransmissionEverySync, {kControlword, kTargetTorque}), StoredPdo{}, StoredPdo{}, StoredPdo{}};
}

StoredPdos DriveProfile::friendly_tpdos() noexcept {
  return {pdo(true, can::kTransmissionEverySync, {kStatusword, kPositionActual, kTorqueActual}),
          pdo(true, can::kTransmissionEverySync, {kVelocityActual, kModesOfOperationDisplay}), StoredPdo{},
          StoredPdo{}};
}

DriveProfile DriveProfile::as_shipped() {
  DriveProfile p;
  // A common factory mapping: controlword alone in; statusword + position and velocity + torque
  // out, on change (type 255) with a 100 ms event timer, TPDO2 at most every 1 ms.
  p.rpdos = {pdo(true, can::kTransmissionEventProfile, {kControlword}), StoredPdo{}, StoredPdo{}, StoredPdo{}};
  p.tpdos = {pdo(true, can::kTransmissionEventProfile, {kStatusword, kPositionActual}, 0, 100),
             pdo(true, can::kTransmissionEventProfile, {kVelocityActual, kTorqueActual}, 10, 100), StoredPdo{},
             StoredPdo{}};
  p.vendor_id = 0x0000ABCD;  // made up: no real vendor is imitated
  p.product_code = 0x00020001;
  p.sdo_size_indicated = false;
  p.velocity_unit = 0xFDB44700;  // 0.001 rpm
  p.max_torque_permille = 3000;
  p.rated_torque_written_by_master = true;
  p.mode_switch_delay_s = 0.5;
  p.pending_mode_display = PendingModeDisplay::minus_one;
  p.follow_bit = FollowBit::needs_timing;
  p.sync_watchdog = false;
  p.quick_stop_option = 2;
  p.abort_connection_option = 1;
  p.slow_down_deceleration_rad_s2 = 50.0;
  p.quick_stop_deceleration_rad_s2 = 200.0;
  p.boot_warnings = {0x8110};  // CAN overrun
  return p;
}

}  // namespace jointd::simdrive
