#include "hal/simdrive/sim_drive.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

constexpr std::uint16_t kHeartbeatFunction = 0x700;
// Initiate download: ccs 1, n (bits 3..2) free, e = 1, s = 0.
constexpr std::uint8_t kInitiateDownloadMask = 0xE3;
constexpr std::uint8_t kExpeditedNoSize = 0x22;
constexpr std::uint8_t kBootUpState = 0x00;

std::uint8_t bytes_of(const can::MappedObject& o) noexcept { return static_cast<std::uint8_t>(o.bits / 8); }

std::chrono::steady_clock::duration to_duration(double seconds) {
  return std::chrono::ceil<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

/// The node whose COB-IDs a "foreign node" TPDO1 uses: the next one, 127 wrapping to 1.
can::NodeId other_node(can::NodeId n) noexcept { return *can::NodeId::from(n.value() % can::NodeId::kMax + 1); }

}  // namespace

SimDrive::SimDrive(const DriveSettings& settings, const DriveTiming& timing, FaultPlan faults, ArmPlant* arm)
    : settings_(settings),
      timing_(timing),
      sync_timeout_(to_duration(timing.sync_timeout_s)),
      injector_(std::move(faults), timing.clock, timing.period_s),
      plant_(arm != nullptr ? DrivePlant(*arm, settings.arm_joint)
                            : DrivePlant(settings.plant, JointState{settings.initial_position_rad, 0.0}, timing.clock,
                                         timing.period_s, timing.plant_substeps)),
      pdos_(settings.node_id, settings.profile.rpdos, settings.profile.tpdos),
      random_state_(settings.profile.random_seed ^ (std::uint64_t{settings.node_id.value()} * 0x9E3779B97F4A7C15ull)) {}

std::span<const Frame> SimDrive::power_on(Time now) noexcept {
  out_.clear();
  plant_.start(now);
  initialise(now, true);
  return output();
}

std::span<const Frame> SimDrive::on_frame(const Frame& frame, Time now) noexcept {
  out_.clear();
  if (nmt_ == NmtState::boot_up || silent_) return output();
  run_own_clock(now);
  const can::NodeId n = settings_.node_id;

  const auto rpdo_index = [&]() -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
      const PdoParameter& p = pdos_.rpdos()[k];
      if (p.valid() && p.cob_id() == frame.cob_id) return k;
    }
    return std::nullopt;
  };

  if (frame.cob_id == can::kNmtCobId) {
    const auto request = can::decode_nmt(frame);
    if (!request) {
      ++counters_.nmt_malformed;
    } else if (request->addresses(n)) {
      handle_nmt(request->command, now);
    }
  } else if (frame.cob_id == can::kSyncCobId) {
    // 0x1019 > 1: the SYNC carries a 1-byte counter; else it is empty.
    const std::uint8_t expected_dlc = sync_counter_overflow_ > 1 ? 1 : 0;
    if (frame.dlc != expected_dlc) {
      ++counters_.sync_malformed;
    } else if (nmt_ != NmtState::stopped) {
      handle_sync(now);
    }
  } else if (frame.cob_id == can::sdo_request_cob_id(n)) {
    if (nmt_ != NmtState::stopped) {
      const std::size_t before = out_.frames().size();
      handle_sdo(frame, now);
      if (settings_.profile.sdo_answer_delay_s > 0.0) {
        // The answer (and only it) goes out after the delay.
        const auto answers = out_.frames().subspan(before);
        std::array<Frame, FrameBuffer::kCapacity> held{};
        const std::size_t count = answers.size();
        std::copy(answers.begin(), answers.end(), held.begin());
        out_.truncate(before);
        for (std::size_t i = 0; i < count; ++i) {
          send_later(held[i], now + to_duration(settings_.profile.sdo_answer_delay_s));
        }
      }
    }
  } else if (const auto k = rpdo_index()) {
    if (nmt_ == NmtState::operational) handle_rpdo(*k, frame, now);
  } else if (frame.cob_id > kHeartbeatFunction && frame.cob_id <= kHeartbeatFunction + 127 &&
             frame.cob_id != can::heartbeat_cob_id(n)) {
    handle_heartbeat(static_cast<std::uint8_t>(frame.cob_id - kHeartbeatFunction), frame, now);
  } else {
    ++counters_.foreign;
  }
  send_event_tpdos(now);
  release_delayed(now);
  return output();
}

std::span<const Frame> SimDrive::on_time(Time now) noexcept {
  out_.clear();
  if (nmt_ == NmtState::boot_up) return output();

  run_own_clock(now);
  apply_injections(injector_.at_time(now), now);
  check_strict_sync_watchdog(now);
  if (settings_.profile.sync_watchdog && psm_.operation_enabled() && now - watchdog_since_ >= sync_timeout_) {
    sync_lost_ = true;
    const PowerState before = psm_.state();
    psm_.quick_stop();
    settle(before, now);
    send_emcy(emcy_code::kSyncLost);
  }
  if (psm_.transition_pending() && now - transition_since_ >= sync_timeout_) {
    const PowerState before = psm_.state();
    psm_.complete_transition();
    settle(before, now);
  }
  if (mode_active_at_ && now >= *mode_active_at_) {
    mode_active_at_.reset();
    mode_display_ = mode_of_operation_;
  }
  check_consumers(now);
  if (next_heartbeat_ && now >= *next_heartbeat_) {
    out_.push(can::encode_heartbeat(settings_.node_id, nmt_));
    *next_heartbeat_ += std::chrono::milliseconds(heartbeat_ms_);
    // After a late call, one heartbeat and a fresh period, not a burst to catch up.
    if (*next_heartbeat_ <= now) restart_heartbeat(now);
  }
  send_event_tpdos(now);
  release_delayed(now);
  return output();
}

SimDrive::Time SimDrive::next_deadline() const noexcept {
  Time next = Time::max();
  if (nmt_ == NmtState::boot_up) return next;
  if (next_heartbeat_ && !silent_) next = std::min(next, *next_heartbeat_);
  if (settings_.profile.sync_watchdog && psm_.operation_enabled()) {
    next = std::min(next, watchdog_since_ + sync_timeout_);
  }
  if (psm_.transition_pending()) next = std::min(next, transition_since_ + sync_timeout_);
  if (mode_active_at_) next = std::min(next, *mode_active_at_);
  if (const auto injection = injector_.next_deadline()) next = std::min(next, *injection);
  if (!tracking() && !plant_.at_rest()) next = std::min(next, plant_.next_step());
  if (silent_) return next;
  if (strict_sync_armed_ && cycle_period_us_ != 0) {
    next = std::min(next, last_sync_at_ + strict_sync_timeout());
  }
  if (delayed_count_ > 0) next = std::min(next, delayed_[0].at);
  for (std::size_t i = 0; i < kHeartbeatConsumers; ++i) {
    const auto time_ms = static_cast<std::uint16_t>(consumer_entries_[i]);
    if (consumers_[i].active && time_ms != 0) {
      next = std::min(next, consumers_[i].last_seen + std::chrono::milliseconds(time_ms));
    }
  }
  if (nmt_ == NmtState::operational) {
    for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
      const PdoParameter& p = pdos_.tpdos()[k];
      const TpdoState& t = tpdo_states_[k];
      if (!p.valid() || p.synchronous() || !t.last_sent) continue;
      if (p.event_timer_ms != 0) {
        next = std::min(next, t.last_sent_at + std::chrono::milliseconds(p.event_timer_ms));
      }
      // A change held back by the inhibit time goes out when it ends.
      if (p.inhibit_100us != 0 && pack_tpdo(p) != *t.last_sent) {
        next = std::min(next, t.last_sent_at + std::chrono::microseconds(100 * p.inhibit_100us));
      }
    }
  }
  return next;
}

std::uint8_t SimDrive::error_register() const noexcept {
  std::uint8_t bits = drive_fault_ ? error_register::bits_for(*drive_fault_) : 0;
  if (sync_lost_) bits |= error_register::bits_for(emcy_code::kSyncLost);
  if (heartbeat_lost_) bits |= error_register::bits_for(emcy_code::kHeartbeatLost);
  for (const std::uint16_t w : settings_.profile.boot_warnings) bits |= error_register::bits_for(w);
  if (warning_) bits |= error_register::bits_for(*warning_);
  return bits;
}

std::uint16_t SimDrive::statusword() const noexcept {
  std::uint16_t sw = psm_.statusword();
  if (!settings_.profile.boot_warnings.empty() || warning_) sw |= statusword::kWarning;
  if (psm_.operation_enabled() && torque_limited_) sw |= statusword::kInternalLimitActive;
  if (psm_.operation_enabled() && settings_.profile.follow_bit != FollowBit::never && follows_command()) {
    sw |= statusword::kFollowsCommand;
  }
  return sw;
}

// --- NMT ----------------------------------------------------------------------------------

void SimDrive::reset_communication_objects() noexcept {
  heartbeat_ms_ = timing_.heartbeat_ms;
  cycle_period_us_ = 0;
  cycle_period_written_ = false;
  sync_counter_overflow_ = 0;
  consumer_entries_ = settings_.profile.heartbeat_consumers;
  consumers_ = {};
  pdos_.restore();
  tpdo_states_ = {};
  pending_rpdos_ = {};
  upload_ = {};
  download_ = {};
  strict_sync_armed_ = false;
  delayed_count_ = 0;
}

void SimDrive::reset_application_objects() noexcept {
  const DriveProfile& p = settings_.profile;
  psm_.reset();
  controlword_ = 0;
  mode_of_operation_ = 0;
  mode_display_ = 0;
  mode_active_at_.reset();
  target_torque_permille_ = 0;
  max_torque_permille_ = p.max_torque_permille;
  rated_torque_mnm_ = p.rated_torque_written_by_master ? 0 : settings_.rated_torque_mnm;
  quick_stop_option_ = p.quick_stop_option;
  psm_.set_quick_stop_option(quick_stop_option_);
  abort_connection_option_ = p.abort_connection_option;
  velocity_unit_ = p.velocity_unit;
  interpolation_value_ = 1;
  interpolation_exponent_ = -3;
  interpolation_written_ = false;
  ramp_active_ = false;
  torque_limited_ = false;
  sync_lost_ = false;
  heartbeat_lost_ = false;
}

void SimDrive::initialise(Time now, bool reset_application) noexcept {
  reset_communication_objects();
  if (reset_application) {
    reset_application_objects();
    if (!injector_.refuses_fault_reset()) drive_fault_.reset();
    warning_.reset();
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
    for (const std::uint16_t w : settings_.profile.boot_warnings) send_emcy(w);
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
  if (heartbeat_ms_ != 0 && settings_.profile.heartbeat_on_state_change) {
    out_.push(can::encode_heartbeat(settings_.node_id, nmt_));
    restart_heartbeat(now);
  }
  if (state == NmtState::stopped) strict_sync_armed_ = false;  // a stopped node watches no SYNC
  if (state == NmtState::operational) {
    // Synchronous TPDOs go out at the first SYNC; event-driven ones at once (as CANopenNode),
    // or, without event_tpdos_on_start, at their first change as if the present data were sent.
    syncs_in_operational_ = 0;
    syncs_ignored_until_ = now + to_duration(settings_.profile.ignore_syncs_after_start_s);
    for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
      const PdoParameter& p = pdos_.tpdos()[k];
      tpdo_states_[k] = TpdoState{};
      tpdo_states_[k].syncs = p.transmission_type == 0 ? 0u : p.transmission_type - 1u;
      if (!settings_.profile.event_tpdos_on_start && p.valid() && !p.synchronous()) {
        tpdo_states_[k].last_sent = pack_tpdo(p);
        tpdo_states_[k].last_sent_at = now;
      }
    }
  }
}

void SimDrive::leave_operational(Time now) noexcept {
  if (nmt_ != NmtState::operational) return;
  pending_rpdos_ = {};
  const PowerState before = psm_.state();
  psm_.quick_stop();
  settle(before, now);
}

void SimDrive::restart_heartbeat(Time now) noexcept {
  next_heartbeat_.reset();
  if (heartbeat_ms_ != 0) next_heartbeat_ = now + std::chrono::milliseconds(heartbeat_ms_);
}

// --- heartbeat consumer (0x1016) ------------------------------------------------------------

void SimDrive::handle_heartbeat(std::uint8_t producer, const Frame& frame, Time now) noexcept {
  bool watched = false;
  for (std::size_t i = 0; i < kHeartbeatConsumers; ++i) {
    const std::uint32_t e = consumer_entries_[i];
    if (static_cast<std::uint16_t>(e) == 0 || ((e >> 16) & 0xFF) != producer) continue;
    watched = true;
    if (frame.dlc != 1) continue;
    // A boot-up is the producer starting over: watching starts again with its next heartbeat.
    consumers_[i].active = frame.data[0] != kBootUpState;
    consumers_[i].last_seen = now;
    if (heartbeat_lost_ && !drive_fault_) {
      heartbeat_lost_ = false;
      send_emcy(emcy_code::kErrorReset);
    }
  }
  if (!watched) ++counters_.foreign;
}

void SimDrive::check_consumers(Time now) noexcept {
  for (std::size_t i = 0; i < kHeartbeatConsumers; ++i) {
    const auto time_ms = static_cast<std::uint16_t>(consumer_entries_[i]);
    Consumer& c = consumers_[i];
    if (!c.active || time_ms == 0 || now - c.last_seen < std::chrono::milliseconds(time_ms)) {
      continue;
    }
    c.active = false;  // one timeout per loss; the next heartbeat re-arms it
    const PowerState before = psm_.state();
    switch (abort_connection_option_) {
      case 1: raise_drive_fault(emcy_code::kHeartbeatLost, now); continue;
      case 2: psm_.disable_voltage(); break;
      case 3: psm_.quick_stop(); break;
      default: break;
    }
    heartbeat_lost_ = true;
    settle(before, now);
    send_emcy(emcy_code::kHeartbeatLost);
  }
}

// --- process data -------------------------------------------------------------------------

void SimDrive::handle_sync(Time now) noexcept {
  if (nmt_ == NmtState::operational && now < syncs_ignored_until_) {
    ++counters_.syncs_ignored;
    return;
  }
  if (tracking()) {
    plant_.on_sync(now);
  } else if (timing_.clock == PlantClock::realtime) {
    plant_.advance_to_now(now);  // run_own_clock() has brought it to the last whole period
  }
  if (settings_.profile.strict_sync_watchdog) strict_sync_armed_ = true;
  last_sync_at_ = now;

  const FaultInjector::SyncDue due = injector_.at_sync(now);
  apply_injections(due, now);
  if (silent_ || due.reboot) return;

  if (nmt_ == NmtState::operational) send_sync_tpdos(due, now);

  if (psm_.state() == PowerState::fault_reaction_active ||
      (psm_.state() == PowerState::quick_stop_active && !ramp_active_ && !psm_.stays_in_quick_stop())) {
    const PowerState before = psm_.state();
    psm_.complete_transition();
    settle(before, now);
  }

  watchdog_since_ = now;
  if (sync_lost_) {
    sync_lost_ = false;
    send_emcy(emcy_code::kErrorReset);
  }

  for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
    if (pending_rpdos_[k]) apply_rpdo(k, *std::exchange(pending_rpdos_[k], std::nullopt), now);
  }
  // In quick stop active the own clock brakes (run_own_clock); otherwise the command applies.
  if (psm_.state() != PowerState::quick_stop_active) set_applied_torque(commanded_permille(), now);
}

bool SimDrive::tracking() const noexcept { return timing_.clock == PlantClock::lockstep && psm_.operation_enabled(); }

void SimDrive::run_own_clock(Time now) noexcept {
  while (!tracking() && plant_.next_step() <= now) {
    if (psm_.state() == PowerState::quick_stop_active) brake(plant_.next_step());
    plant_.step();
  }
}

SimDrive::Time::duration SimDrive::strict_sync_timeout() const noexcept {
  return std::chrono::ceil<Time::duration>(
      std::chrono::duration<double, std::micro>(settings_.profile.sync_watchdog_factor * cycle_period_us_));
}

void SimDrive::check_strict_sync_watchdog(Time now) noexcept {
  if (!strict_sync_armed_ || cycle_period_us_ == 0 || silent_) return;
  if (nmt_ != NmtState::pre_operational && nmt_ != NmtState::operational) return;
  if (now - last_sync_at_ < strict_sync_timeout()) return;
  strict_sync_armed_ = false;  // one timeout per loss; the next SYNC re-arms it
  if (settings_.profile.sync_error_behaviour == SyncErrorBehaviour::fault) {
    raise_drive_fault(emcy_code::kSyncLost, now);
    return;
  }
  sync_lost_ = true;
  send_emcy(emcy_code::kSyncLost);
  enter_nmt_state(NmtState::pre_operational, now);
}

void SimDrive::send_later(const Frame& frame, Time at) noexcept {
  if (delayed_count_ == kMaxDelayed) {
    out_.push(frame);
    return;
  }
  delayed_[delayed_count_++] = {.at = at, .frame = frame};
}

void SimDrive::release_delayed(Time now) noexcept {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < delayed_count_; ++i) {
    if (delayed_[i].at <= now) {
      out_.push(delayed_[i].frame);
    } else {
      delayed_[kept++] = delayed_[i];
    }
  }
  delayed_count_ = kept;
  // The earliest first, for next_deadline(): delays differ, the queue holds a handful.
  std::sort(delayed_.begin(), delayed_.begin() + static_cast<std::ptrdiff_t>(delayed_count_),
            [](const Delayed& a, const Delayed& b) { return a.at < b.at; });
}

double SimDrive::random_uniform() noexcept {
  // splitmix64: small, seeded, the same sequence on every machine.
  std::uint64_t z = (random_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

bool SimDrive::follows_command() const noexcept {
  if (settings_.profile.follow_bit != FollowBit::needs_timing) return true;
  // 0x1006 and 0x60C2 both written, both equal to the SYNC period.
  const double period_us = timing_.period_s * 1e6;
  const double interpolation_s = interpolation_value_ * std::pow(10.0, static_cast<double>(interpolation_exponent_));
  return cycle_period_written_ && interpolation_written_ && std::abs(cycle_period_us_ - period_us) < 0.5 &&
         std::abs(interpolation_s - timing_.period_s) < 1e-9 + 1e-6 * timing_.period_s;
}

std::int16_t SimDrive::commanded_permille() noexcept {
  torque_limited_ = false;
  if (!psm_.operation_enabled() || !follows_command()) return 0;
  const int limit = std::min<int>(max_torque_permille_, 32767);
  const int target = target_torque_permille_;
  torque_limited_ = target > limit || target < -limit;
  return static_cast<std::int16_t>(std::clamp(target, -limit, limit));
}

void SimDrive::brake(Time now) noexcept {
  const double v = plant_.state().velocity_rad_s;
  const double dt = timing_.period_s;
  if (ramp_active_) {
    transition_since_ = now;  // a ramp under way is alive; the timeout ends only a stuck stop
    const double step = ramp_deceleration_rad_s2_ * dt;
    ramp_velocity_rad_s_ =
        std::abs(ramp_velocity_rad_s_) <= step ? 0.0 : ramp_velocity_rad_s_ - std::copysign(step, ramp_velocity_rad_s_);
    if (ramp_velocity_rad_s_ == 0.0 && std::abs(v) <= std::max(0.01, step)) {
      ramp_active_ = false;
      if (!psm_.stays_in_quick_stop()) {
        const PowerState before = psm_.state();
        psm_.complete_transition();  // ramp done: switch on disabled, torque off
        settle(before, now);
        return;
      }
    }
  } else if (!psm_.stays_in_quick_stop() || ramp_deceleration_rad_s2_ == 0.0) {
    set_applied_torque(0, now);
    return;
  }
  // The velocity loop along the ramp (or holding zero in quick stop active, options 5/6).
  const double rated_nm = rated_torque_mnm_ / 1e3;
  const double limit_nm = rated_nm * std::min<int>(max_torque_permille_, 32767) / 1e3;
  const double torque =
      std::clamp(settings_.profile.brake_gain_nm_s_rad * (ramp_velocity_rad_s_ - v), -limit_nm, limit_nm);
  const double permille = rated_nm > 0.0 ? torque / rated_nm * 1e3 : 0.0;
  set_applied_torque(static_cast<std::int16_t>(std::clamp(std::round(permille), -32767.0, 32767.0)), now);
}

Frame SimDrive::pack_tpdo(const PdoParameter& pdo) const noexcept {
  Frame f{.cob_id = pdo.cob_id()};
  const std::uint8_t used = can::pack_entries(pdo.entries(), f.data, [this](const can::MappedObject& o) noexcept {
    return read_object({o.index, o.sub_index}).raw();
  });
  f.dlc = settings_.profile.pad_tpdos ? std::uint8_t{8} : used;
  return f;
}

void SimDrive::send_sync_tpdos(const FaultInjector::SyncDue& malformed, Time now) noexcept {
  const can::NodeId n = settings_.node_id;
  const DriveProfile& profile = settings_.profile;
  const std::uint64_t index = ++syncs_in_operational_;
  const bool skip = malformed.no_answer || (profile.skip_sync_every_n != 0 && index % profile.skip_sync_every_n == 0) ||
                    (profile.skip_sync_probability > 0.0 && random_uniform() < profile.skip_sync_probability);
  const bool duplicate = profile.duplicate_tpdo_every_n != 0 && index % profile.duplicate_tpdo_every_n == 0;
  double delay_s = profile.sync_answer_delay_min_s;
  if (profile.sync_answer_delay_max_s > delay_s) {
    delay_s += random_uniform() * (profile.sync_answer_delay_max_s - delay_s);
  }
  if (malformed.answer_delay_s) delay_s = *malformed.answer_delay_s;  // an injected late answer
  const Time send_at = now + to_duration(delay_s);
  const auto send = [&](const Frame& f) {
    if (delay_s > 0.0) {
      send_later(f, send_at);
    } else {
      out_.push(f);
    }
  };
  for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
    const PdoParameter& p = pdos_.tpdos()[k];
    TpdoState& t = tpdo_states_[k];
    if (!p.valid() || !p.synchronous()) continue;
    Frame f = pack_tpdo(p);
    if (p.transmission_type == 0) {
      if (t.last_sent && *t.last_sent == f) continue;  // acyclic: only a change, at a SYNC
    } else if (++t.syncs < p.transmission_type) {
      continue;
    }
    t.syncs = 0;
    t.last_sent = f;
    t.last_sent_at = now;
    if (k == 0 && malformed.foreign_node_tpdo1) f.cob_id = can::tpdo1_cob_id(other_node(n));
    if (k == 0 && malformed.tpdo1_wrong_dlc && f.dlc > 0) {
      f.dlc = static_cast<std::uint8_t>(f.dlc - 1);
      f.data[f.dlc] = 0;  // bytes past the DLC are zero in every frame
    }
    if (skip) continue;
    send(f);
    if (k == 0 && duplicate) {
      send(f);
      ++counters_.tpdos_duplicated;
    }
  }
  if (skip) {
    ++counters_.syncs_skipped;
    return;
  }
  if (malformed.unsolicited_sdo_response) {
    out_.push(can::encode_sdo_read_response(n, cia402::kStatusword, SdoData::of(statusword())));
  }
}

void SimDrive::send_event_tpdos(Time now) noexcept {
  if (nmt_ != NmtState::operational || silent_) return;
  for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
    const PdoParameter& p = pdos_.tpdos()[k];
    TpdoState& t = tpdo_states_[k];
    if (!p.valid() || p.synchronous()) continue;
    const Frame f = pack_tpdo(p);
    if (t.last_sent) {
      const bool changed = f != *t.last_sent;
      const bool timer_due =
          p.event_timer_ms != 0 && now - t.last_sent_at >= std::chrono::milliseconds(p.event_timer_ms);
      const bool inhibited = now - t.last_sent_at < std::chrono::microseconds(100 * p.inhibit_100us);
      if (!(changed || timer_due) || inhibited) continue;
    }
    t.last_sent = f;
    t.last_sent_at = now;
    out_.push(f);
  }
}

void SimDrive::handle_rpdo(std::size_t k, const Frame& frame, Time now) noexcept {
  const PdoParameter& p = pdos_.rpdos()[k];
  if (frame.dlc != p.length_bytes()) {
    ++counters_.rpdo_wrong_dlc;  // the COB-ID matched, so the length is what is wrong
    return;
  }
  if (tracking()) plant_.command();
  if (p.synchronous()) {
    pending_rpdos_[k] = frame;  // the latest since the last SYNC, applied at the next
    return;
  }
  apply_rpdo(k, frame, now);
  if (psm_.state() != PowerState::quick_stop_active) set_applied_torque(commanded_permille(), now);
}

void SimDrive::apply_rpdo(std::size_t k, const Frame& frame, Time now) noexcept {
  std::optional<std::uint16_t> controlword;
  can::unpack_entries(pdos_.rpdos()[k].entries(), frame.data,
                      [&](const can::MappedObject& o, std::uint32_t raw) noexcept {
                        const ObjectAddress object{o.index, o.sub_index};
                        if (object == cia402::kControlword) {
                          controlword = static_cast<std::uint16_t>(raw);  // last: the values it acts with first
                        } else if (o.index > 0x0007) {                    // not a dummy entry
                          // A value the object refuses is dropped, as a real drive does (there is no one to tell).
                          (void)write_object(object, SdoData::of_raw(raw, bytes_of(o)), now);
                        }
                      });
  if (controlword) apply_controlword(*controlword, now);
}

// --- SDO ----------------------------------------------------------------------------------

void SimDrive::handle_sdo(const Frame& frame, Time now) noexcept {
  if (frame.dlc != 8) {
    ++counters_.sdo_wrong_dlc;
    return;
  }
  const can::NodeId n = settings_.node_id;
  // Past the DLC check the frame has 8 bytes, so the object address is there to echo.
  const ObjectAddress object{.index = can::load_le<std::uint16_t>(frame.data, 1), .sub_index = frame.data[3]};
  // Only a transfer's own next segment continues it; anything else ends it.
  const Upload upload = std::exchange(upload_, Upload{});
  const Download download = std::exchange(download_, Download{});

  if (const auto request = can::decode_sdo_request(n, frame)) {
    if (request->kind == can::SdoRequestKind::read) {
      start_upload(object);
    } else {
      write_by_sdo(object, request->data, now);
    }
  } else if ((frame.data[0] & kInitiateDownloadMask) == kExpeditedNoSize) {
    // e = 1, s = 0: the size is not given; the object's type says it (CiA 301).
    const Lookup found = find_object(object, has_velocity_unit());
    const std::uint8_t size = found.info && found.info->size_bytes > 0 ? found.info->size_bytes : 4;
    write_by_sdo(object, SdoData::of_raw(can::load_le<std::uint32_t>(frame.data, 4), size), now);
  } else if (const auto segment_request = can::decode_sdo_upload_segment_request(n, frame)) {
    upload_ = upload;
    upload_segment(segment_request->toggle, object);
  } else if (can::decode_sdo_client_abort(n, frame)) {
    // A client's abort ends the transfer; it has no answer.
  } else if (const auto initiate = can::decode_sdo_download_initiate_segmented(n, frame)) {
    start_download(initiate->object, initiate->size_bytes);
  } else if (const auto segment = can::decode_sdo_download_segment(n, frame)) {
    download_ = download;
    download_segment(*segment, object, now);
  } else {
    out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::command_specifier_unknown));
  }
}

std::optional<ObjectInfo> SimDrive::sdo_object(ObjectAddress object) noexcept {
  const can::NodeId n = settings_.node_id;
  if (const auto injected = injector_.sdo_abort_for(object)) {
    out_.push(can::encode_sdo_abort(n, object, *injected));
    return std::nullopt;
  }
  Lookup found = find_object(object, has_velocity_unit());
  if (!found.info) {
    out_.push(can::encode_sdo_abort(n, object, found.missing));
    return std::nullopt;
  }
  if (object == cia402::kMotorRatedTorque && settings_.profile.rated_torque_written_by_master) {
    found.info->access = Access::read_write;
  }
  if (object == ObjectAddress{object::kInterpolationTimePeriod, 2} &&
      settings_.profile.interpolation_exponent == InterpolationExponent::read_only) {
    found.info->access = Access::read_only;
  }
  return found.info;
}

void SimDrive::start_upload(ObjectAddress object) noexcept {
  const can::NodeId n = settings_.node_id;
  const auto info = sdo_object(object);
  if (!info) return;
  if (info->size_bytes == 0) {  // the device name: segmented unless it fits in 4 bytes
    const std::string& name = settings_.profile.device_name;
    if (name.size() <= 4) {
      can::FrameData bytes{};
      std::memcpy(bytes.data(), name.data(), name.size());
      const auto raw = static_cast<std::uint32_t>(can::load_le_bytes(bytes, 0, name.size()));
      out_.push(can::encode_sdo_read_response(n, object, SdoData::of_raw(raw, static_cast<std::uint8_t>(name.size()))));
      return;
    }
    upload_.active = true;
    upload_.object = object;
    out_.push(can::encode_sdo_upload_initiate_segmented(n, object, static_cast<std::uint32_t>(name.size())));
    return;
  }
  const SdoData value = read_object(object);
  out_.push(settings_.profile.sdo_size_indicated ? can::encode_sdo_read_response(n, object, value)
                                                 : can::encode_sdo_read_response_unsized(n, object, value));
}

void SimDrive::upload_segment(bool toggle, ObjectAddress object) noexcept {
  const can::NodeId n = settings_.node_id;
  if (!upload_.active) {
    out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::command_specifier_unknown));
    return;
  }
  if (toggle != upload_.toggle) {
    out_.push(can::encode_sdo_abort(n, upload_.object, SdoAbortCode::toggle_bit_not_alternated));
    upload_ = {};
    return;
  }
  const std::string& name = settings_.profile.device_name;
  const std::size_t count = std::min(can::kSdoSegmentMaxBytes, name.size() - upload_.offset);
  std::array<std::uint8_t, can::kSdoSegmentMaxBytes> bytes{};
  std::memcpy(bytes.data(), name.data() + upload_.offset, count);
  upload_.offset += count;
  const bool last = upload_.offset >= name.size();
  out_.push(can::encode_sdo_upload_segment(n, toggle, {bytes.data(), count}, last));
  upload_.toggle = !upload_.toggle;
  if (last) upload_ = {};
}

void SimDrive::start_download(ObjectAddress object, std::optional<std::uint32_t> size_bytes) noexcept {
  const can::NodeId n = settings_.node_id;
  const auto info = sdo_object(object);
  if (!info) return;
  if (info->access == Access::read_only) {
    out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::write_of_read_only));
    return;
  }
  // Every writable object fits in 4 bytes: a longer announced size cannot be right.
  if (size_bytes && *size_bytes != info->size_bytes) {
    out_.push(can::encode_sdo_abort(
        n, object, *size_bytes > info->size_bytes ? SdoAbortCode::length_too_high : SdoAbortCode::length_too_low));
    return;
  }
  download_.active = true;
  download_.object = object;
  out_.push(can::encode_sdo_write_response(n, object));
}

void SimDrive::download_segment(const can::SdoSegment& segment, ObjectAddress unexpected, Time now) noexcept {
  const can::NodeId n = settings_.node_id;
  if (!download_.active) {
    out_.push(can::encode_sdo_abort(n, unexpected, SdoAbortCode::command_specifier_unknown));
    return;
  }
  const ObjectAddress object = download_.object;
  if (segment.toggle != download_.toggle) {
    out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::toggle_bit_not_alternated));
    download_ = {};
    return;
  }
  if (download_.size_bytes + segment.size_bytes > Download::kMaxBytes) {
    out_.push(can::encode_sdo_abort(n, object, SdoAbortCode::length_too_high));
    download_ = {};
    return;
  }
  std::memcpy(download_.bytes.data() + download_.size_bytes, segment.bytes.data(), segment.size_bytes);
  download_.size_bytes = static_cast<std::uint8_t>(download_.size_bytes + segment.size_bytes);
  download_.toggle = !download_.toggle;
  if (!segment.last) {
    out_.push(can::encode_sdo_download_segment_response(n, segment.toggle));
    return;
  }
  const Download done = std::exchange(download_, Download{});
  const auto raw = static_cast<std::uint32_t>(can::load_le_bytes(done.bytes, 0, done.size_bytes));
  // The last segment is answered with the write's outcome: its response, or the abort.
  std::optional<SdoAbortCode> abort = SdoAbortCode::length_too_low;
  if (done.size_bytes > 0) {
    const SdoData data = SdoData::of_raw(raw, done.size_bytes);
    abort = check_write(*find_object(object, has_velocity_unit()).info, data);
    if (!abort) abort = write_object(object, data, now);
  }
  out_.push(abort ? can::encode_sdo_abort(n, object, *abort)
                  : can::encode_sdo_download_segment_response(n, segment.toggle));
}

void SimDrive::write_by_sdo(ObjectAddress object, SdoData data, Time now) noexcept {
  const can::NodeId n = settings_.node_id;
  const auto info = sdo_object(object);
  if (!info) return;
  auto abort = check_write(*info, data);
  if (!abort) abort = write_object(object, data, now);
  out_.push(abort ? can::encode_sdo_abort(n, object, *abort) : can::encode_sdo_write_response(n, object));
}

std::int32_t SimDrive::velocity_actual() const noexcept {
  const double v = plant_.state().velocity_rad_s;
  if (velocity_unit_ == 0) return velocity_increments_s(v, settings_.increments_per_revolution);
  return velocity_in_unit(v, velocity_unit_);
}

SdoData SimDrive::read_object(ObjectAddress object) const noexcept {
  const JointState& x = plant_.state();
  const DriveProfile& p = settings_.profile;
  if (PdoParameters::handles(object.index)) {
    const std::uint32_t raw = pdos_.read(object);
    const Lookup found = find_object(object, has_velocity_unit());
    return SdoData::of_raw(raw, found.info ? found.info->size_bytes : 4);
  }
  switch (object.index) {
    case object::kDeviceType: return SdoData::of(p.device_type);
    case object::kErrorRegister: return SdoData::of(error_register());
    case object::kErrorHistory:
      if (object.sub_index == 0) return SdoData::of(error_history_count_);
      return SdoData::of(object.sub_index <= error_history_count_ ? error_history_[object.sub_index - 1u]
                                                                  : std::uint32_t{0});
    case object::kCommunicationCyclePeriod: return SdoData::of(cycle_period_us_);
    case object::kConsumerHeartbeat:
      if (object.sub_index == 0) return SdoData::of(static_cast<std::uint8_t>(kHeartbeatConsumers));
      return SdoData::of(consumer_entries_[object.sub_index - 1u]);
    case object::kHeartbeatTime: return SdoData::of(heartbeat_ms_);
    case object::kIdentity:
      switch (object.sub_index) {
        case 0: return SdoData::of(kIdentityEntries);
        case 1: return SdoData::of(p.vendor_id);
        case 2: return SdoData::of(p.product_code);
        case 3: return SdoData::of(p.revision);
        default: return SdoData::of(std::uint32_t{settings_.node_id.value()});  // serial number
      }
    case object::kSyncCounterOverflow: return SdoData::of(sync_counter_overflow_);
    case object::kAbortConnectionOptionCode: return SdoData::of(abort_connection_option_);
    case object::kQuickStopOptionCode: return SdoData::of(quick_stop_option_);
    case object::kFaultReactionOptionCode: return SdoData::of(kFaultReactionOptionCoast);
    case object::kMaxTorque: return SdoData::of(max_torque_permille_);
    case object::kSiUnitVelocity: return SdoData::of(velocity_unit_);
    case object::kInterpolationTimePeriod:
      switch (object.sub_index) {
        case 0: return SdoData::of(std::uint8_t{2});
        case 1: return SdoData::of(interpolation_value_);
        default: return SdoData::of(interpolation_exponent_);
      }
    case object::kSupportedDriveModes: return SdoData::of(p.supported_drive_modes);
    default: break;
  }
  if (object == cia402::kControlword) return SdoData::of(controlword_);
  if (object == cia402::kStatusword) return SdoData::of(statusword());
  if (object == cia402::kModesOfOperation) return SdoData::of(mode_of_operation_);
  if (object == cia402::kModesOfOperationDisplay) return SdoData::of(mode_display_);
  if (object == cia402::kPositionActual) {
    return SdoData::of(position_increments(x.position_rad, settings_.increments_per_revolution));
  }
  if (object == cia402::kVelocityActual) return SdoData::of(velocity_actual());
  if (object == cia402::kTargetTorque) return SdoData::of(target_torque_permille_);
  if (object == cia402::kMotorRatedTorque) return SdoData::of(rated_torque_mnm_);
  return SdoData::of(applied_permille_);  // kTorqueActual: find_object admitted nothing else
}

std::optional<SdoAbortCode> SimDrive::write_communication_object(ObjectAddress object, SdoData data,
                                                                 Time now) noexcept {
  const std::uint32_t raw = data.raw();
  if (PdoParameters::handles(object.index)) {
    if (nmt_ != NmtState::pre_operational) return SdoAbortCode::cannot_store_device_state;
    const bool mapping_entry = (object.index & 0x200) != 0 && object.sub_index > 0;
    if (mapping_entry) {
      if (const auto refused = injector_.mapping_abort_for(raw)) return refused;
    }
    return pdos_.write(object, data, has_velocity_unit());
  }
  switch (object.index) {
    case object::kErrorHistory:
      if (raw != 0) return SdoAbortCode::invalid_value;  // CiA 301: only 0 (clear) is written
      error_history_count_ = 0;
      error_history_ = {};
      return std::nullopt;
    case object::kCommunicationCyclePeriod:
      cycle_period_us_ = raw;
      cycle_period_written_ = true;
      return std::nullopt;
    case object::kConsumerHeartbeat: {
      const std::size_t i = object.sub_index - 1u;
      const auto producer = (raw >> 16) & 0xFF;
      if ((raw & 0xFF000000) != 0 || (static_cast<std::uint16_t>(raw) != 0 && producer == 0)) {
        return SdoAbortCode::invalid_value;
      }
      // CiA 301: two active entries for one producer are refused.
      for (std::size_t j = 0; j < kHeartbeatConsumers; ++j) {
        const std::uint32_t other = consumer_entries_[j];
        if (j != i && static_cast<std::uint16_t>(raw) != 0 && static_cast<std::uint16_t>(other) != 0 &&
            ((other >> 16) & 0xFF) == producer) {
          return SdoAbortCode::parameter_incompatibility;
        }
      }
      consumer_entries_[i] = raw;
      consumers_[i] = {};
      return std::nullopt;
    }
    case object::kHeartbeatTime:
      heartbeat_ms_ = static_cast<std::uint16_t>(raw);
      restart_heartbeat(now);
      return std::nullopt;
    case object::kSyncCounterOverflow:
      // CiA 301 (and CANopenNode): changed only while 0x1006 is 0.
      if (cycle_period_us_ != 0) return SdoAbortCode::cannot_store_device_state;
      if (raw == 1 || raw > 240) return SdoAbortCode::invalid_value;
      sync_counter_overflow_ = static_cast<std::uint8_t>(raw);
      return std::nullopt;
    default: return SdoAbortCode::unsupported_access;  // unreachable: find_object has no other
  }
}

std::optional<SdoAbortCode> SimDrive::write_object(ObjectAddress object, SdoData data, Time now) noexcept {
  // check_write has matched the size, so as<T>() of the object's type has a value.
  if (object.index < 0x2000) return write_communication_object(object, data, now);
  switch (object.index) {
    case object::kAbortConnectionOptionCode: {
      const std::int16_t option = *data.as<std::int16_t>();
      if (option < 0 || option > 3) return SdoAbortCode::invalid_value;
      abort_connection_option_ = option;
      return std::nullopt;
    }
    case object::kQuickStopOptionCode: {
      const std::int16_t option = *data.as<std::int16_t>();
      // 3, 4, 7, 8 are the current / voltage limit ramps, which this drive does not have.
      if (option != 0 && option != 1 && option != 2 && option != 5 && option != 6) {
        return SdoAbortCode::invalid_value;
      }
      quick_stop_option_ = option;
      psm_.set_quick_stop_option(option);
      return std::nullopt;
    }
    case object::kFaultReactionOptionCode:
      if (*data.as<std::int16_t>() != kFaultReactionOptionCoast) return SdoAbortCode::invalid_value;
      return std::nullopt;
    case object::kMaxTorque: max_torque_permille_ = *data.as<std::uint16_t>(); return std::nullopt;
    case object::kSiUnitVelocity:
      if (!valid_velocity_unit(data.raw())) return SdoAbortCode::invalid_value;
      velocity_unit_ = data.raw();
      return std::nullopt;
    case object::kInterpolationTimePeriod:
      if (object.sub_index == 1) {
        interpolation_value_ = *data.as<std::uint8_t>();
      } else {
        const std::int8_t exponent = *data.as<std::int8_t>();
        if (exponent != -3 && settings_.profile.interpolation_exponent == InterpolationExponent::only_minus_3) {
          return SdoAbortCode::invalid_value;
        }
        interpolation_exponent_ = exponent;
      }
      interpolation_written_ = true;
      return std::nullopt;
    default: break;
  }
  if (object == cia402::kControlword) {
    apply_controlword(*data.as<std::uint16_t>(), now);
    return std::nullopt;
  }
  if (object == cia402::kModesOfOperation) {
    const std::int8_t mode = *data.as<std::int8_t>();
    // Modes 1..10 are bits 0..9 of 0x6502; only the supported ones are accepted.
    if (mode < 1 || mode > 10 || (settings_.profile.supported_drive_modes & (1u << (mode - 1))) == 0) {
      return SdoAbortCode::invalid_value;
    }
    write_mode(mode, now);
    return std::nullopt;
  }
  if (object == cia402::kMotorRatedTorque) {  // writable only when the master must write it
    if (*data.as<std::uint32_t>() == 0) return SdoAbortCode::invalid_value;
    rated_torque_mnm_ = *data.as<std::uint32_t>();
    return std::nullopt;
  }
  target_torque_permille_ = *data.as<std::int16_t>();  // kTargetTorque: the last writable object
  return std::nullopt;
}

void SimDrive::write_mode(std::int8_t mode, Time now) noexcept {
  const DriveProfile& p = settings_.profile;
  const bool changed = mode != mode_of_operation_;
  mode_of_operation_ = mode;
  if (injector_.mode_never_reached()) {
    if (p.pending_mode_display == PendingModeDisplay::minus_one) mode_display_ = -1;
    return;
  }
  if (p.mode_switch_delay_s <= 0.0) {
    mode_display_ = mode;
    return;
  }
  if (!changed && !mode_active_at_) return;  // the mode is already active
  if (p.pending_mode_display == PendingModeDisplay::minus_one) mode_display_ = -1;
  mode_active_at_ = now + to_duration(p.mode_switch_delay_s);
}

// --- power state machine, faults, errors ---------------------------------------------------

void SimDrive::apply_controlword(std::uint16_t controlword, Time now) noexcept {
  controlword_ = controlword;
  const PowerState before = psm_.state();
  psm_.on_controlword(controlword, mode_display_ == cia402::kModeCyclicSynchronousTorque,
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
  if (due.warning) {
    warning_ = *due.warning;
    send_emcy(*due.warning);
  }
  if (due.go_silent) silent_ = true;
  if (due.reboot) {
    ++counters_.reboots;
    leave_operational(now);
    initialise(now, true);  // reset node: boot-up, pre-operational, the stored mapping
  }
}

void SimDrive::settle(PowerState before, Time now) noexcept {
  const PowerState after = psm_.state();
  if (after == before) return;
  if (before == PowerState::operation_enabled && timing_.clock == PlantClock::lockstep) {
    plant_.start(now);  // tracking ends: from here the own clock (drive_plant.hpp)
  }
  if (after == PowerState::operation_enabled && timing_.clock == PlantClock::lockstep) {
    plant_.track();  // tracking begins: from here the SYNCs move the plant
  }
  if (psm_.in_transition()) transition_since_ = now;
  if (after == PowerState::operation_enabled) watchdog_since_ = now;
  ramp_active_ = false;
  if (after == PowerState::quick_stop_active && before == PowerState::operation_enabled) {
    const std::int16_t option = quick_stop_option_;
    ramp_deceleration_rad_s2_ = option == 1 || option == 5   ? settings_.profile.slow_down_deceleration_rad_s2
                                : option == 2 || option == 6 ? settings_.profile.quick_stop_deceleration_rad_s2
                                                             : 0.0;
    if (option == 0) {
      // Option 0: disable the drive function at once; the motor coasts.
      psm_.disable_voltage();
      set_applied_torque(0, now);
      return;
    }
    if (ramp_deceleration_rad_s2_ > 0.0) {
      ramp_active_ = true;
      ramp_velocity_rad_s_ = plant_.state().velocity_rad_s;
      return;  // the torque holds until the ramp's first step at the next SYNC
    }
  }
  if (!psm_.operation_enabled()) set_applied_torque(0, now);
  if (before == PowerState::fault && after == PowerState::switch_on_disabled) {
    drive_fault_.reset();
    send_emcy(emcy_code::kErrorReset);
  }
}

void SimDrive::set_applied_torque(std::int16_t permille, Time now) noexcept {
  applied_permille_ = permille;
  plant_.set_torque(torque_nm(permille, rated_torque_mnm_), now);
}

void SimDrive::record_error(std::uint16_t error_code) noexcept {
  // 0x1003: newest first, the oldest falls off the end.
  for (std::size_t i = kErrorHistoryLength - 1; i > 0; --i) error_history_[i] = error_history_[i - 1];
  error_history_[0] = error_code;
  error_history_count_ =
      static_cast<std::uint8_t>(std::min<std::size_t>(error_history_count_ + 1u, kErrorHistoryLength));
}

void SimDrive::send_emcy(std::uint16_t error_code) noexcept {
  if (error_code != emcy_code::kErrorReset) record_error(error_code);
  if (nmt_ == NmtState::stopped) return;  // CiA 301: a stopped node sends only NMT error control
  out_.push(can::encode_emcy(settings_.node_id, {.error_code = error_code, .error_register = error_register()}));
}

std::span<const Frame> SimDrive::output() noexcept {
  if (silent_) out_.clear();  // a dead drive sends nothing, whatever happened inside
  return out_.frames();
}

}  // namespace jointd::simdrive
