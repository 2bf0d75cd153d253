#pragma once
// The non-RT side of the loop's rings: a thread that drains telemetry samples into a CSV file
// (one row per joint per tick, units in the header) and hands loop events to a callback (which
// logs them). It polls every few milliseconds; the RT thread never waits for it.

#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include "loop/spsc_ring.hpp"
#include "loop/telemetry.hpp"

namespace jointd {

class TelemetryWriter {
 public:
  using EventHandler = std::function<void(const LoopEvent&)>;

  /// Opens csv_path (empty: samples are drained and discarded) and starts the thread.
  /// Throws std::runtime_error when the file cannot be created.
  TelemetryWriter(SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, const std::string& csv_path,
                  EventHandler on_event);
  /// Drains what is left, closes the file, joins.
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Stops the thread after a last full drain and flushes the file. Idempotent.
  void finish();
  std::uint64_t samples_written() const noexcept { return samples_written_; }

 private:
  void drain();

  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  std::FILE* csv_ = nullptr;
  EventHandler on_event_;
  std::uint64_t samples_written_ = 0;
  std::jthread thread_;
};

}  // namespace jointd
