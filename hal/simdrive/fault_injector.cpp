#include "hal/simdrive/fault_injector.hpp"

#include <cmath>
#include <utility>

namespace jointd::simdrive {

FaultInjector::FaultInjector(FaultPlan plan, PlantClock clock, double period_s)
    : plan_(std::move(plan)), clock_(clock), period_s_(period_s) {
  for (const auto& f : plan_.drive_faults) drive_faults_.push_back(timed(f.at_s, 1));
  for (const double at_s : plan_.go_silent_at_s) silences_.push_back(timed(at_s, 1));
  for (const double at_s : plan_.reboot_at_s) reboots_.push_back(timed(at_s, 1));
  for (const auto& m : plan_.malformed) malformed_.push_back(timed(m.at_s, m.count));
  for (const auto& w : plan_.warnings) warnings_.push_back(timed(w.at_s, 1));
  for (const auto& l : plan_.late_answers) late_answers_.push_back(timed(l.at_s, 1));
}

FaultInjector::Timed FaultInjector::timed(double at_s, int count) const noexcept {
  // The tolerance keeps 4.001 s at 1 ms on SYNC 4001 although 4.001 / 0.001 is 4001.0000000000005.
  const double ticks = std::ceil(at_s / period_s_ - 1e-9);
  return {.at_s = at_s, .at_sync = static_cast<std::int64_t>(ticks), .remaining = count};
}

void FaultInjector::on_nmt_start(Time now) noexcept {
  if (!started_at_) started_at_ = now;
}

bool FaultInjector::fire(Timed& t, std::optional<std::int64_t> sync_index, Time now) noexcept {
  if (t.remaining == 0 || !started_at_) return false;
  const bool due =
      sync_index ? *sync_index >= t.at_sync : std::chrono::duration<double>(now - *started_at_).count() >= t.at_s;
  if (due) --t.remaining;
  return due;
}

FaultInjector::Due FaultInjector::due(std::optional<std::int64_t> sync_index, Time now) noexcept {
  Due d;
  for (std::size_t i = 0; i < drive_faults_.size() && !d.drive_fault; ++i) {
    if (fire(drive_faults_[i], sync_index, now)) d.drive_fault = plan_.drive_faults[i].error_code;
  }
  for (std::size_t i = 0; i < warnings_.size() && !d.warning; ++i) {
    if (fire(warnings_[i], sync_index, now)) d.warning = plan_.warnings[i].error_code;
  }
  for (Timed& s : silences_) d.go_silent = fire(s, sync_index, now) || d.go_silent;
  for (Timed& r : reboots_) d.reboot = fire(r, sync_index, now) || d.reboot;
  return d;
}

FaultInjector::SyncDue FaultInjector::at_sync(Time now) noexcept {
  if (!started_at_) return {};
  // Lockstep counts SYNCs; realtime looks at the clock, also for the malformed frames.
  const std::optional<std::int64_t> index =
      clock_ == PlantClock::lockstep ? std::optional(syncs_since_start_) : std::nullopt;
  ++syncs_since_start_;
  SyncDue d;
  static_cast<Due&>(d) = due(index, now);
  for (std::size_t i = 0; i < malformed_.size(); ++i) {
    if (!fire(malformed_[i], index, now)) continue;
    switch (plan_.malformed[i].frame) {
      case MalformedFrame::tpdo1_wrong_dlc: d.tpdo1_wrong_dlc = true; break;
      case MalformedFrame::unsolicited_sdo_response: d.unsolicited_sdo_response = true; break;
      case MalformedFrame::foreign_node_tpdo1: d.foreign_node_tpdo1 = true; break;
      case MalformedFrame::no_answer: d.no_answer = true; break;
    }
  }
  for (std::size_t i = 0; i < late_answers_.size() && !d.answer_delay_s; ++i) {
    if (fire(late_answers_[i], index, now)) d.answer_delay_s = plan_.late_answers[i].delay_s;
  }
  return d;
}

FaultInjector::Due FaultInjector::at_time(Time now) noexcept {
  if (clock_ == PlantClock::lockstep) return {};
  return due(std::nullopt, now);
}

std::optional<FaultInjector::Time> FaultInjector::next_deadline() const noexcept {
  if (clock_ == PlantClock::lockstep || !started_at_) return std::nullopt;
  std::optional<double> next_s;
  for (const auto* list : {&drive_faults_, &warnings_, &silences_, &reboots_}) {
    for (const Timed& t : *list) {
      if (t.remaining > 0 && (!next_s || t.at_s < *next_s)) next_s = t.at_s;
    }
  }
  if (!next_s) return std::nullopt;
  // Rounded up: a deadline a nanosecond early would find the fault not yet due.
  return *started_at_ + std::chrono::ceil<Time::duration>(std::chrono::duration<double>(*next_s));
}

bool FaultInjector::drop_boot_up() noexcept {
  if (boot_ups_dropped_ >= plan_.boot_ups_to_drop) return false;
  ++boot_ups_dropped_;
  return true;
}

std::optional<can::SdoAbortCode> FaultInjector::sdo_abort_for(can::ObjectAddress object) const noexcept {
  for (const auto& a : plan_.sdo_aborts) {
    if (a.object == object) return a.code;
  }
  return std::nullopt;
}

std::optional<can::SdoAbortCode> FaultInjector::mapping_abort_for(std::uint32_t entry) const noexcept {
  const can::ObjectAddress object{static_cast<std::uint16_t>(entry >> 16), static_cast<std::uint8_t>(entry >> 8)};
  for (const FaultPlan::RefusedMapping& r : plan_.refused_mappings) {
    if (r.object == object) return r.code;
  }
  return std::nullopt;
}

}  // namespace jointd::simdrive
