#include "hal/can/drive_commissioning.hpp"

#include <cmath>
#include <cstdio>
#include <thread>

#include "hal/can/cia402_objects.hpp"

namespace jointd::can {

namespace {

std::string hex(std::uint32_t value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, static_cast<unsigned>(value));
  return buf;
}

std::string node_name(NodeId n) { return "node " + std::to_string(n.value()); }

std::string seconds_text(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", std::chrono::duration<double>(d).count());
  return buf;
}

std::string address(ObjectAddress a) { return hex(a.index, 4) + ":" + hex(a.sub_index, 2).substr(2); }

bool is_missing(const SdoAbortError& e) {
  return e.code() == SdoAbortCode::object_does_not_exist || e.code() == SdoAbortCode::sub_index_does_not_exist;
}

template <std::integral T>
void write(SdoClient& sdo, NodeId n, ObjectAddress a, T value) {
  sdo.write(n, a, SdoData::of<T>(value));
}

/// The value, or nullopt when the drive has no such object (abort 0x06020000 / 0x06090011).
template <std::integral T>
std::optional<T> read_if_present(SdoClient& sdo, NodeId n, ObjectAddress a) {
  try {
    return sdo.read_as<T>(n, a);
  } catch (const SdoAbortError& e) {
    if (is_missing(e)) return std::nullopt;
    throw;
  }
}

/// true when written, false when the drive has no such object.
template <std::integral T>
bool write_if_present(SdoClient& sdo, NodeId n, ObjectAddress a, T value) {
  try {
    write(sdo, n, a, value);
    return true;
  } catch (const SdoAbortError& e) {
    if (is_missing(e)) return false;
    throw;
  }
}

// --- identity -------------------------------------------------------------------------------

void check_identity(SdoClient& sdo, const DriveSetup& setup, CommissionedDrive& out) {
  const NodeId n = setup.node;
  out.device_type = sdo.read_as<std::uint32_t>(n, cia301::kDeviceType);
  const auto profile = static_cast<std::uint16_t>(out.device_type & 0xFFFF);
  if (profile != cia301::kProfileDrive)
    throw CanError(node_name(n) + ": device type (0x1000) is " + hex(out.device_type, 8) + ": device profile " +
                   std::to_string(profile) + ", not 402 (a CiA 402 drive): is node-ID " + std::to_string(n.value()) +
                   " the drive of this joint?");
  auto check = [&](std::optional<std::uint32_t> expected, ObjectAddress a, const char* what) {
    if (!expected) return;
    const auto actual = sdo.read_as<std::uint32_t>(n, a);
    if (actual != *expected)
      throw CanError(node_name(n) + ": " + what + " (" + address(a) + ") is " + hex(actual, 8) + ", the config expects " +
                     hex(*expected, 8) + ": another drive than configured at this node-ID (or fix drive." +
                     (a == cia301::kVendorId ? "expected_vendor_id" : "expected_product_code") + ")");
  };
  check(setup.expected_vendor_id, cia301::kVendorId, "vendor-ID");
  check(setup.expected_product_code, cia301::kProductCode, "product code");
  // 0x1008 is a visible string, mostly a segmented upload. Optional: without it the log goes
  // without the name.
  try {
    out.device_name = sdo.read_string(n, cia301::kDeviceName, 64);
  } catch (const SdoAbortError&) {
  }
}

// --- PDOs -----------------------------------------------------------------------------------

struct PdoRecord {
  std::uint16_t communication;
  std::uint16_t mapping;
};

void write_pdo(SdoClient& sdo, NodeId n, PdoRecord r, const PdoLayout& layout) {
  const ObjectAddress cob{r.communication, cia301::kPdoCobId};
  // CiA 301: a valid PDO's mapping cannot change, nor its COB-ID: first make it invalid, keeping
  // the COB-ID it has (some drives refuse a new COB-ID in the same write).
  const auto current = sdo.read_as<std::uint32_t>(n, cob);
  if ((current & kPdoInvalid) == 0) write(sdo, n, cob, current | kPdoInvalid);
  write(sdo, n, {r.mapping, cia301::kPdoMappingCount}, std::uint8_t{0});
  for (std::size_t i = 0; i < layout.count; ++i)
    write(sdo, n, {r.mapping, static_cast<std::uint8_t>(i + 1)}, layout.objects[i].entry());
  write(sdo, n, {r.mapping, cia301::kPdoMappingCount}, layout.count);
  write(sdo, n, {r.communication, cia301::kPdoTransmissionType}, layout.transmission_type);
  write(sdo, n, cob, static_cast<std::uint32_t>(layout.cob_id) | (current & cia301::kPdoNoRtr));
}

void invalidate_pdo(SdoClient& sdo, NodeId n, PdoRecord r) {
  const ObjectAddress cob{r.communication, cia301::kPdoCobId};
  const auto current = read_if_present<std::uint32_t>(sdo, n, cob);
  if (current && (*current & kPdoInvalid) == 0) write(sdo, n, cob, *current | kPdoInvalid);
}

void write_mapping(SdoClient& sdo, const DriveSetup& setup) {
  const NodeId n = setup.node;
  for (std::uint16_t k = 0; k < kMaxPdos; ++k) {
    const PdoRecord rpdo{static_cast<std::uint16_t>(cia301::kRpdoCommunication + k),
                         static_cast<std::uint16_t>(cia301::kRpdoMapping + k)};
    const PdoRecord tpdo{static_cast<std::uint16_t>(cia301::kTpdoCommunication + k),
                         static_cast<std::uint16_t>(cia301::kTpdoMapping + k)};
    if (k < setup.mapping.rpdo_count) write_pdo(sdo, n, rpdo, setup.mapping.rpdos[k]);
    else invalidate_pdo(sdo, n, rpdo);
    if (k < setup.mapping.tpdo_count) write_pdo(sdo, n, tpdo, setup.mapping.tpdos[k]);
    else invalidate_pdo(sdo, n, tpdo);
  }
}

// --- timing, mode ---------------------------------------------------------------------------

void write_timing(SdoClient& sdo, NodeId n, const CommissioningSettings& s, std::string& notes) {
  const auto period_us = std::chrono::duration_cast<std::chrono::microseconds>(s.period).count();
  // CiA 301: 0x1019 may change only while 0x1006 is 0 (CANopenNode refuses it otherwise).
  if (s.sync_counter_overflow) {
    (void)write_if_present(sdo, n, cia301::kCommunicationCyclePeriod, std::uint32_t{0});
    write(sdo, n, cia301::kSyncCounterOverflow, *s.sync_counter_overflow);
  }
  if (!write_if_present(sdo, n, cia301::kCommunicationCyclePeriod, static_cast<std::uint32_t>(period_us)))
    notes += ", no 0x1006";
  const auto ip = interpolation_period(s.period);
  if (!ip)
    throw CanError(node_name(n) + ": the control period of " + std::to_string(s.period.count()) +
                   " ns is no u8 value × 10^k s for 0x60C2 (interpolation time period): choose a period such as "
                   "1 ms, 500 µs, 250 µs");
  if (write_if_present(sdo, n, cia402::kInterpolationPeriodValue, ip->value))
    write(sdo, n, cia402::kInterpolationPeriodExponent, ip->exponent);
  else
    notes += ", no 0x60C2";
}

void enter_cst(SdoClient& sdo, NodeId n, const CommissioningSettings& s) {
  using cia402::kModeCyclicSynchronousTorque;
  if (const auto modes = read_if_present<std::uint32_t>(sdo, n, cia402::kSupportedDriveModes);
      modes && (*modes & cia402::kSupportsCyclicSynchronousTorque) == 0)
    throw CanError(node_name(n) + ": supported drive modes (0x6502) is " + hex(*modes, 8) +
                   ": bit 9 (cyclic synchronous torque) is clear; jointd runs the drive in CST only");
  write(sdo, n, cia402::kModesOfOperation, kModeCyclicSynchronousTorque);
  // A drive may take seconds to show the new mode (seen: −1 for 3–6 s): poll, bounded.
  const auto deadline = std::chrono::steady_clock::now() + s.mode_switch_timeout;
  while (true) {
    const auto mode = sdo.read_as<std::int8_t>(n, cia402::kModesOfOperationDisplay);
    if (mode == kModeCyclicSynchronousTorque) return;
    if (std::chrono::steady_clock::now() >= deadline)
      throw CanError(node_name(n) + ": modes of operation display (0x6061) still reads " + std::to_string(mode) +
                     " " + seconds_text(s.mode_switch_timeout) + " after setting 0x6060 = 10: the drive does not enter cyclic synchronous torque mode "
                     "(a slow drive: raise can.mode_switch_timeout_s)");
    std::this_thread::sleep_for(s.mode_poll_interval);
  }
}

// --- units ----------------------------------------------------------------------------------

void read_units(SdoClient& sdo, const DriveSetup& setup, CommissionedDrive& out, std::string& notes) {
  const NodeId n = setup.node;
  std::uint32_t code = setup.velocity_unit;
  if (setup.velocity_source == VelocitySource::read_60a9) {
    if (const auto read = read_if_present<std::uint32_t>(sdo, n, cia402::kSiUnitVelocity)) code = *read;
    else notes += ", no 0x60A9";
  }
  const auto factor = velocity_unit_rad_s(code, setup.increments_per_revolution);
  if (!factor)
    throw CanError(node_name(n) + ": velocity unit " + hex(code, 8) +
                   (setup.velocity_source == VelocitySource::read_60a9 ? " (0x60A9, SI unit velocity)" : "") +
                   " is not one jointd converts (revolutions 0xB4 per second 0x03 or minute 0x47, × 10^-9..10^9): set "
                   "drive.velocity_unit to what 0x606C is in (increments_per_s, rpm or the code)");
  out.units.velocity_unit_rad_s = *factor;
  if (setup.rated_torque_mnm > 0) write(sdo, n, cia402::kMotorRatedTorque, setup.rated_torque_mnm);
  const auto rated_mnm = sdo.read_as<std::uint32_t>(n, cia402::kMotorRatedTorque);
  if (rated_mnm == 0)
    throw CanError(node_name(n) + ": motor rated torque (0x6076) is 0 mN·m: torques in per mille of it are undefined; "
                   "set drive.rated_torque_mnm to the motor's rated torque from its data sheet");
  out.units.rated_torque_nm = rated_mnm / 1000.0;
  if (setup.zero_at_start) out.units.position_offset_inc = sdo.read_as<std::int32_t>(n, cia402::kPositionActual);
}

void write_limits(SdoClient& sdo, const DriveSetup& setup, const DriveUnits& units) {
  const NodeId n = setup.node;
  if (setup.write_max_torque) {
    // The joint's limit at the motor, in ‰ of the rated torque; the master saturates every
    // command to it, the drive's own limit is the backstop.
    const double permille = std::round(setup.torque_limit_nm / (units.gear_ratio * units.rated_torque_nm) * 1000.0);
    if (permille < 1.0 || permille > 65535.0)
      throw CanError(node_name(n) + ": limits.max_torque_nm " + std::to_string(setup.torque_limit_nm) + " N·m is " +
                     std::to_string(permille) + " ‰ of the rated torque at the motor: 0x6072 (u16) cannot hold it");
    write(sdo, n, cia402::kMaxTorque, static_cast<std::uint16_t>(permille));
  }
  if (setup.quick_stop_option_code) write(sdo, n, cia402::kQuickStopOptionCode, *setup.quick_stop_option_code);
}

void write_heartbeat(SdoClient& sdo, const DriveSetup& setup, const CommissioningSettings& s) {
  const NodeId n = setup.node;
  if (s.heartbeat_producer_ms > 0) write(sdo, n, cia301::kProducerHeartbeatTime, s.heartbeat_producer_ms);
  if (s.consumer_time_ms == 0) return;
  write(sdo, n, cia301::kConsumerHeartbeat1,
        static_cast<std::uint32_t>(s.master_node.value()) << 16 | s.consumer_time_ms);
  write(sdo, n, cia402::kAbortConnectionOptionCode, static_cast<std::int16_t>(setup.abort_connection));
}

}  // namespace

DriveUnits configured_units(const DriveSetup& setup) noexcept {
  DriveUnits u;
  u.increments_per_revolution = setup.increments_per_revolution;
  u.gear_ratio = setup.gear_ratio;
  u.direction = setup.direction;
  u.position_offset_inc = setup.position_offset_inc;
  u.velocity_unit_rad_s = velocity_unit_rad_s(setup.velocity_unit, setup.increments_per_revolution).value_or(0.0);
  return u;
}

std::optional<InterpolationPeriod> interpolation_period(std::chrono::nanoseconds period) noexcept {
  if (period.count() <= 0) return std::nullopt;
  std::int64_t unit_ns = 1'000'000'000;  // 10^0 s
  for (int exponent = 0; exponent >= -9; --exponent, unit_ns /= 10) {
    if (period.count() % unit_ns == 0 && period.count() / unit_ns <= 255)
      return InterpolationPeriod{static_cast<std::uint8_t>(period.count() / unit_ns), static_cast<std::int8_t>(exponent)};
  }
  return std::nullopt;
}

SafeStart safe_start(SdoClient& sdo, NodeId node) {
  try {
    write(sdo, node, cia402::kControlword, std::uint16_t{0});  // disable voltage
    write(sdo, node, cia402::kTargetTorque, std::int16_t{0});
    return SafeStart::zeroed;
  } catch (const SdoAbortError&) {
    return SafeStart::refused;
  } catch (const CanError&) {
    // No answer. A failed socket fails the NMT command that follows with its own message.
    return SafeStart::silent;
  }
}

CommissionedDrive commission_drive(SdoClient& sdo, const DriveSetup& setup, const CommissioningSettings& settings) {
  CommissionedDrive out;
  out.units = configured_units(setup);
  std::string notes;
  check_identity(sdo, setup, out);
  write_mapping(sdo, setup);
  write_timing(sdo, setup.node, settings, notes);
  enter_cst(sdo, setup.node, settings);
  read_units(sdo, setup, out, notes);
  write_limits(sdo, setup, out.units);
  write_heartbeat(sdo, setup, settings);
  char text[256];
  std::snprintf(text, sizeof text, "%s%s%s (device type 0x%08X): %u RPDO(s), %u TPDO(s), rated torque %.4g N·m, gear %.6g, "
                "direction %+d, offset %d inc, 0x606C unit %.6g rad/s",
                node_name(setup.node).c_str(), out.device_name.empty() ? "" : " ", out.device_name.c_str(),
                static_cast<unsigned>(out.device_type), setup.mapping.rpdo_count, setup.mapping.tpdo_count,
                out.units.rated_torque_nm, out.units.gear_ratio, out.units.direction, out.units.position_offset_inc,
                out.units.motor_rad_s_per_unit());
  out.report = text + notes;
  return out;
}

}  // namespace jointd::can
