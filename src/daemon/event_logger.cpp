#include "daemon/event_logger.hpp"

#include <spdlog/spdlog.h>

namespace jointd {

void EventLogger::operator()(const LoopEvent& e) {
  switch (e.kind) {
    case LoopEventKind::started: spdlog::info("control loop running"); break;
    case LoopEventKind::overrun: overrun(e); break;
    case LoopEventKind::io_status_changed:
      spdlog::warn("tick {}: bus I/O is now '{}'", e.tick, hal::to_string(static_cast<hal::IoStatus>(e.value)));
      break;
    case LoopEventKind::overrun_fault:
      spdlog::error("tick {}: overrun policy tripped ({})", e.tick, to_string(static_cast<OverrunFault>(e.value)));
      break;
    case LoopEventKind::fault: {
      const auto kind = static_cast<FaultKind>(e.value);
      std::string joint = e.joint < names_.size() ? names_[e.joint] : std::to_string(e.joint);
      if (e.joint < locations_.size() && !locations_[e.joint].empty()) joint += " (" + locations_[e.joint] + ")";
      if (exit_code(kind) == kExitOk)
        spdlog::info("tick {}: {}: {}", e.tick, to_string(kind), to_string(faults_.reaction(kind)));
      else
        spdlog::error("tick {}: fault {} on joint {}: {}", e.tick, to_string(kind), joint,
                      to_string(faults_.reaction(kind)));
      break;
    }
    case LoopEventKind::stop_escalated: {
      const std::string joint = e.joint < names_.size() ? names_[e.joint] : std::to_string(e.joint);
      spdlog::error(
          "tick {}: joint {} cannot come to rest inside its soft limits at the allowed deceleration: "
          "{}'s controlled stop is a quick stop instead",
          e.tick, joint, to_string(static_cast<FaultKind>(e.value)));
      break;
    }
    case LoopEventKind::halted:
      spdlog::info(
          "tick {}: drives halted ({})", e.tick,
          static_cast<hal::DriveStop>(e.value) == hal::DriveStop::quick_stop ? "quick stop" : "disable voltage");
      break;
  }
}

void EventLogger::overrun(const LoopEvent& e) {
  ++pending_;
  missed_ += e.value;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  if (pending_ == 1)
    spdlog::warn("tick {} overran: {} period(s) skipped", e.tick, e.value);
  else
    spdlog::warn("{} overruns up to tick {}, {} period(s) skipped", pending_, e.tick, missed_);
  last_ = now;
  pending_ = 0;
  missed_ = 0;
}

}  // namespace jointd
