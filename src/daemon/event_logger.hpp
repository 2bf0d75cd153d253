#pragma once
// Logs the loop's events (spdlog), on the telemetry writer's thread. Overruns can come every tick
// (a loaded machine, a slow bus): the first is logged at once, the rest as one line a second with
// their count.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "loop/control_loop.hpp"
#include "safety/fault.hpp"

namespace jointd {

class EventLogger {
 public:
  /// locations: per joint, where its drive is ("bus can1, node 2"); empty: none.
  EventLogger(const FaultSettings& faults, std::vector<std::string> joint_names, std::vector<std::string> locations)
      : faults_(faults), names_(std::move(joint_names)), locations_(std::move(locations)) {}

  void operator()(const LoopEvent& e);

 private:
  void overrun(const LoopEvent& e);

  const FaultSettings& faults_;
  std::vector<std::string> names_;
  std::vector<std::string> locations_;
  std::chrono::steady_clock::time_point last_{};
  std::uint64_t pending_ = 0;
  std::int64_t missed_ = 0;
};

}  // namespace jointd
