#include "hal/can/cia402_master.hpp"

#include <poll.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include "hal/can/can_error.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/drive_commissioning.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/hex_text.hpp"
#include "hal/can/sdo_client.hpp"
#include "hal/can/sync.hpp"
#include "util/time_conversion.hpp"

namespace jointd::can {

namespace {

using cia402::PowerState;
namespace cw = cia402::controlword;

constexpr ObjectAddress kErrorRegister{0x1001, 0};       // CiA 301, u8
constexpr std::uint16_t kPredefinedErrorField = 0x1003;  // CiA 301: sub 0 count (u8), subs 1.. u32, newest first
constexpr std::uint8_t kMaxErrorHistory = 16;            // read at most this many of 0x1003's entries
constexpr std::uint16_t kStatuswordWarning = 1u << 7;
constexpr std::uint16_t kStatuswordFollowsCommand = 1u << 12;  // CST: "drive follows the command value"

// How long activate() waits at most for the enabling cycles' last answers, SYNC kept running.
constexpr std::chrono::milliseconds kMaxSettle{50};

// Error frames accumulate: what was ever reported stays visible.
ErrorFrame merge(ErrorFrame a, const ErrorFrame& b) {
  a.tx_timeout |= b.tx_timeout;
  a.controller |= b.controller;
  a.rx_overflow |= b.rx_overflow;
  a.tx_overflow |= b.tx_overflow;
  a.rx_warning |= b.rx_warning;
  a.tx_warning |= b.tx_warning;
  a.rx_passive |= b.rx_passive;
  a.tx_passive |= b.tx_passive;
  a.bus_off |= b.bus_off;
  a.restarted |= b.restarted;
  return a;
}

std::string seconds_text(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", std::chrono::duration<double>(d).count());
  return buf;
}

// The fault an error frame stands for, worst first; none for warnings and recoveries.
std::optional<FaultKind> bus_fault_of(const ErrorFrame& e) {
  if (e.bus_off) return FaultKind::bus_off;
  if (e.error_passive()) return FaultKind::bus_error_passive;
  if (e.rx_overflow || e.tx_overflow) return FaultKind::controller_overflow;
  if (e.tx_timeout) return FaultKind::tx_queue_full;
  return std::nullopt;
}

// FaultKind lists the bus faults worst first.
std::optional<FaultKind> worse(std::optional<FaultKind> a, std::optional<FaultKind> b) {
  if (!a) return b;
  if (!b) return a;
  return std::min(*a, *b);
}

// The most power-state steps a transition takes (fault → switch on disabled → ready to switch on →
// switched on → operation enabled, then bit 12), for cycle_until's overall bound.
constexpr int kMaxTransitionSteps = 6;

std::string node_name(NodeId n) { return "node " + std::to_string(n.value()); }

std::string nmt_state_text(NmtState s) {
  switch (s) {
    case NmtState::boot_up: return "boot-up";
    case NmtState::stopped: return "stopped";
    case NmtState::operational: return "operational";
    case NmtState::pre_operational: return "pre-operational";
  }
  return "unknown";
}

// The controlword that moves a drive one step towards operation enabled.
std::uint16_t enable_step(PowerState s, bool fault_reset_edge) {
  switch (s) {
    case PowerState::switch_on_disabled: return cw::kShutdown;
    case PowerState::ready_to_switch_on: return cw::kSwitchOn;
    case PowerState::switched_on:
    case PowerState::operation_enabled: return cw::kEnableOperation;
    case PowerState::fault: return fault_reset_edge ? cw::kFaultReset : cw::kDisableVoltage;
    default: return cw::kDisableVoltage;  // quick stop active, not ready, unknown: towards switch on disabled
  }
}

}  // namespace

Cia402Bus::Cia402Bus(Cia402BusSetup setup) : setup_(std::move(setup)) {
  derived_budget_ =
      cycle_feedback_bus_time(setup_.drives, setup_.bitrate_bit_s, setup_.sync_counter_overflow.value_or(0)) +
      setup_.drive_latency;
  for (const DriveSetup& s : setup_.drives) {
    Drive d;
    d.setup = s;
    d.units = configured_units(s);
    const std::span<const PdoLayout> tx = s.mapping.tx();
    bool any_synchronous = false;
    for (std::size_t k = 0; k < tx.size(); ++k) {
      if (is_synchronous(tx[k])) {
        d.tpdos[k].divider = tx[k].transmission_type;
        any_synchronous = true;
      }
      if (tx[k].maps(pdo_object::kPositionActual.index)) d.position_tpdo = static_cast<int>(k);
      if (!is_synchronous(tx[k]) && tx[k].maps(pdo_object::kStatusword.index)) {
        d.event_statusword_tpdo = static_cast<int>(k);
        d.statusword_late_after =
            event_statusword_late_after(std::chrono::milliseconds(s.tpdo_event_timer_ms), setup_.period);
      }
    }
    if (!any_synchronous)
      throw CanError(node_name(s.node) +
                     ": no TPDO has a synchronous transmission type (1..240): the master could not tell "
                     "whether a cycle's feedback is fresh; make the TPDO with the statusword and position "
                     "actual synchronous");
    d.velocity_mapped = has(s.mapping.tx_fields(), ProcessField::velocity_actual);
    d.missed_window.assign(std::max<std::uint32_t>(setup_.missed_window_syncs, 1), 0);
    drives_.push_back(d);
  }
}

Cia402Bus::Cia402Bus(Cia402BusSetup setup, CanSocket socket) : Cia402Bus(std::move(setup)) {
  socket_.emplace(std::move(socket));
}

Cia402Bus::~Cia402Bus() { deactivate(); }

std::chrono::nanoseconds Cia402Bus::feedback_budget() const noexcept {
  return setup_.feedback_budget.value_or(derived_budget_);
}

std::optional<std::string> Cia402Bus::budget_warning() const {
  if (!setup_.feedback_budget || *setup_.feedback_budget >= derived_budget_) return std::nullopt;
  const auto us = [](std::chrono::nanoseconds d) { return std::to_string((d.count() + 999) / 1000) + " us"; };
  std::size_t tpdos = 0;
  for (const Drive& d : drives_)
    for (const TpdoTrack& t : d.tpdos) tpdos += t.divider > 0 ? 1 : 0;
  return "feedback budget " + us(*setup_.feedback_budget) +
         " is shorter than the bus can deliver a cycle's feedback: SYNC + " + std::to_string(tpdos) +
         " synchronous TPDO(s) take up to " + us(derived_budget_ - setup_.drive_latency) + " at " +
         std::to_string(static_cast<long long>(setup_.bitrate_bit_s / 1000)) + " kbit/s, plus the drive latency " +
         us(setup_.drive_latency) + " = " + us(derived_budget_) +
         ": feedback will be late on every tick; raise the budget or leave it out to derive it";
}

void Cia402Bus::open_socket() {
  std::vector<std::uint16_t> ids;
  for (const Drive& d : drives_) {
    for (std::uint16_t id :
         {emcy_cob_id(d.setup.node), sdo_response_cob_id(d.setup.node), heartbeat_cob_id(d.setup.node)})
      ids.push_back(id);
    for (const PdoLayout& t : d.setup.mapping.tx()) ids.push_back(t.cob_id);
  }
  ids.push_back(kSyncCobId);  // its echo dates each SYNC (see "Matching answers to SYNCs")
  socket_.emplace(CanSocket::open(setup_.interface, ids, CanSocket::OwnFrames::echoed));
}

std::chrono::nanoseconds event_statusword_late_after(std::chrono::milliseconds event_timer,
                                                     std::chrono::nanoseconds period) noexcept {
  if (event_timer.count() <= 0) return std::chrono::nanoseconds{0};
  return 2 * event_timer + period;
}

bool Cia402Bus::Drive::statusword_late(std::chrono::nanoseconds now, std::uint64_t syncs,
                                       std::chrono::nanoseconds period) const noexcept {
  if (statusword_late_after.count() == 0) return false;
  const TpdoTrack& t = tpdos[static_cast<std::size_t>(event_statusword_tpdo)];
  return now - t.came_at > statusword_late_after &&
         static_cast<std::int64_t>(syncs - t.came_at_sync) * period > statusword_late_after;
}

bool Cia402Bus::Drive::fresh() const noexcept {
  return std::none_of(tpdos.begin(), tpdos.end(), [](const TpdoTrack& t) { return t.owed || t.kept_owed > 0; });
}

void Cia402Bus::take_tpdo(Drive& d, std::size_t k, const Frame& frame, std::chrono::nanoseconds at) noexcept {
  const PdoLayout& layout = d.setup.mapping.tpdos[k];
  TpdoTrack& t = d.tpdos[k];
  ++t.frames;
  // Lengths as lely takes them: a longer PDO is used for its mapped bytes, a shorter one dropped.
  Frame f = frame;
  if (f.dlc > layout.dlc()) {
    ++d.status.pdo_length_exceeded;
    f.dlc = static_cast<std::uint8_t>(layout.dlc());
    std::fill(f.data.begin() + f.dlc, f.data.end(), std::uint8_t{0});
  } else if (f.dlc < layout.dlc()) {
    ++d.status.short_tpdos;
    ++t.short_frames;
    t.short_dlc = frame.dlc;
    return;
  }
  ProcessData data = d.actual;
  const Decoded<ProcessFields> got = unpack_pdo(layout, f, data);
  if (!got) {
    ++d.status.malformed_frames;
    return;
  }
  if (t.divider == 0) {  // event-driven: news, owed nothing
    t.came_at = at;
    t.came_at_sync = syncs_;
    return take_values(d, k, data, *got, false);
  }
  // A drive answers in order: while the keeper's SYNCs (those counted since the master's SYNC
  // before the one on the wire) are owed answers, its next answers are theirs, however late.
  if (t.kept_before > 0 || t.kept_owed > 0) {
    --(t.kept_before > 0 ? t.kept_before : t.kept_owed);
    ++t.answers;
    return take_values(d, k, data, *got, false);
  }
  // Without the echo, a frame stamped before the SYNC on the wire belongs to the SYNC before.
  const bool before_this_sync = !socket_->echoes_own() && at < wire_at_;
  bool on_time = false;
  if (before_this_sync) {
    if (!t.owed_before) {
      // In the enabling and stopping cycles a straggler of an earlier cycle (see below).
      if (!realigning_ && !settling_) ++d.status.duplicate_tpdos;
      return;
    }
    t.owed_before = false;
    ++t.answers;
    ++d.status.late_answers;
  } else if (t.owed) {
    t.owed = false;
    t.answered = true;
    ++t.answers;
    if (wire_syncs_ <= finished_syncs_) {
      ++d.status.late_answers;  // its tick is over: news, not that tick's answer
    } else {
      on_time = true;
    }
  } else if (t.filled_owed > 0) {
    // After the answer to the master's SYNC, those to the keeper's that filled its wait.
    --t.filled_owed;
    ++t.answers;
    return take_values(d, k, data, *got, false);
  } else if (t.answered) {
    // In a lifecycle phase the keeper's SYNCs are answered too: the latest news, no duplicate.
    if (settling_) return take_values(d, k, data, *got, false);
    // The enabling and stopping cycles give up what is owed at every SYNC: a second answer there
    // is a straggler of an earlier cycle's (a drive that answered late), older than the one taken:
    // dropped, no duplicate (those count in the loop's ticks).
    if (realigning_) return;
    ++d.status.duplicate_tpdos;
    return;
  } else if (realigning_ && t.divider > 1) {
    // The drive counts its n SYNCs from another one than the master: take its phase.
    t.phase = static_cast<std::uint8_t>(wire_syncs_ % t.divider);
    t.answered = true;
    ++t.due;
    ++t.answers;
    on_time = true;
  } else if (!settling_) {
    ++d.status.extra_tpdos;  // settling: a straggler of the enabling cycles, owed nothing
  }
  if (on_time) {
    d.cycle_latency = std::max(d.cycle_latency, at - wire_at_);
    if (realigning_) d.status.enabling_latency_max = std::max(d.status.enabling_latency_max, d.cycle_latency);
  }
  take_values(d, k, data, *got, on_time);
}

void Cia402Bus::take_values(Drive& d, std::size_t k, const ProcessData& data, ProcessFields fields,
                            bool on_time) noexcept {
  d.answered_since_start |= started_;  // a TPDO taken (of its mapping's length) renews the state
  d.last_tpdo_sync = syncs_;
  d.actual = data;
  const TpdoTrack& t = d.tpdos[k];
  if (has(fields, ProcessField::statusword)) {
    const std::uint16_t before = d.status.statusword;
    d.status.statusword = data.statusword;
    d.status.power_state = cia402::decode_power_state(data.statusword);
    if ((data.statusword & kStatuswordWarning) && !((before & kStatuswordWarning) && d.statusword_seen))
      ++d.status.warnings;
    if (d.status.power_state == PowerState::fault || d.status.power_state == PowerState::fault_reaction_active)
      d.fault_seen = true;
    d.statusword_seen = true;
  }
  if (has(fields, ProcessField::modes_of_operation_display)) d.status.mode_display = data.modes_of_operation_display;
  if (has(fields, ProcessField::position_actual)) {
    const double position_rad = d.units.position_rad(data.position_actual_inc);
    d.feedback.state.position_rad = position_rad;
    if (!d.velocity_mapped && static_cast<int>(k) == d.position_tpdo) {
      // Consecutive on-time samples are one divider's SYNCs apart on the drive's clock.
      if (on_time) {
        if (d.last_position_sample && *d.last_position_sample + 1 == t.due)
          d.feedback.state.velocity_rad_s =
              (position_rad - d.last_position_rad) /
              (std::chrono::duration<double>(setup_.period).count() * static_cast<double>(t.divider));
        d.last_position_sample = t.due;
        d.last_position_rad = position_rad;
      } else if (t.divider > 0) {
        d.last_position_sample.reset();  // a late sample: restart at the next on-time pair
      }
    }
  }
  if (has(fields, ProcessField::velocity_actual))
    d.feedback.state.velocity_rad_s = d.units.velocity_rad_s(data.velocity_actual);
  if (has(fields, ProcessField::torque_actual)) d.feedback.torque_nm = d.units.torque_nm(data.torque_actual_permille);
}

void Cia402Bus::dispatch(const Received& rx) noexcept {
  if (rx.status == RxStatus::frame)
    dispatch(rx.frame, rx.at, rx.own);
  else if (rx.status == RxStatus::error_frame) {
    bus_errors_ = merge(bus_errors_, rx.error);
    cycle_bus_error_ = worse(cycle_bus_error_, bus_fault_of(rx.error));
  }
}

void Cia402Bus::dispatch(const Frame& f) noexcept {
  // Only an echoing socket lets SYNCs in: one that comes without its flag (through SdoClient, or a
  // wait that kept no receive details) is taken as our echo, dated now.
  dispatch(f, CanSocket::wall_now(), f.cob_id == kSyncCobId && socket_->echoes_own());
}

void Cia402Bus::dispatch(const Frame& f, std::chrono::nanoseconds at, bool own) noexcept {
  if (f.cob_id == kSyncCobId) {
    // An echo stamped before the last SYNC was queued is an older SYNC's, read late (a tick that
    // could not drain its queue): send_sync() took that SYNC as on the wire already, and counting
    // the echo again would date the newer SYNC by it (its answers then a period off).
    if (own) {
      if (at >= last_sync_at_) sync_on_wire(at);
    } else if (!keeper_ || !keeper_->active())
      ++foreign_frames_;  // another SYNC producer on the bus (the keeper's are ours)
    return;
  }
  for (Drive& d : drives_) {
    const std::span<const PdoLayout> tx = d.setup.mapping.tx();
    if (const auto t = std::find_if(tx.begin(), tx.end(), [&](const PdoLayout& l) { return l.cob_id == f.cob_id; });
        t != tx.end()) {
      take_tpdo(d, static_cast<std::size_t>(t - tx.begin()), f, at);
      return;
    }
  }
  dispatch_other(f);
}

void Cia402Bus::dispatch_other(const Frame& f) noexcept {
  for (Drive& d : drives_) {
    const NodeId n = d.setup.node;
    if (f.cob_id == emcy_cob_id(n)) {
      if (const auto e = decode_emcy(n, f)) {
        d.status.last_emcy_code = e->error_code;
        d.status.last_emcy_register = e->error_register;
        d.status.last_emcy_at = hal::Clock::now();
        if (!e->is_error_reset()) ++d.status.emcy_count;
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == heartbeat_cob_id(n)) {
      if (const auto h = decode_heartbeat(n, f)) {
        if (*h == NmtState::boot_up) {
          d.booted = true;         // a boot-up is no heartbeat: the drive is not yet started
          d.rebooted |= started_;  // after the start: it lost its power state and its mapping
        } else if (started_ && (*h == NmtState::operational || d.answered_since_start)) {
          // Before the start, or a pre-operational one the drive sent before it took the start
          // (its first TPDO says it did): stale.
          d.status.heartbeat = *h;
          d.status.heartbeat_at = hal::Clock::now();
        }
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == sdo_response_cob_id(n)) {
      // SdoClient takes the response it waits for: what comes here was not asked for.
      ++(decode_sdo_response(n, f) ? d.status.unexpected_frames : d.status.malformed_frames);
    } else {
      continue;
    }
    return;
  }
  ++foreign_frames_;
}

std::string Cia402Bus::missing_feedback_text(const Drive& d) const {
  std::string text;
  const std::span<const PdoLayout> tx = d.setup.mapping.tx();
  for (std::size_t k = 0; k < tx.size(); ++k) {
    const TpdoTrack& t = d.tpdos[k];
    if (!t.owed) continue;
    const std::string cob = hex(tx[k].cob_id, 3);
    text += (text.empty() ? "" : "; ") + std::string("no answer on ") + cob + " to the last SYNC";
    if (t.frames == 0)
      text += ", and no frame on " + cob + " since start-up";
    else if (t.short_frames > 0)
      text += ": " + std::to_string(t.short_frames) + " frame(s) on " + cob + " were too short (the last had DLC " +
              std::to_string(t.short_dlc) + "), the mapping needs " + std::to_string(tx[k].dlc());
  }
  if (wire_syncs_ < syncs_) text += (text.empty() ? "" : "; ") + std::string("the last SYNC's echo did not come");
  return text.empty() ? "no answer to the last SYNC" : text;
}

std::string Cia402Bus::latency_report(std::chrono::nanoseconds loop_budget) const {
  const auto ms = [](std::chrono::nanoseconds d) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f ms", std::chrono::duration<double, std::milli>(d).count());
    return std::string(buf);
  };
  std::string report, warning;
  for (const Drive& d : drives_) {
    const std::chrono::nanoseconds l = d.status.enabling_latency_max;
    report += (report.empty() ? "" : ", ") + node_name(d.setup.node) + " " + ms(l);
    if (l > loop_budget)
      warning += "; " + node_name(d.setup.node) + " answers SYNC in up to " + ms(l) +
                 ", more than the feedback budget " + ms(loop_budget) +
                 ": its answers will be missed; raise can.feedback_budget_s above it";
    else if (l > setup_.period)
      warning += "; " + node_name(d.setup.node) + " answers SYNC in up to " + ms(l) + ", more than the period " +
                 ms(setup_.period) + ": ticks that wait for it overrun; raise control_period_s or shorten its mapping";
  }
  return "SYNC -> last TPDO while enabling, at most: " + report + warning;
}

std::string Cia402Bus::bad_input_report() const {
  std::string report;
  for (const Drive& d : drives_)
    if (const DriveStatus& s = d.status; s.malformed_frames + s.unexpected_frames + s.extra_tpdos + s.duplicate_tpdos +
                                             s.short_tpdos + s.pdo_length_exceeded + s.missed_syncs + s.late_answers >
                                         0)
      report += node_name(d.setup.node) + ": " + std::to_string(s.malformed_frames) + " malformed, " +
                std::to_string(s.unexpected_frames) + " unexpected frame(s), " + std::to_string(s.extra_tpdos) +
                " extra, " + std::to_string(s.duplicate_tpdos) + " duplicate, " + std::to_string(s.short_tpdos) +
                " short TPDO(s) (dropped), " + std::to_string(s.pdo_length_exceeded) + " longer than mapped (used), " +
                std::to_string(s.missed_syncs) + " missed SYNC(s) (held), " + std::to_string(s.late_answers) +
                " late answer(s), " + std::to_string(s.late_statuswords) + " late event-driven statusword(s); ";
  if (foreign_frames_ > 0) report += std::to_string(foreign_frames_) + " frame(s) for no drive of ours; ";
  if (socket_ && socket_->stats().rx_ignored > 0)
    report += std::to_string(socket_->stats().rx_ignored) + " record(s) that are no classic CAN frame; ";
  if (socket_ && socket_->stats().rx_dropped > 0)
    report += std::to_string(socket_->stats().rx_dropped) + " frame(s) dropped by the kernel (receive queue full); ";
  return report.empty() ? report : "bad input ignored: " + report.substr(0, report.size() - 2);
}

void Cia402Bus::dispatch_settling(const Frame& f) noexcept {
  settling_ = true;
  dispatch(f);
  settling_ = false;
}

void Cia402Bus::send_sync() noexcept {
  // The last SYNC's echo did not come by now (dropped in a full receive queue, or late): it is
  // taken as on the wire when it was sent, so that a lost echo costs at most this cycle.
  while (socket_->echoes_own() && wire_syncs_ < syncs_) sync_on_wire(last_sync_at_);
  const std::chrono::nanoseconds sent_at = CanSocket::wall_now();
  if (const std::uint8_t overflow = setup_.sync_counter_overflow.value_or(0); overflow > 0) {
    const auto next = static_cast<std::uint8_t>(sync_counter_ >= overflow ? 1 : sync_counter_ + 1);
    sync_status_ = socket_->send(encode_sync(next));
    if (sync_status_ == TxStatus::sent) sync_counter_ = next;
  } else {
    sync_status_ = socket_->send(encode_sync());
  }
  cycle_bus_error_.reset();
  if (sync_status_ != TxStatus::sent) return;  // never queued: no drive counts it, it is owed nothing
  ++syncs_;
  last_sync_at_ = sent_at;
  sync_sent_at_ = hal::Clock::now();
  syncs_sent_.fetch_add(1, std::memory_order_relaxed);
  if (keeper_) keeper_->note_sync(sync_sent_at_, sync_counter_);
  if (!socket_->echoes_own()) sync_on_wire(sent_at);
}

void Cia402Bus::sync_on_wire(std::chrono::nanoseconds at) noexcept {
  if (wire_syncs_ >= syncs_) return;  // an echo of a SYNC from before NMT start
  ++wire_syncs_;
  wire_at_ = at;
  for (Drive& d : drives_) {
    d.cycle_latency = std::chrono::nanoseconds{0};
    for (TpdoTrack& t : d.tpdos) {
      if (t.divider == 0) continue;
      t.owed_before = t.owed;  // for a frame stamped before this SYNC; older debts are forgiven
      t.kept_before = std::exchange(t.kept_owed, 0) + std::exchange(t.filled_owed, 0);
      t.owed = wire_syncs_ % t.divider == t.phase;
      t.answered = false;
      if (t.owed) ++t.due;
    }
  }
}

void Cia402Bus::reset_matching() noexcept {
  syncs_ = 0;
  wire_syncs_ = 0;
  finished_syncs_ = 0;
  for (Drive& d : drives_) {
    d.status.consecutive_missed = 0;
    d.status.missed_in_window = 0;
    std::fill(d.missed_window.begin(), d.missed_window.end(), std::uint8_t{0});
    d.window_at = 0;
    d.status.latency_last = d.status.latency_max = d.status.enabling_latency_max = std::chrono::nanoseconds{0};
    for (TpdoTrack& t : d.tpdos)
      t.owed = t.owed_before = t.answered = false, t.kept_owed = t.kept_before = t.filled_owed = 0;
  }
}

void Cia402Bus::count_sync() noexcept {
  // A SYNC the keeper sent: on the wire, it keeps the divided TPDOs' phase; its answers are
  // taken as the latest news, owed nothing else.
  ++syncs_;
  ++wire_syncs_;
  for (Drive& d : drives_)
    for (TpdoTrack& t : d.tpdos) {
      t.owed = t.owed_before = t.answered = false;
      if (t.divider > 0 && wire_syncs_ % t.divider == t.phase) ++t.due, ++t.kept_owed;
    }
}

bool Cia402Bus::complete() const noexcept {
  // No SYNC queued this tick: nothing to wait for.
  if (sync_status_ != TxStatus::sent) return true;
  return wire_syncs_ == syncs_ && std::all_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.fresh(); });
}

bool Cia402Bus::take_pending(hal::Clock::time_point deadline) noexcept {
  // A time point in the past: receive() hands out what is queued and never waits. The queue is
  // drained, complete or not (duplicates and late frames must not wait for the next tick).
  constexpr hal::Clock::time_point kNoWait{};
  while (true) {
    count_filled_syncs();  // before the frames that may answer them
    const Received rx = socket_->receive(kNoWait);
    switch (rx.status) {
      case RxStatus::frame:
      case RxStatus::error_frame: dispatch(rx); break;
      case RxStatus::timeout: return true;
      case RxStatus::failed: cycle_bus_error_ = worse(cycle_bus_error_, FaultKind::controller_overflow); return false;
    }
    // What is queued comes whatever the time: a flood would keep it going.
    if (hal::Clock::now() >= deadline) return true;
  }
}

bool await_feedback(std::span<Cia402Bus* const> buses, hal::Clock::time_point deadline) noexcept {
  assert(buses.size() <= kMaxJoints);
  std::array<bool, kMaxJoints> usable{};
  for (std::size_t b = 0; b < buses.size(); ++b) usable[b] = true;
  std::array<pollfd, kMaxJoints> wait_for{};
  while (true) {
    nfds_t waiting = 0;
    for (std::size_t b = 0; b < buses.size(); ++b) {
      Cia402Bus& bus = *buses[b];
      if (usable[b]) usable[b] = bus.take_pending(deadline);
      if (usable[b] && !bus.complete()) wait_for[waiting++] = pollfd{.fd = bus.fd(), .events = POLLIN, .revents = 0};
    }
    if (waiting == 0) return std::all_of(buses.begin(), buses.end(), [](const Cia402Bus* b) { return b->complete(); });
    // ppoll takes a relative timeout: recomputed from the monotonic clock on every pass.
    const hal::Clock::time_point now = hal::Clock::now();
    if (now >= deadline) return false;
    const timespec budget = to_timespec(deadline - now);
    if (::ppoll(wait_for.data(), waiting, &budget, nullptr) < 0 && errno != EINTR) return false;
  }
}

hal::IoStatus Cia402Bus::send_rpdos(const JointArray<std::uint16_t>& controlwords, const JointArray<double>* torque_nm,
                                    bool all) noexcept {
  hal::IoStatus worst = hal::IoStatus::ok;
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    Drive& d = drives_[j];
    d.command.controlword = controlwords[j];
    d.command.target_torque_permille =
        torque_nm ? d.units.torque_permille((*torque_nm)[j], d.setup.torque_limit_nm) : 0;
    const std::span<const PdoLayout> rx = d.setup.mapping.rx();
    for (std::size_t k = 0; k < rx.size(); ++k) {
      const Frame f = pack_pdo(rx[k], d.command);
      const bool event_driven = rx[k].transmission_type >= kTransmissionEventManufacturer;
      if (event_driven && !all && d.event_rpdo_sent[k] == f) continue;
      if (socket_->send(f) != TxStatus::sent)
        worst = hal::IoStatus::send_failed;
      else if (event_driven)
        d.event_rpdo_sent[k] = f;  // one that did not go out is sent again
    }
  }
  return worst;
}

void Cia402Bus::begin_cycle() noexcept {
  take_over_sync();
  realigning_ = false;
  send_sync();
}

std::uint64_t Cia402Bus::take_kept() noexcept {
  const SyncKeeper::Kept kept = keeper_->take();
  if (kept.syncs == 0) return 0;
  for (std::uint64_t k = 0; k < kept.syncs; ++k) count_sync();
  sync_counter_ = kept.counter;
  // A wait longer than a period lets the keeper fill a hole meanwhile: each SYNC it sends is
  // counted before the next frame is taken (it counts it before sending), so that its answers are
  // its own, not extra TPDOs, and no debt is left for the master's SYNCs' answers to pay.
  const hal::Clock::time_point until = kept.last_sent + std::max(feedback_budget(), setup_.period);
  while (!complete()) {
    const Received rx = socket_->receive(until);
    count_filled_syncs();
    if (rx.status == RxStatus::timeout || rx.status == RxStatus::failed) break;
    dispatch(rx);
  }
  return kept.syncs;
}

void Cia402Bus::count_filled_syncs() noexcept {
  if (!keeper_ || !keeper_->active()) return;
  const std::uint64_t filled = keeper_->collect();
  if (filled == 0) return;
  // On the wire after the SYNC (or the keeper's SYNCs) the master is waiting on: a drive answers
  // in order, so their answers come after those.
  const std::uint8_t overflow = setup_.sync_counter_overflow.value_or(0);
  for (std::uint64_t k = 0; k < filled; ++k) {
    ++syncs_;
    ++wire_syncs_;
    // The keeper continues the master's counter as send_sync() does: the next SYNC follows it.
    if (overflow > 0) sync_counter_ = static_cast<std::uint8_t>(sync_counter_ >= overflow ? 1 : sync_counter_ + 1);
    for (Drive& d : drives_)
      for (TpdoTrack& t : d.tpdos)
        if (t.divider > 0 && wire_syncs_ % t.divider == t.phase) ++t.due, ++t.filled_owed;
  }
}

void Cia402Bus::take_over_sync() noexcept {
  if (!keeper_) return;
  // The answers to the keeper's last SYNCs, up to a period (or the budget, if longer) after its
  // last: the first SYNC of the caller's goes out then at the latest, where the keeper's next
  // would have. They are no late answers of the run's: those counts stay as they were.
  std::array<std::uint64_t, kMaxJoints> late{};
  for (std::size_t j = 0; j < drives_.size(); ++j) late[j] = drives_[j].status.late_answers;
  if (take_kept() == 0) return;
  // A SYNC the keeper sent since take_kept() counted its last counts too, and the caller's SYNC
  // goes on from the keeper's counter (else a drive sees one counter value twice).
  const SyncKeeper::Kept more = keeper_->take();
  for (std::uint64_t k = 0; k < more.syncs; ++k) count_sync();
  sync_counter_ = more.counter;
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    Drive& d = drives_[j];
    d.status.late_answers = late[j];
    for (TpdoTrack& t : d.tpdos) t.owed = false;
    d.last_position_sample.reset();
  }
}

void Cia402Bus::settle_kept() {
  // Every answer from the enabling cycles on is taken in as the latest news, owed nothing, until
  // each synchronous TPDO has had as many answers as SYNCs it was due on (the enabling cycles'
  // late ones included), or for a bounded time (a drive that ignored the SYNCs before it was
  // operational never catches up). The keeper's SYNCs are counted as they go.
  const auto answered_all = [this] {
    return std::all_of(drives_.begin(), drives_.end(), [](const Drive& d) {
      return std::all_of(d.tpdos.begin(), d.tpdos.end(), [](const TpdoTrack& t) { return t.answers >= t.due; });
    });
  };
  settling_ = true;
  for (Drive& d : drives_)
    for (TpdoTrack& t : d.tpdos) t.owed = false;
  const auto settled = hal::Clock::now() +
                       std::max<std::chrono::nanoseconds>(4 * std::max(feedback_budget(), setup_.period), kMaxSettle);
  const auto count_kept = [this] {
    for (std::uint64_t k = keeper_->collect(); k > 0; --k) count_sync();
  };
  count_kept();
  while (!answered_all()) {
    const Received rx = socket_->receive(std::min(settled, hal::Clock::now() + setup_.period));
    count_kept();  // a SYNC is counted before its answers are taken
    if (rx.status == RxStatus::frame)
      dispatch(rx.frame);
    else if (rx.status == RxStatus::error_frame)
      bus_errors_ = merge(bus_errors_, rx.error);
    else if (rx.status == RxStatus::failed || hal::Clock::now() >= settled)
      break;
  }
  for (Drive& d : drives_)
    for (TpdoTrack& t : d.tpdos) t.owed = false;
  settling_ = false;
}

hal::IoStatus Cia402Bus::read(hal::Clock::time_point deadline, JointArray<hal::JointFeedback>& feedback) noexcept {
  // The budget is the time after the cycle's SYNC: a hand-over's wait before it does not use it up.
  const hal::Clock::time_point entered = hal::Clock::now();
  take_over_sync();
  deadline += hal::Clock::now() - entered;
  // SYNC first, whatever the last one is still owed: its period on the bus is the loop's.
  begin_cycle();
  Cia402Bus* const self = this;
  await_feedback({&self, 1}, deadline);
  return finish_cycle(feedback);
}

hal::IoStatus Cia402Bus::finish_cycle(JointArray<hal::JointFeedback>& feedback) noexcept {
  const hal::Clock::time_point now = hal::Clock::now();
  const auto heartbeat_timeout = kHeartbeatConsumerFactor * std::chrono::milliseconds(setup_.heartbeat_producer_ms);
  hal::IoStatus worst = hal::IoStatus::ok;
  auto note = [&](hal::IoStatus s, FaultKind kind, std::size_t joint) {
    if (s <= worst) return;
    worst = s;
    io_fault_ = {kind, static_cast<std::uint32_t>(joint)};
  };
  const bool sync_sent = sync_status_ == TxStatus::sent;
  if (!sync_sent) note(hal::IoStatus::send_failed, FaultKind::tx_queue_full, 0);
  const bool on_wire = sync_sent && wire_syncs_ == syncs_;
  const std::chrono::nanoseconds wall_now = CanSocket::wall_now();
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    Drive& d = drives_[j];
    // An event-driven statusword that stopped coming is late feedback, like a missed answer.
    const bool statusword_late = sync_sent && d.statusword_late(wall_now, syncs_, setup_.period);
    if (statusword_late) ++d.status.late_statuswords;
    d.feedback.fresh = on_wire && d.fresh() && !statusword_late;
    feedback[j] = d.feedback;
    // A SYNC never queued is no miss: the drive had nothing to answer.
    if (sync_sent && count_miss(d, !d.feedback.fresh)) note(hal::IoStatus::drive_fault, FaultKind::feedback_lost, j);
    const PowerState s = d.status.power_state;
    if (d.rebooted)
      note(hal::IoStatus::drive_fault, FaultKind::drive_rebooted, j);
    else if (s == PowerState::fault || s == PowerState::fault_reaction_active)
      note(hal::IoStatus::drive_fault, FaultKind::drive_fault, j);
    else if (s != PowerState::operation_enabled)
      note(hal::IoStatus::drive_fault, FaultKind::drive_left_operation, j);
    else if (d.setup.follows_command_bit && !(d.status.statusword & kStatuswordFollowsCommand))
      note(hal::IoStatus::drive_fault, FaultKind::drive_not_following, j);
    else if (d.status.heartbeat && *d.status.heartbeat != NmtState::operational)
      note(hal::IoStatus::drive_fault, FaultKind::heartbeat_lost, j);
    else if (setup_.heartbeat_producer_ms > 0 && now - d.status.heartbeat_at > heartbeat_timeout)
      note(hal::IoStatus::drive_fault, FaultKind::heartbeat_lost, j);
  }
  if (cycle_bus_error_) note(hal::IoStatus::bus_error, *cycle_bus_error_, 0);
  rx_drops_.tick(socket_->stats().rx_dropped);
  finished_syncs_ = syncs_;
  return worst;
}

bool Cia402Bus::count_miss(Drive& d, bool missed) noexcept {
  DriveStatus& s = d.status;
  std::uint8_t& slot = d.missed_window[d.window_at];
  s.missed_in_window = s.missed_in_window - slot + (missed ? 1u : 0u);
  slot = missed ? 1 : 0;
  d.window_at = (d.window_at + 1) % d.missed_window.size();
  if (!missed) {
    s.consecutive_missed = 0;
    s.latency_last = d.cycle_latency;
    s.latency_max = std::max(s.latency_max, d.cycle_latency);
    return false;
  }
  ++s.missed_syncs;
  ++s.consecutive_missed;
  return s.consecutive_missed >= setup_.max_missed_syncs || s.missed_in_window > setup_.max_missed_in_window;
}

hal::IoStatus Cia402Bus::write(const JointArray<double>& torque_nm) noexcept {
  if (keeper_) keeper_->release();  // the loop commands the drives: it alone sends SYNC now
  JointArray<std::uint16_t> controlwords(drives_.size());
  const std::uint16_t word = !halt_                                 ? cw::kEnableOperation
                             : *halt_ == hal::DriveStop::quick_stop ? cw::kQuickStop
                                                                    : cw::kDisableVoltage;
  for (std::uint16_t& c : controlwords) c = word;
  const hal::IoStatus s = send_rpdos(controlwords, halt_ ? nullptr : &torque_nm, std::exchange(events_owed_, false));
  if (s != hal::IoStatus::ok) io_fault_ = {FaultKind::tx_queue_full, 0};
  return s;
}

void Cia402Bus::halt(hal::DriveStop stop) noexcept {
  // The drives stop on their own now: the master's heartbeat no longer waits for ticks.
  if (heartbeat_) heartbeat_->follow(nullptr);
  halt_ = stop;
  events_owed_ = true;  // the stop goes out on every RPDO, changed or not
  write(JointArray<double>(drives_.size()));
  // The loop's ticks may end here: SYNC goes on until the stopping cycles take over.
  if (keeper_) keeper_->refill(sync_sent_at_);
}

void Cia402Bus::send_nmt(NmtCommand command, NodeId node) {
  if (socket_->send(encode_nmt(command, node)) != TxStatus::sent)
    throw CanError("cannot send NMT to " + node_name(node) + " on " + socket_->name() +
                   ": transmit queue full (is the bus connected and terminated?)");
}

void Cia402Bus::send_nmt(NmtCommand command) {
  for (const Drive& d : drives_) send_nmt(command, d.setup.node);
}

std::string Cia402Bus::missing_boot_ups() const {
  std::string missing;
  for (const Drive& d : drives_)
    if (!d.booted) missing += (missing.empty() ? "" : ", ") + std::to_string(d.setup.node.value());
  return missing;
}

bool Cia402Bus::await_boot_up() {
  const auto deadline = hal::Clock::now() + setup_.boot_timeout;
  while (!missing_boot_ups().empty()) {
    const Received rx = socket_->receive(deadline);
    if (rx.status == RxStatus::frame) dispatch(rx.frame);
    if (rx.status == RxStatus::timeout || rx.status == RxStatus::failed) return false;
  }
  return true;
}

void Cia402Bus::set_up_drive(Drive& d) {
  SdoClient sdo(
      *socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch(f); }, setup_.sdo_retries);
  CommissioningSettings settings;
  settings.period = setup_.period;
  settings.mode_switch_timeout = setup_.mode_switch_timeout;
  settings.master_node = setup_.master_node;
  settings.consumer_time_ms = setup_.master_heartbeat.count() > 0 ? setup_.drive_consumer_time_ms : std::uint16_t{0};
  settings.heartbeat_producer_ms = setup_.heartbeat_producer_ms;
  settings.sync_counter_overflow = setup_.sync_counter_overflow;
  const CommissionedDrive c = commission_drive(sdo, d.setup, settings);
  d.units = c.units;
  d.device_name = c.device_name;
  d.status.statusword = c.statusword;
  setup_report_ += (setup_report_.empty() ? "" : "; ") + c.report;
}

DriveReadBack Cia402Bus::read_back(std::size_t joint) {
  SdoClient sdo(
      *socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch(f); }, setup_.sdo_retries);
  return can::read_back(sdo, drives_[joint].setup);
}

void Cia402Bus::configure() {
  const bool adopted = socket_.has_value();
  if (!adopted) open_socket();
  // jointd's heartbeat runs before any drive is told to watch it (0x1016), and as long as the bus.
  if (setup_.master_heartbeat.count() > 0 && !heartbeat_) {
    CanSocket hb = adopted ? socket_->duplicate(socket_->name() + " (heartbeat)")
                           : CanSocket::open(setup_.interface, std::span<const std::uint16_t>{});
    heartbeat_.emplace(std::move(hb), setup_.master_node, setup_.master_heartbeat);
  }
  // A drive still enabled by a crashed run must not keep its torque: disable it before anything
  // else. One that refuses may hold its power state over a reset communication: reset the node.
  bool reset_node = false;
  {
    // No retries: a drive that does not answer here is expected (not booted, NMT stopped).
    SdoClient sdo(*socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch(f); });
    for (const Drive& d : drives_) reset_node |= safe_start(sdo, d.setup.node) == SafeStart::refused;
  }
  for (Drive& d : drives_) d.booted = false;
  send_nmt(reset_node ? NmtCommand::reset_node : NmtCommand::reset_communication);
  if (!await_boot_up()) {
    // A drive in a state that ignores reset communication: reset the node, once.
    for (const Drive& d : drives_)
      if (!d.booted) send_nmt(NmtCommand::reset_node, d.setup.node);
    if (!await_boot_up())
      throw CanError("no boot-up from node(s) " + missing_boot_ups() + " on " + socket_->name() + " within " +
                     seconds_text(setup_.boot_timeout) +
                     " after NMT reset communication and reset node: is the drive powered, on this bus, at that "
                     "node-ID, and at the same bitrate?");
  }
  setup_report_.clear();
  for (Drive& d : drives_) set_up_drive(d);
}

template <typename Step, typename Done>
void Cia402Bus::cycle_until(Step step, Done done, const std::string& goal) {
  cycle_until(step, done, goal, setup_.state_timeout);
}

template <typename Step, typename Done>
void Cia402Bus::cycle_until(Step step, Done done, const std::string& goal, std::chrono::nanoseconds state_timeout) {
  std::vector<PowerState> last(drives_.size(), PowerState::unknown);
  std::vector<hal::Clock::time_point> since(drives_.size(), hal::Clock::now());
  JointArray<std::uint16_t> controlwords(drives_.size());
  auto next = hal::Clock::now();
  // Each state has state_timeout, restarted when it changes; a drive whose state keeps changing
  // (an enable input that bounces) would restart it for ever: the whole transition, at most the
  // five steps from fault to operation enabled and the wait for bit 12, has a bound too.
  const auto give_up = next + kMaxTransitionSteps * state_timeout;
  while (true) {
    // Not real-time: each cycle waits out its answers, so whatever is still owed now is given up
    // and the counts start again from this SYNC (see "Matching answers to SYNCs").
    for (Drive& d : drives_)
      for (TpdoTrack& t : d.tpdos) t.owed = false;
    realigning_ = true;
    send_sync();
    Cia402Bus* const self = this;
    await_feedback({&self, 1}, std::max(next + setup_.period, hal::Clock::now() + feedback_budget()));
    const auto now = hal::Clock::now();
    bool all_done = true;
    for (std::size_t j = 0; j < drives_.size(); ++j) {
      Drive& d = drives_[j];
      if (d.status.power_state != last[j]) {
        last[j] = d.status.power_state;
        since[j] = now;
      }
      controlwords[j] = step(d, now - since[j]);
      if (done(d)) continue;
      all_done = false;
      if (now > give_up) {
        throw CanError(node_name(d.setup.node) + " did not reach " + goal + " within " +
                       seconds_text(kMaxTransitionSteps * state_timeout) + ": its power state keeps changing (last '" +
                       std::string(cia402::to_string(d.status.power_state)) + "', statusword " +
                       hex(d.status.statusword, 4) + ", sending controlword " + hex(controlwords[j], 2) +
                       "): check its enable inputs and its fault log");
      }
      if (now - since[j] > state_timeout) {
        // A statusword that no TPDO renewed for kStaleSyncs SYNCs is no state of the drive's.
        const bool silent = !d.answered_since_start || syncs_ - d.last_tpdo_sync > kStaleSyncs;
        const bool missing = !silent && !d.fresh();
        const bool not_following = !silent && !missing && d.status.power_state == PowerState::operation_enabled &&
                                   d.setup.follows_command_bit && !(d.status.statusword & kStatuswordFollowsCommand);
        throw CanError(
            node_name(d.setup.node) + " did not reach " + goal + ": " +
            (silent    ? silence_text(d)
             : missing ? "its feedback is missing (" + missing_feedback_text(d) + "); its last statusword " +
                             hex(d.status.statusword, 4) + " ('" +
                             std::string(cia402::to_string(d.status.power_state)) + "') is stale"
                       : "stuck in '" + std::string(cia402::to_string(d.status.power_state)) + "' (statusword " +
                             hex(d.status.statusword, 4) + ") for " + seconds_text(state_timeout) +
                             ", sending controlword " + hex(controlwords[j], 2)) +
            (not_following ? "; statusword bit 12 (drive follows the command value) stays clear: the drive ignores "
                             "the target torque (check its enable inputs and mode; a drive that never sets the bit "
                             "needs follows_command_bit: false)"
                           : "") +
            (d.status.last_emcy_code && !silent ? "; last EMCY " + hex(d.status.last_emcy_code, 4) + " (" +
                                                      std::string(emcy_text(d.status.last_emcy_code)) + ")"
                                                : ""));
      }
    }
    if (all_done) {
      realigning_ = false;
      return;
    }
    send_rpdos(controlwords, nullptr, /*all=*/true);  // not real-time: a lost frame is sent again
    next += setup_.period;
    std::this_thread::sleep_until(std::chrono::steady_clock::now() + (next - hal::Clock::now()));
  }
}

std::string Cia402Bus::silence_text(const Drive& d) const {
  std::string t = "missing feedback: ";
  if (!d.answered_since_start)
    t += "no TPDO from it in " + std::to_string(syncs_) + " SYNC(s) since NMT start";
  else
    t += "no TPDO from it for " + std::to_string(syncs_ - d.last_tpdo_sync) +
         " SYNC(s); the last statusword, that old, was " + hex(d.status.statusword, 4) + " ('" +
         std::string(cia402::to_string(d.status.power_state)) + "')";
  t += " (" + missing_feedback_text(d) + ")";
  if (d.status.heartbeat)
    t += "; its heartbeat says " + nmt_state_text(*d.status.heartbeat);
  else if (setup_.heartbeat_producer_ms == 0)
    t += "; its NMT state is unknown (no heartbeat asked for: can.heartbeat_producer_ms is 0)";
  else
    t += "; no heartbeat from it since NMT start";
  if (d.status.last_emcy_code)
    t +=
        "; last EMCY " + hex(d.status.last_emcy_code, 4) + " (" + std::string(emcy_text(d.status.last_emcy_code)) + ")";
  return t + ": did it leave operational (a SYNC or heartbeat watchdog of its own)?";
}

std::string Cia402Bus::nmt_change_text(const Drive& d) const {
  const std::string last_emcy = d.status.last_emcy_code ? " (last EMCY " + hex(d.status.last_emcy_code, 4) + " " +
                                                              std::string(emcy_text(d.status.last_emcy_code)) + ")"
                                                        : "";
  if (d.rebooted) return node_name(d.setup.node) + " rebooted: a boot-up during the run" + last_emcy;
  if (d.status.heartbeat && *d.status.heartbeat != NmtState::operational)
    return node_name(d.setup.node) + " went " + nmt_state_text(*d.status.heartbeat) + last_emcy;
  return "";
}

void Cia402Bus::drain_queue() noexcept {
  // A time point in the past: receive() hands out what is queued and never waits. Bounded: a
  // flood cannot hold it.
  constexpr hal::Clock::time_point kNoWait{};
  constexpr int kMaxRecords = 4096;
  for (int k = 0; k < kMaxRecords; ++k) {
    const Received rx = socket_->receive(kNoWait);
    if (rx.status == RxStatus::frame)
      dispatch_settling(rx.frame);
    else if (rx.status == RxStatus::error_frame)
      bus_errors_ = merge(bus_errors_, rx.error);
    else
      return;
  }
}

void Cia402Bus::write_watches(bool armed) {
  SdoClient sdo(
      *socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch_settling(f); }, setup_.sdo_retries);
  const std::uint32_t entry =
      static_cast<std::uint32_t>(setup_.master_node.value()) << 16 | setup_.drive_consumer_time_ms;
  const auto period_us =
      static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::microseconds>(setup_.period).count());
  for (const Drive& d : drives_) {
    sdo.write(d.setup.node, cia301::kConsumerHeartbeat1, SdoData::of(armed ? entry : 0u));
    // A drive that watches SYNC (CANopenNode's consumer times out at 1.5 × 0x1006, in
    // pre-operational too) would log EMCY 0x8100 once jointd stops sending it: 0x1006 = 0 turns
    // that watch off. Optional: a drive without the object, or with it read-only, has no such watch
    // to clear (or keeps its own).
    try {
      sdo.write(d.setup.node, cia301::kCommunicationCyclePeriod, SdoData::of(armed ? period_us : 0u));
    } catch (const SdoAbortError&) {
    }
  }
  consumers_cleared_ = !armed;
}

void Cia402Bus::await_rest() {
  const hal::EnableGuard& guard = setup_.enable_guard;
  if (guard.max_velocity_rad_s <= 0.0) return;
  // Fresh cycles in a row per drive: two give a velocity estimated from the position its pair.
  std::vector<int> fresh(drives_.size(), 0);
  const auto index = [this](const Drive& d) { return static_cast<std::size_t>(&d - drives_.data()); };
  const auto at_rest = [&](const Drive& d) {
    return fresh[index(d)] >= 2 && std::abs(d.feedback.state.velocity_rad_s) <= guard.max_velocity_rad_s;
  };
  const auto give_up = hal::Clock::now() + guard.wait;
  cycle_until([](const Drive&, std::chrono::nanoseconds) { return cw::kSwitchOn; },
              [&](const Drive& d) {
                int& n = fresh[index(d)];
                n = d.fresh() ? n + 1 : 0;
                return at_rest(d) || hal::Clock::now() >= give_up;
              },
              "rest before 'operation enabled'", guard.wait + setup_.state_timeout);
  for (const Drive& d : drives_) {
    if (at_rest(d)) continue;
    char velocity[32];
    std::snprintf(velocity, sizeof velocity, "%.3g rad/s", d.feedback.state.velocity_rad_s);
    throw hal::EnableRefused(
        node_name(d.setup.node) + " not enabled: " +
        (fresh[index(d)] >= 2 ? "its joint still moves at " + std::string(velocity)
                              : std::string("no fresh velocity from it (missing feedback)")) +
        " after " + seconds_text(guard.wait) + " in 'switched on' (at most " +
        std::to_string(guard.max_velocity_rad_s) +
        " rad/s, faults.max_enable_velocity_rad_s): a moving joint is never enabled; bring it to rest");
  }
}

void Cia402Bus::start_nodes() {
  send_nmt(NmtCommand::start);
  started_ = true;
  halt_.reset();
  // The drives count SYNCs (for transmission types n > 1) from NMT start; so does the master.
  reset_matching();
  sync_counter_ = 0;
  // Only a heartbeat sent after the start may count (CiA 301 does not make a drive send one at
  // once on the change). The consumer time runs from the start.
  for (Drive& d : drives_) {
    d.status.heartbeat.reset();
    d.status.heartbeat_at = hal::Clock::now();
    // An event-driven statusword's age runs from the start (its SDO read came before).
    for (TpdoTrack& t : d.tpdos)
      t.owed = false, t.due = 0, t.answers = 0, t.phase = 0, t.came_at = CanSocket::wall_now(), t.came_at_sync = 0;
    d.last_position_sample.reset();
    d.fault_seen = false;
    d.rebooted = false;
    d.answered_since_start = false;
    d.last_tpdo_sync = 0;
  }
  if (heartbeat_) heartbeat_->follow(&syncs_sent_);
}

void Cia402Bus::observe_disabled(std::chrono::nanoseconds duration) {
  drain_queue();
  start_nodes();
  const auto end = hal::Clock::now() + duration;
  cycle_until([](const Drive&, std::chrono::nanoseconds) { return cw::kDisableVoltage; },
              [end](const Drive& d) {
                return hal::Clock::now() >= end && d.fresh() && d.status.power_state == PowerState::switch_on_disabled;
              },
              "'switch on disabled' with fresh feedback", duration + setup_.state_timeout);
}

void Cia402Bus::activate() {
  if (!keeper_)
    keeper_.emplace(socket_->duplicate(socket_->name() + " (SYNC keeper)"), setup_.period,
                    setup_.sync_counter_overflow.value_or(0), syncs_sent_);
  keeper_->stop();
  // Heartbeats and boot-ups queued before the start (pre-operational, since configure() or the
  // last stop) count for nothing: started_ is still false here.
  drain_queue();
  if (consumers_cleared_) {
    if (setup_.nmt_on_stop == NmtOnStop::stop) send_nmt(NmtCommand::enter_pre_operational);  // stopped: no SDO
    write_watches(true);
  }
  start_nodes();
  const std::string goal = "'operation enabled'";
  // Up to switched on (one that is enabled already goes back there): not yet enabled.
  cycle_until(
      [this](const Drive& d, std::chrono::nanoseconds in_state) {
        const PowerState s = d.status.power_state;
        if (s == PowerState::switched_on || s == PowerState::operation_enabled) return cw::kSwitchOn;
        // Fault reset acts on a rising edge of bit 7: 0x00 first, then 0x80, once per timeout.
        return enable_step(s, in_state > setup_.period * 2);
      },
      [](const Drive& d) { return d.fresh() && d.status.power_state == PowerState::switched_on; }, goal);
  await_rest();
  cycle_until(
      [this](const Drive& d, std::chrono::nanoseconds in_state) {
        return enable_step(d.status.power_state, in_state > setup_.period * 2);
      },
      // In control means in control: operation enabled, and (where the drive says so) following.
      [](const Drive& d) {
        return d.fresh() && d.status.power_state == PowerState::operation_enabled &&
               (!d.setup.follows_command_bit || (d.status.statusword & kStatuswordFollowsCommand));
      },
      goal);
  // The fault history starts now: a fault the enable sequence reset is not this run's.
  for (Drive& d : drives_) d.fault_seen = false;
  events_owed_ = true;
  // SYNC goes on, a period after the last enabling cycle's, until the first read() takes it over.
  keeper_->keep(sync_sent_at_ + setup_.period, sync_counter_);
  settle_kept();
}

std::string Cia402Bus::error_report(const Drive& d) {
  const NodeId n = d.setup.node;
  std::string r = node_name(n) + ": ";
  const std::size_t nothing_read = r.size();
  try {
    SdoClient sdo(*socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch_settling(f); });
    r += "error register (0x1001) " + hex(sdo.read_as<std::uint8_t>(n, kErrorRegister), 2);
    const auto count = sdo.read_as<std::uint8_t>(n, {kPredefinedErrorField, 0});
    r += ", error history (0x1003) " + std::to_string(count) + " entr" + (count == 1 ? "y" : "ies");
    for (std::uint8_t i = 1; i <= std::min(count, kMaxErrorHistory); ++i) {
      const auto entry = sdo.read_as<std::uint32_t>(n, {kPredefinedErrorField, i});
      const auto code = static_cast<std::uint16_t>(entry & 0xFFFF);  // high 16 bits: manufacturer's
      r += (i == 1 ? ": " : ", ") + hex(entry, 8) + " (" + std::string(emcy_text(code)) + ")";
    }
  } catch (const CanError& e) {
    r += std::string(r.size() == nothing_read ? "error register and history" : ", the rest") + " not read: " + e.what();
  }
  return r;
}

void Cia402Bus::deactivate() noexcept {
  if (!socket_ || !started_) return;
  started_ = false;
  // Through the SDOs below up to the NMT command: the master's heartbeat no longer waits for ticks.
  if (heartbeat_) heartbeat_->follow(nullptr);
  const bool quick = halt_ == hal::DriveStop::quick_stop;
  std::string report;
  try {
    if (keeper_) {
      keeper_->stop();  // the stopping cycles send SYNC
      take_kept();      // the SYNCs it sent since the halt, and their answers: no duplicates
    }
    bool confirmed = false;
    try {
      cycle_until(
          [quick](const Drive&, std::chrono::nanoseconds) { return quick ? cw::kQuickStop : cw::kDisableVoltage; },
          [quick](const Drive& d) {
            const PowerState s = d.status.power_state;
            return s == PowerState::switch_on_disabled || s == PowerState::fault ||
                   (quick && s == PowerState::quick_stop_active);
          },
          quick ? "'quick stop active'" : "'switch on disabled'");
      // A quick stop ends in quick stop active with 0x605A = 5..8, the drive still powered:
      // transition 12 (disable voltage) ends every stop in switch on disabled.
      if (quick)
        cycle_until([](const Drive&, std::chrono::nanoseconds) { return cw::kDisableVoltage; },
                    [](const Drive& d) {
                      const PowerState s = d.status.power_state;
                      return s == PowerState::switch_on_disabled || s == PowerState::fault;
                    },
                    "'switch on disabled' after the quick stop");
      confirmed = true;
    } catch (const CanError& e) {
      report += std::string("stopping not confirmed: ") + e.what() + "; ";
    }
    // SYNC goes on through the SDOs up to the NMT command: a drive that watches it stays quiet.
    for (Drive& d : drives_)
      for (TpdoTrack& t : d.tpdos) t.owed = false;
    if (keeper_) keeper_->keep(sync_sent_at_ + setup_.period, sync_counter_);
    for (const Drive& d : drives_) {
      report += node_name(d.setup.node) + ": " + std::string(cia402::to_string(d.status.power_state));
      if (const std::string change = nmt_change_text(d); !change.empty()) report += " (" + change + ")";
      if (d.status.emcy_count > 0)
        report += ", " + std::to_string(d.status.emcy_count) + " EMCY(s), last " + hex(d.status.last_emcy_code, 4) +
                  " (" + std::string(emcy_text(d.status.last_emcy_code)) + ", error register " +
                  hex(d.status.last_emcy_register, 2) + ")";
      if (d.status.warnings > 0) report += ", " + std::to_string(d.status.warnings) + " warning(s) (statusword bit 7)";
      report += "; ";
    }
    // Before the NMT command: a stopped drive answers no SDO.
    for (const Drive& d : drives_)
      if (d.fault_seen || d.status.power_state == PowerState::fault) report += error_report(d) + "; ";
    // Disabled: nothing armed is left behind (an armed consumer would log EMCY 0x8130 once jointd's
    // heartbeat stops). Not when the stop was not confirmed or the bus went off: the SDOs would
    // only time out.
    const bool consumers_armed = setup_.master_heartbeat.count() > 0 && setup_.drive_consumer_time_ms > 0;
    if (consumers_armed && confirmed && !bus_errors_.bus_off) {
      try {
        write_watches(false);
        report += "heartbeat consumers (0x1016:01) and SYNC periods (0x1006) cleared; ";
      } catch (const CanError& e) {
        report +=
            std::string("heartbeat consumers (0x1016:01) and SYNC periods (0x1006) not cleared: ") + e.what() + "; ";
      }
    }
    if (keeper_) keeper_->stop();
    if (setup_.nmt_on_stop == NmtOnStop::pre_operational) send_nmt(NmtCommand::enter_pre_operational);
    if (setup_.nmt_on_stop == NmtOnStop::stop) send_nmt(NmtCommand::stop);
    if (keeper_) report += "largest SYNC gap outside the loop " + seconds_text(keeper_->largest_gap()) + "; ";
    if (confirmed)
      report += "zero torque, " +
                std::string(quick ? "quick stop confirmed, then disable voltage" : "disable voltage confirmed");
    else
      report = report.substr(0, report.size() - 2);
  } catch (const std::exception& e) {
    report += std::string("stopping not confirmed: ") + e.what();
  }
  if (const std::string bad = bad_input_report(); !bad.empty()) report += "; " + bad;
  stop_report_ = report;
}

hal::DriveState Cia402Bus::drive_state(std::size_t joint) const noexcept {
  const Drive& d = drives_[joint];
  const DriveStatus& st = d.status;
  hal::DriveState s;
  s.node = d.setup.node.value();
  s.statusword = st.statusword;
  s.mode_display = st.mode_display;
  s.error_register = st.last_emcy_register;
  s.last_emcy_code = st.last_emcy_code;
  s.last_emcy_at_ns = st.last_emcy_at == hal::Clock::time_point{} ? 0 : st.last_emcy_at.time_since_epoch().count();
  s.emcys = st.emcy_count;
  s.warnings = st.warnings;
  s.missed_answers = st.missed_syncs;
  s.late_answers = st.late_answers;
  s.duplicate_tpdos = st.duplicate_tpdos;
  s.long_tpdos = st.pdo_length_exceeded;
  s.short_tpdos = st.short_tpdos;
  s.malformed_frames = st.malformed_frames;
  s.rx_dropped = rx_dropped();
  s.enabling_latency_max_ns = st.enabling_latency_max.count();
  s.latency_last_ns = st.latency_last.count();
  s.latency_max_ns = st.latency_max.count();
  return s;
}

void Cia402Bus::drive_states(std::span<hal::DriveState> out) const noexcept {
  for (std::size_t j = 0; j < drives_.size() && j < out.size(); ++j) out[j] = drive_state(j);
}

}  // namespace jointd::can
