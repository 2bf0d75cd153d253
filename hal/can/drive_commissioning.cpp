#include "hal/can/drive_commissioning.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <thread>
#include <vector>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/hex_text.hpp"
#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

namespace {

std::string node_name(NodeId n) { return "node " + std::to_string(n.value()); }

std::string seconds_text(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", std::chrono::duration<double>(d).count());
  return buf;
}

std::string address(ObjectAddress a) { return hex(a.index, 4) + ":" + hex(a.sub_index, 2).substr(2); }
/// For the report: "0x1015" for a sub-index 0, "0x1800:05" otherwise.
std::string object_name(ObjectAddress a) { return a.sub_index == 0 ? hex(a.index, 4) : address(a); }

bool is_missing(const SdoAbortError& e) {
  return e.code() == SdoAbortCode::object_does_not_exist || e.code() == SdoAbortCode::sub_index_does_not_exist;
}

/// What commissioning skipped or could not set, for the report's tail (", no 0x60A9"); each once.
class Notes {
 public:
  void add(const std::string& note) {
    if (std::find(notes_.begin(), notes_.end(), note) == notes_.end()) notes_.push_back(note);
  }
  std::string text() const {
    std::string t;
    for (const std::string& n : notes_) t += ", " + n;
    return t;
  }

 private:
  std::vector<std::string> notes_;
};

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

/// An optional object's value, or nullopt, noted, when the drive has none or the read fails in
/// any way (an abort, no answer, a wrong size): an optional object never stops start-up.
template <std::integral T>
std::optional<T> read_optional(SdoClient& sdo, NodeId n, ObjectAddress a, Notes& notes) {
  try {
    return sdo.read_as<T>(n, a);
  } catch (const SdoAbortError& e) {
    notes.add(is_missing(e)
                  ? "no " + object_name(a)
                  : object_name(a) + " not read (abort " + hex(static_cast<std::uint32_t>(e.code()), 8) + ")");
  } catch (const CanError&) {
    notes.add(object_name(a) + " not read (no valid answer)");
  }
  return std::nullopt;
}

/// When set_optional writes: when the drive has another value, or always (the timing objects:
/// a drive may take up the cycle only when they are written).
enum class Write : std::uint8_t { if_different, always };

/// An optional object set to `value`, read before write. A drive without the object, or with it
/// read-only at another value, keeps its own, noted; any other abort (a value out of its range)
/// throws. Returns what the drive has afterwards, when known.
template <std::integral T>
std::optional<T> set_optional(SdoClient& sdo, NodeId n, ObjectAddress a, T value, Notes& notes,
                              Write when = Write::if_different) {
  std::optional<T> current;
  try {
    current = sdo.read_as<T>(n, a);
  } catch (const SdoAbortError& e) {
    if (is_missing(e)) {
      notes.add("no " + object_name(a));
      return std::nullopt;
    }
  } catch (const CanError&) {
    // Unreadable (write-only, no answer, a wrong size): the write says what the drive takes.
  }
  if (current == value && when == Write::if_different) return current;
  try {
    write(sdo, n, a, value);
    return value;
  } catch (const SdoAbortError& e) {
    if (is_missing(e)) {
      notes.add("no " + object_name(a));
      return std::nullopt;
    }
    if (e.code() != SdoAbortCode::write_of_read_only) throw;
    if (current != value)
      notes.add(object_name(a) + " read-only (" + (current ? std::to_string(*current) + ", " : std::string()) + "not " +
                std::to_string(value) + ")");
    return current;
  }
}

// --- identity -------------------------------------------------------------------------------

/// 0x1008 is for the log: a longer name is cut, an unreadable one left out.
constexpr std::size_t kDeviceNameMaxBytes = 64;

void check_identity(SdoClient& sdo, const DriveSetup& setup, CommissionedDrive& out, Notes& notes) {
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
      throw CanError(node_name(n) + ": " + what + " (" + address(a) + ") is " + hex(actual, 8) +
                     ", the config expects " + hex(*expected, 8) +
                     ": another drive than configured at this node-ID (or fix drive." +
                     (a == cia301::kVendorId ? "expected_vendor_id" : "expected_product_code") + ")");
  };
  check(setup.expected_vendor_id, cia301::kVendorId, "vendor-ID");
  check(setup.expected_product_code, cia301::kProductCode, "product code");
  // 0x1008 is a visible string, mostly a segmented upload.
  try {
    const SdoClient::StringPrefix name = sdo.read_string_prefix(n, cia301::kDeviceName, kDeviceNameMaxBytes);
    out.device_name = name.text;
    if (name.truncated) notes.add("0x1008 cut at " + std::to_string(kDeviceNameMaxBytes) + " bytes");
  } catch (const SdoAbortError& e) {
    if (!is_missing(e)) notes.add("0x1008 not read (abort " + hex(static_cast<std::uint32_t>(e.code()), 8) + ")");
  } catch (const CanError&) {
    notes.add("0x1008 not read (no valid answer)");
  }
}

// --- PDOs -----------------------------------------------------------------------------------

struct PdoRecord {
  std::uint16_t communication;
  std::uint16_t mapping;
};

/// A communication parameter's timer (sub 3 inhibit time, sub 5 event timer) and its value.
struct PdoTimer {
  std::uint8_t sub_index;
  std::uint16_t value;
};
inline constexpr std::uint8_t kPdoInhibitTime = 3;  ///< u16, 100 µs
inline constexpr std::uint8_t kPdoEventTimer = 5;   ///< u16, ms

void write_pdo(SdoClient& sdo, NodeId n, PdoRecord r, const PdoLayout& layout, std::span<const PdoTimer> timers,
               Notes& notes) {
  const ObjectAddress cob{r.communication, cia301::kPdoCobId};
  // CiA 301: a valid PDO's mapping cannot change, nor its COB-ID, nor its inhibit time: first
  // make it invalid, keeping the COB-ID it has (some drives refuse a new COB-ID in the same write).
  const auto current = sdo.read_as<std::uint32_t>(n, cob);
  if ((current & kPdoInvalid) == 0) write(sdo, n, cob, current | kPdoInvalid);
  write(sdo, n, {r.mapping, cia301::kPdoMappingCount}, std::uint8_t{0});
  for (std::size_t i = 0; i < layout.count; ++i)
    write(sdo, n, {r.mapping, static_cast<std::uint8_t>(i + 1)}, layout.objects[i].entry());
  write(sdo, n, {r.mapping, cia301::kPdoMappingCount}, layout.count);
  write(sdo, n, {r.communication, cia301::kPdoTransmissionType}, layout.transmission_type);
  for (const PdoTimer& t : timers) (void)set_optional(sdo, n, {r.communication, t.sub_index}, t.value, notes);
  write(sdo, n, cob, static_cast<std::uint32_t>(layout.cob_id) | (current & cia301::kPdoNoRtr));
}

void invalidate_pdo(SdoClient& sdo, NodeId n, PdoRecord r) {
  const ObjectAddress cob{r.communication, cia301::kPdoCobId};
  const auto current = read_if_present<std::uint32_t>(sdo, n, cob);
  if (current && (*current & kPdoInvalid) == 0) write(sdo, n, cob, *current | kPdoInvalid);
}

void write_mapping(SdoClient& sdo, const DriveSetup& setup, Notes& notes) {
  const NodeId n = setup.node;
  // Event-driven TPDOs get their timers; an RPDO's event timer is the drive's deadline, for
  // the synchronous ones (sent every cycle) only: an event-driven RPDO comes on a change.
  const std::array<PdoTimer, 2> event_tpdo{
      {{kPdoInhibitTime, setup.tpdo_inhibit_time_100us}, {kPdoEventTimer, setup.tpdo_event_timer_ms}}};
  const std::array<PdoTimer, 1> sync_rpdo{{{kPdoEventTimer, setup.rpdo_deadline_ms}}};
  const std::array<PdoTimer, 1> event_rpdo{{{kPdoEventTimer, 0}}};
  for (std::uint16_t k = 0; k < kMaxPdos; ++k) {
    const PdoRecord rpdo{static_cast<std::uint16_t>(cia301::kRpdoCommunication + k),
                         static_cast<std::uint16_t>(cia301::kRpdoMapping + k)};
    const PdoRecord tpdo{static_cast<std::uint16_t>(cia301::kTpdoCommunication + k),
                         static_cast<std::uint16_t>(cia301::kTpdoMapping + k)};
    if (k < setup.mapping.rpdo_count) {
      const PdoLayout& l = setup.mapping.rpdos[k];
      write_pdo(sdo, n, rpdo, l, is_synchronous(l) ? std::span<const PdoTimer>(sync_rpdo) : event_rpdo, notes);
    } else {
      invalidate_pdo(sdo, n, rpdo);
    }
    if (k < setup.mapping.tpdo_count) {
      const PdoLayout& l = setup.mapping.tpdos[k];
      write_pdo(sdo, n, tpdo, l, is_synchronous(l) ? std::span<const PdoTimer>() : event_tpdo, notes);
    } else {
      invalidate_pdo(sdo, n, tpdo);
    }
  }
}

// --- timing, mode ---------------------------------------------------------------------------

/// 0x60C2's exponents in the order jointd tries them: milliseconds first (some drives take
/// only −3), then finer, then coarser.
constexpr std::array<std::int8_t, 10> kInterpolationExponents = {-3, -4, -5, -6, -7, -8, -9, -2, -1, 0};

std::string period_text(std::chrono::nanoseconds period) {
  char buf[32];
  if (period.count() % 1000 == 0)
    std::snprintf(buf, sizeof buf, "%lld µs", static_cast<long long>(period.count() / 1000));
  else
    std::snprintf(buf, sizeof buf, "%lld ns", static_cast<long long>(period.count()));
  return buf;
}

/// 0x60C2 read before write: the drive's exponent kept where it expresses the period, else the
/// first of kInterpolationExponents that does and the drive takes; refused naming the period
/// when none does. A drive without 0x60C2 is noted.
void write_interpolation_period(SdoClient& sdo, NodeId n, std::chrono::nanoseconds period, Notes& notes) {
  using cia402::kInterpolationPeriodExponent;
  using cia402::kInterpolationPeriodValue;
  std::optional<std::int8_t> exponent;
  try {
    exponent = sdo.read_as<std::int8_t>(n, kInterpolationPeriodExponent);
  } catch (const SdoAbortError& e) {
    if (is_missing(e)) {
      notes.add("no 0x60C2");
      return;
    }
  } catch (const CanError&) {
    // Unreadable: each exponent is tried.
  }
  std::string refused;  // the exponents the drive did not take, for the refusal
  bool expressible = false;
  for (const std::int8_t e : kInterpolationExponents) {
    const auto ip = interpolation_period(period, e);
    if (!ip) continue;
    expressible = true;
    if (exponent != e) {
      try {
        write(sdo, n, kInterpolationPeriodExponent, e);
      } catch (const SdoAbortError& abort) {
        if (is_missing(abort)) {
          notes.add("no 0x60C2");
          return;
        }
        refused += (refused.empty() ? "" : ", ") + std::to_string(ip->value) + " × 10^" + std::to_string(e) + " (" +
                   std::string(sdo_abort_message(abort.code())) + ", " +
                   hex(static_cast<std::uint32_t>(abort.code()), 8) + ")";
        continue;
      }
    }
    // Written even when it holds the value already (Write::always); read-only at another value
    // is no period the drive runs at: refused.
    if (const auto held = set_optional(sdo, n, kInterpolationPeriodValue, ip->value, notes, Write::always);
        held && *held != ip->value)
      throw CanError(node_name(n) + ": 0x60C2:01 (interpolation time period value) is read-only and not " +
                     std::to_string(ip->value) + " (" + std::to_string(ip->value) + " × 10^" + std::to_string(e) +
                     " s, the control period of " + period_text(period) + ")");
    return;
  }
  if (!expressible)
    throw CanError(node_name(n) + ": the control period of " + period_text(period) +
                   " is no u8 value × 10^k s for 0x60C2 (interpolation time period): choose a period such as "
                   "1 ms, 500 µs, 250 µs");
  throw CanError(node_name(n) + ": 0x60C2 (interpolation time period) cannot hold the control period of " +
                 period_text(period) + ": the drive" +
                 (exponent ? " keeps exponent " + std::to_string(*exponent) + " (0x60C2:02) and" : "") + " refused " +
                 refused + ": choose a period its exponent expresses" +
                 (exponent ? " (a whole number × 10^" + std::to_string(*exponent) + " s, at most 255)" : ""));
}

void write_timing(SdoClient& sdo, NodeId n, const CommissioningSettings& s, Notes& notes) {
  const auto period_us = std::chrono::duration_cast<std::chrono::microseconds>(s.period).count();
  // CiA 301: 0x1019 may change only while 0x1006 is 0 (CANopenNode refuses it otherwise).
  if (s.sync_counter_overflow) {
    if (read_optional<std::uint8_t>(sdo, n, cia301::kSyncCounterOverflow, notes) != *s.sync_counter_overflow) {
      (void)set_optional(sdo, n, cia301::kCommunicationCyclePeriod, std::uint32_t{0}, notes);
      (void)set_optional(sdo, n, cia301::kSyncCounterOverflow, *s.sync_counter_overflow, notes);
    }
  }
  (void)set_optional(sdo, n, cia301::kCommunicationCyclePeriod, static_cast<std::uint32_t>(period_us), notes,
                     Write::always);
  write_interpolation_period(sdo, n, s.period, notes);
}

void enter_cst(SdoClient& sdo, NodeId n, const CommissioningSettings& s, Notes& notes) {
  using cia402::kModeCyclicSynchronousTorque;
  if (const auto modes = read_optional<std::uint32_t>(sdo, n, cia402::kSupportedDriveModes, notes);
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
      throw CanError(node_name(n) + ": modes of operation display (0x6061) still reads " + std::to_string(mode) + " " +
                     seconds_text(s.mode_switch_timeout) +
                     " after setting 0x6060 = 10: the drive does not enter cyclic synchronous torque mode "
                     "(a slow drive: raise can.mode_switch_timeout_s)");
    std::this_thread::sleep_for(s.mode_poll_interval);
  }
}

// --- units ----------------------------------------------------------------------------------

void read_units(SdoClient& sdo, const DriveSetup& setup, CommissionedDrive& out, Notes& notes) {
  const NodeId n = setup.node;
  std::uint32_t code = setup.velocity_unit;
  if (setup.velocity_source == VelocitySource::read_60a9) {
    if (const auto read = read_optional<std::uint32_t>(sdo, n, cia402::kSiUnitVelocity, notes)) code = *read;
  }
  const auto factor = velocity_unit_rad_s(code, setup.increments_per_revolution);
  if (!factor)
    throw CanError(node_name(n) + ": velocity unit " + hex(code, 8) +
                   (setup.velocity_source == VelocitySource::read_60a9 ? " (0x60A9, SI unit velocity)" : "") +
                   " is not one jointd converts (revolutions 0xB4 per second 0x03 or minute 0x47, × 10^-9..10^9): set "
                   "drive.velocity_unit to what 0x606C is in (increments_per_s, rpm or the code)");
  out.units.velocity_unit_rad_s = *factor;
  // Drives that compute 0x6076 from their motor data have it read-only: theirs is taken.
  if (setup.rated_torque_mnm > 0) (void)set_optional(sdo, n, cia402::kMotorRatedTorque, setup.rated_torque_mnm, notes);
  const auto rated_mnm = sdo.read_as<std::uint32_t>(n, cia402::kMotorRatedTorque);
  if (rated_mnm == 0)
    throw CanError(node_name(n) +
                   ": motor rated torque (0x6076) is 0 mN·m: torques in per mille of it are undefined; "
                   "set drive.rated_torque_mnm to the motor's rated torque from its data sheet");
  out.units.rated_torque_nm = rated_mnm / 1000.0;
  if (setup.zero_at_start) out.units.position_offset_inc = sdo.read_as<std::int32_t>(n, cia402::kPositionActual);
}

void write_limits(SdoClient& sdo, const DriveSetup& setup, const DriveUnits& units, Notes& notes) {
  const NodeId n = setup.node;
  if (setup.write_max_torque) {
    // The joint's limit at the motor, in ‰ of the rated torque; the master saturates every
    // command to it, the drive's own limit is the backstop.
    const double permille = std::round(setup.torque_limit_nm / (units.gear_ratio * units.rated_torque_nm) * 1000.0);
    if (permille < 1.0 || permille > 65535.0)
      throw CanError(node_name(n) + ": limits.max_torque_nm " + std::to_string(setup.torque_limit_nm) + " N·m is " +
                     std::to_string(permille) + " ‰ of the rated torque at the motor: 0x6072 (u16) cannot hold it");
    (void)set_optional(sdo, n, cia402::kMaxTorque, static_cast<std::uint16_t>(permille), notes);
  }
  if (setup.quick_stop_option_code)
    (void)set_optional(sdo, n, cia402::kQuickStopOptionCode, *setup.quick_stop_option_code, notes);
}

void write_heartbeat(SdoClient& sdo, const DriveSetup& setup, const CommissioningSettings& s, CommissionedDrive& out,
                     Notes& notes) {
  const NodeId n = setup.node;
  out.heartbeat_producer_ms =
      set_optional(sdo, n, cia301::kProducerHeartbeatTime, s.heartbeat_producer_ms, notes).value_or(0);
  if (s.consumer_time_ms == 0) return;
  (void)set_optional(sdo, n, cia301::kConsumerHeartbeat1,
                     static_cast<std::uint32_t>(s.master_node.value()) << 16 | s.consumer_time_ms, notes);
  (void)set_optional(sdo, n, cia402::kAbortConnectionOptionCode, static_cast<std::int16_t>(setup.abort_connection),
                     notes);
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

std::optional<InterpolationPeriod> interpolation_period(std::chrono::nanoseconds period,
                                                        std::int8_t exponent) noexcept {
  if (period.count() <= 0 || exponent > 0 || exponent < -9) return std::nullopt;
  std::int64_t unit_ns = 1'000'000'000;  // 10^0 s
  for (int e = 0; e > exponent; --e) unit_ns /= 10;
  if (period.count() % unit_ns != 0 || period.count() / unit_ns > 255) return std::nullopt;
  return InterpolationPeriod{static_cast<std::uint8_t>(period.count() / unit_ns), exponent};
}

std::optional<InterpolationPeriod> interpolation_period(std::chrono::nanoseconds period) noexcept {
  for (const std::int8_t e : kInterpolationExponents)
    if (const auto ip = interpolation_period(period, e)) return ip;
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
  Notes notes;
  check_identity(sdo, setup, out, notes);
  write_mapping(sdo, setup, notes);
  write_timing(sdo, setup.node, settings, notes);
  enter_cst(sdo, setup.node, settings, notes);
  read_units(sdo, setup, out, notes);
  write_limits(sdo, setup, out.units, notes);
  (void)set_optional(sdo, setup.node, cia301::kEmcyInhibitTime, setup.emcy_inhibit_time_100us, notes);
  write_heartbeat(sdo, setup, settings, out, notes);
  // Last, still in pre-operational: what the drive's state is before the first TPDO says it.
  out.statusword = sdo.read_as<std::uint16_t>(setup.node, cia402::kStatusword);
  char text[256];
  std::snprintf(text, sizeof text,
                "%s%s%s (device type 0x%08X): %u RPDO(s), %u TPDO(s), rated torque %.4g N·m, gear %.6g, "
                "direction %+d, offset %d inc, 0x606C unit %.6g rad/s",
                node_name(setup.node).c_str(), out.device_name.empty() ? "" : " ", out.device_name.c_str(),
                static_cast<unsigned>(out.device_type), setup.mapping.rpdo_count, setup.mapping.tpdo_count,
                out.units.rated_torque_nm, out.units.gear_ratio, out.units.direction, out.units.position_offset_inc,
                out.units.motor_rad_s_per_unit());
  out.report = text + notes.text();
  return out;
}

}  // namespace jointd::can
