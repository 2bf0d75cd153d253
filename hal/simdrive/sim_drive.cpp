#include "hal/simdrive/sim_drive.hpp"

#include <algorithm>
#include <utility>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/little_endian.hpp"
#include "hal/can/sync.hpp"
#include "hal/simdrive/drive_units.hpp"
#include "hal/simdrive/emergency_codes.hpp"
#include "hal/simdrive/object_dictionary.hpp"

namespace jointd::simdrive {
namespace {

using can::Frame;
using can::NmtCommand;
using can::NmtState;
using can::ObjectAddress;
using can::SdoAbortCode;
using can::SdoData;
namespace cia402 = can::cia402;

constexpr std::uint8_t kSdoClientAbort = 0x80;
constexpr std::uint8_t kTpdo1WrongDlc = can::kTpdo1Dlc - 1;

std::chrono::steady_clock::duration to_duration(double seconds) {
  return std::chrono::ceil<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

/// The node whose COB-IDs a "foreign node" TPDO1 uses: the next one, 127 wrapping to 1.
can::NodeId other_node(can::NodeId n) noexcept {
  return *can::NodeId::from(n.value() % can::NodeId::kMax + 1);
}

}  // namespace

SimDrive::SimDrive(const DriveSettings& settings, const DriveTiming& timing, FaultPlan faults)
    : settings_(settings),
      timing_(timing),
      sync_timeout_(to_duration(timing.sync_timeout_s)),
      injector_(std::move(faults), timing.clock, timing.period_s),
      plant_(settings.plant, JointState{settings.initial_position_rad, 0.0}, timing.clock,
             timing.period_s, timing.plant_substeps) {}

std::span<const Frame> SimDrive::power_on(Time now) noexcept {
  out_.clear();
  initialise(now, true);
  return output();
}

std::span<const Frame> SimDrive::on_frame(const Frame& frame, Time now) noexcept {
  out_.clear();
  if (nmt_ == NmtState::boot_up || silent_) return output();
  const can::NodeId n = settings_.node_id;

  if (frame.cob_id == can::kNmtCobId) {
    const auto request = can::decode_nmt(frame);
    if (!request) {
      ++counters_.nmt_malformed;
    } else if (request->addresses(n)) {
      handle_nmt(request->command, now);
    }
  } else if (frame.cob_id == can::kSyncCobId) {
    if (can::decode_sync(frame) != can::DecodeStatus::ok) {
      ++counters_.sync_malformed;
    } else if (nmt_ != NmtState::stopped) {
      handle_sync(now);
    }
  } else if (frame.cob_id == can::rpdo1_cob_id(n)) {
    if (nmt_ == NmtState::operational) handle_rpdo1(frame);
  } else if (frame.cob_id == can::sdo_request_cob_id(n)) {
    if (nmt_ != NmtState::stopped) handle_sdo(frame, now);
  } else {
    ++counters_.foreign;
  }
  return output();
}

std::span<const Frame> SimDrive::on_time(Time now) noexcept {
  out_.clear();
  if (nmt_ == NmtState::boot_up) return output();

  apply_injections(injector_.at_time(now), now);
  if (psm_.operation_enabled() && now - watchdog_since_ >= sync_timeout_) {
    sync_lost_ = true;
    const PowerState before = psm_.state();
    psm_.quick_stop();
    settle(before, now);
    send_emcy(emcy_code::kSyncLost);
  }
  if (psm_.in_transition() && now - transition_since_ >= sync_timeout_) {
    const PowerState before = psm_.state();
    psm_.complete_transition();
    settle(before, now);
  }
  if (next_heartbeat_ && now >= *next_heartbeat_) {
    out_.push(can::encode_heartbeat(settings_.node_id, nmt_));
    *next_heartbeat_ += std::chrono::milliseconds(heartbeat_ms_);
    // After a late call, one heartbeat and a fresh period, not a burst to catch up.
    if (*next_heartbeat_ <= now) restart_heartbeat(now);
  }
  return output();
}

SimDrive::Time SimDrive::next_deadline() const noexcept {
  Time next = Time::max();
  if (nmt_ == NmtState::boot_up) return next;
  if (next_heartbeat_ && !silent_) next = std::min(next, *next_heartbeat_);
  if (psm_.operation_enabled()) next = std::min(next, watchdog_since_ + sync_timeout_);
  if (psm_.in_transition()) next = std::min(next, transition_since_ + sync_timeout_);
  if (const auto injection = injector_.next_deadline()) next = std::min(next, *injection);
  return next;
}

std::uint8_t SimDrive::error_register() const noexcept {
  std::uint8_t bits = drive_fault_ ? error_register::bits_for(*drive_fault_) : 0;
  if (sync_lost_) bits |= error_register::bits_for(emcy_code::kSyncLost);
  return bits;
}

// --- NMT ----------------------------------------------------------------------------------

void SimDrive::initialise(Time now, bool reset_application) noexcept {
  heartbeat_ms_ = timing_.heartbeat_ms;
  pending_rpdo1_.reset();
  if (reset_application) {
    psm_.reset();
    controlword_ = 0;
    mode_of_operation_ = 0;
    target_torque_permille_ = 0;
    sync_lost_ = false;
    if (!injector_.refuses_fault_reset()) drive_fault_.reset();
    set_applied_torque(0, now);
  }
  // CiA 301: the boot-up message is the first thing a node sends after initialisation.
  if (!injector_.drop_boot_up()) {
    out_.push(can::encode_heartbeat(settings_.node_id, NmtState::boot_up));
  }
  nmt_ = NmtState::pre_operational;
  restart_heartbeat(now);
  if (reset_application) {
    const PowerState before = psm_.state();
    psm_.finish_initialisation(drive_fault_.has_value());
    settle(before, now);
    if (drive_fault_) send_emcy(*drive_fault_);  // a fault that outlived the reset
  }
}

void SimDrive::handle_nmt(NmtCommand command, Time now) noexcept {
  switch (command) {
    case NmtCommand::start:
      injector_.on_nmt_start(now);
      enter_nmt_state(NmtState::operational, now);
      break;
    case NmtCommand::stop: enter_nmt_state(NmtState::stopped, now); break;
    case NmtCommand::enter_pre_operational: enter_nmt_state(NmtState::pre_operational, now); break;
    case NmtCommand::reset_node:
      leave_operational(now);
      initialise(now, true);
      break;
    case NmtCommand::reset_communication:
      leave_operational(now);
      initialise(now, false);
      break;
  }
}

void SimDrive::enter_nmt_state(NmtState state, Time now) noexcept {
  if (state == nmt_) return;
  if (state != NmtState::operational) leave_operational(now);
  nmt_ = state;
  if (heartbeat_ms_ != 0) {
    out_.push(can::encode_heartbeat(settings_.node_id, nmt_));
    restart_heartbeat(now);
  }
}

void SimDrive::leave_operational(Time now) noexcept {
  if (nmt_ != NmtState::operational) return;
  pending_rpdo1_.reset();
  const PowerState before = psm_.state();
  psm_.quick_stop();
  settle(before, now);
}

void SimDrive::restart_heartbeat(Time now) noexcept {
  next_heartbeat_.reset();
  if (heartbeat_ms_ != 0) next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
}

// --- process data -------------------------------------------------------------------------

void SimDrive::handle_sync(Time now) noexcept {
  plant_.on_sync(now);

  const FaultInjector::SyncDue due = injector_.at_sync(now);
  apply_injections(due, now);
  if (silent_) return;

  if (nmt_ == NmtState::operational) send_tpdos(due);

  if (psm_.in_transition()) {
    const PowerState before = psm_.state();
    psm_.complete_transition();
    settle(before, now);
  }

  watchdog_since_ = now;
  if (sync_lost_) {
    sync_lost_ = false;
    send_emcy(emcy_code::kErrorReset);
  }

  if (pending_rpdo1_) {
    const can::Rpdo1 rpdo = *std::exchange(pending_rpdo1_, std::nullopt);
    target_torque_permille_ = rpdo.target_torque_permille;
    apply_controlword(rpdo.controlword, now);
  }
  set_applied_torque(psm_.operation_enabled() ? target_torque_permille_ : 0, now);
}

void SimDrive::send_tpdos(const FaultInjector::SyncDue& malformed) noexcept {
  const can::NodeId n = settings_.node_id;
  const JointState& x = plant_.state();
  const std::uint32_t per_rev = settings_.increments_per_revolution;

  Frame tpdo1 =
      can::encode_tpdo1(n, {.statusword = psm_.statusword(),
                            .position_actual_inc = position_increments(x.position_rad, per_rev),
                            .torque_actual_permille = applied_permille_});
  if (malformed.foreign_node_tpdo1) tpdo1.cob_id = can::tpdo1_cob_id(other_node(n));
  if (malformed.tpdo1_wrong_dlc) {
    tpdo1.dlc = kTpdo1WrongDlc;
    tpdo1.data[kTpdo1WrongDlc] = 0;  // bytes past the DLC are zero in every frame
  }
  out_.push(tpdo1);
  out_.push(can::encode_tpdo2(
      n, {.velocity_actual_inc_s = velocity_increments_s(x.velocity_rad_s, per_rev),
          .modes_of_operation_display = mode_of_operation_}));
  if (malformed.unsolicited_sdo_response) {
    out_.push(
        can::encode_sdo_read_response(n, cia402::kStatusword, SdoData::of(psm_.statusword())));
  }
}

void SimDrive::handle_rpdo1(const Frame& frame) noexcept {
  const auto rpdo = can::decode_rpdo1(settings_.node_id, frame);
  if (!rpdo) {
    ++counters_.rpdo_wrong_dlc;  // the COB-ID matched, so the length is what is wrong
    return;
  }
  pending_rpdo1_ = *rpdo;
}

// --- SDO ----------------------------------------------------------------------------------

void SimDrive::handle_sdo(const Frame& frame, Time now) noexcept {
  const can::NodeId n = settings_.node_id;
  const auto request = can::decode_sdo_request(n, frame);
  if (request.status() == can::DecodeStatus::wrong_dlc) {
    ++counters_.sdo_wrong_dlc;
    return;
  }
  // Past the DLC check the frame has 8 bytes, so the object address is there to echo.
  const ObjectAddress object{.index = can::load_le<std::uint16_t>(frame.data, 1),
                             .sub_index = frame.data[3]};
  if (!request) {
    if (frame.data[0] != kSdoClientAbort) {  // a client's abort ends a transfer; it has no answer
      out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::command_specifier_unknown));
    }
    return;
  }
  if (const auto injected = injector_.sdo_abort_for(object)) {
    out_.push(can::encode_sdo_abort(n, object, *injected));
    return;
  }
  if (request->kind == can::SdoRequestKind::read) {
    if (const auto abort = check_read(object)) {
      out_.push(can::encode_sdo_abort(n, object, *abort));
    } else {
      out_.push(can::encode_sdo_read_response(n, object, read_object(object)));
    }
    return;
  }
  auto abort = check_write(object, request->data);
  if (!abort) abort = write_object(object, request->data, now);
  out_.push(abort ? can::encode_sdo_abort(n, object, *abort)
                  : can::encode_sdo_write_response(n, object));
}

SdoData SimDrive::read_object(ObjectAddress object) const noexcept {
  const JointState& x = plant_.state();
  switch (object.index) {
    case object::kDeviceType: return SdoData::of(kDeviceTypeServoDrive);
    case object::kErrorRegister: return SdoData::of(error_register());
    case object::kHeartbeatTime: return SdoData::of(heartbeat_ms_);
    case object::kIdentity:
      switch (object.sub_index) {
        case 0: return SdoData::of(identity::kEntries);
        case 1: return SdoData::of(identity::kVendorId);
        case 2: return SdoData::of(identity::kProductCode);
        case 3: return SdoData::of(identity::kRevision);
        default: return SdoData::of(std::uint32_t{settings_.node_id.value()});  // serial number
      }
    case object::kQuickStopOptionCode: return SdoData::of(kQuickStopOptionRampToSwitchOnDisabled);
    case object::kFaultReactionOptionCode: return SdoData::of(kFaultReactionOptionCoast);
    case object::kSupportedDriveModes: return SdoData::of(kSupportedDriveModesCst);
    default: break;
  }
  if (object == cia402::kControlword) return SdoData::of(controlword_);
  if (object == cia402::kStatusword) return SdoData::of(psm_.statusword());
  if (object == cia402::kModesOfOperation || object == cia402::kModesOfOperationDisplay) {
    return SdoData::of(mode_of_operation_);  // only CST is accepted, so the display follows at once
  }
  if (object == cia402::kPositionActual) {
    return SdoData::of(position_increments(x.position_rad, settings_.increments_per_revolution));
  }
  if (object == cia402::kVelocityActual) {
    return SdoData::of(
        velocity_increments_s(x.velocity_rad_s, settings_.increments_per_revolution));
  }
  if (object == cia402::kTargetTorque) return SdoData::of(target_torque_permille_);
  if (object == cia402::kMotorRatedTorque) return SdoData::of(settings_.rated_torque_mnm);
  return SdoData::of(applied_permille_);  // kTorqueActual: check_read admitted nothing else
}

std::optional<SdoAbortCode> SimDrive::write_object(ObjectAddress object, SdoData data,
                                                   Time now) noexcept {
  // check_write has matched the size, so as<T>() of the object's type has a value.
  switch (object.index) {
    case object::kHeartbeatTime:
      heartbeat_ms_ = *data.as<std::uint16_t>();
      restart_heartbeat(now);
      return std::nullopt;
    case object::kQuickStopOptionCode:
      if (*data.as<std::int16_t>() != kQuickStopOptionRampToSwitchOnDisabled) {
        return SdoAbortCode::invalid_value;
      }
      return std::nullopt;
    case object::kFaultReactionOptionCode:
      if (*data.as<std::int16_t>() != kFaultReactionOptionCoast) return SdoAbortCode::invalid_value;
      return std::nullopt;
    default: break;
  }
  if (object == cia402::kControlword) {
    apply_controlword(*data.as<std::uint16_t>(), now);
    return std::nullopt;
  }
  if (object == cia402::kModesOfOperation) {
    if (*data.as<std::int8_t>() != cia402::kModeCyclicSynchronousTorque) {
      return SdoAbortCode::invalid_value;
    }
    mode_of_operation_ = cia402::kModeCyclicSynchronousTorque;
    return std::nullopt;
  }
  target_torque_permille_ = *data.as<std::int16_t>();  // kTargetTorque: the last writable object
  return std::nullopt;
}

// --- power state machine, faults, errors ---------------------------------------------------

void SimDrive::apply_controlword(std::uint16_t controlword, Time now) noexcept {
  controlword_ = controlword;
  const PowerState before = psm_.state();
  psm_.on_controlword(controlword, mode_of_operation_ == cia402::kModeCyclicSynchronousTorque,
                      !injector_.refuses_fault_reset());
  settle(before, now);
}

void SimDrive::raise_drive_fault(std::uint16_t error_code, Time now) noexcept {
  drive_fault_ = error_code;
  const PowerState before = psm_.state();
  psm_.raise_fault();
  settle(before, now);
  send_emcy(error_code);
}

void SimDrive::apply_injections(const FaultInjector::Due& due, Time now) noexcept {
  if (due.drive_fault) raise_drive_fault(*due.drive_fault, now);
  if (due.go_silent) silent_ = true;
}

void SimDrive::settle(PowerState before, Time now) noexcept {
  const PowerState after = psm_.state();
  if (after == before) return;
  if (psm_.in_transition()) transition_since_ = now;
  if (after == PowerState::operation_enabled) watchdog_since_ = now;
  if (!psm_.operation_enabled()) set_applied_torque(0, now);
  if (before == PowerState::fault && after == PowerState::switch_on_disabled) {
    drive_fault_.reset();
    send_emcy(emcy_code::kErrorReset);
  }
}

void SimDrive::set_applied_torque(std::int16_t permille, Time now) noexcept {
  applied_permille_ = permille;
  plant_.set_torque(torque_nm(permille, settings_.rated_torque_mnm), now);
}

void SimDrive::send_emcy(std::uint16_t error_code) noexcept {
  if (nmt_ == NmtState::stopped) return;  // CiA 301: a stopped node sends only NMT error control
  out_.push(can::encode_emcy(settings_.node_id,
                             {.error_code = error_code, .error_register = error_register()}));
}

std::span<const Frame> SimDrive::output() noexcept {
  if (silent_) out_.clear();  // a dead drive sends nothing, whatever happened inside
  return out_.frames();
}

}  // namespace jointd::simdrive
