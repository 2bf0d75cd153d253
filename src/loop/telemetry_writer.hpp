#pragma once
// The non-RT side of the loop's rings: a thread that drains telemetry samples into a CSV file
// (loop/telemetry_csv.hpp: one row per joint per tick, units in the header), hands loop events to
// a callback (which logs them), and feeds both to the flight recorder, if there is one, whose
// records go to a second callback. It polls every few milliseconds; the RT thread never waits.
// Events reach the callbacks in the order the loop pushed them relative to the samples: every
// event pushed before a sample is handled before that sample.

#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include "loop/flight_recorder.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/telemetry.hpp"

namespace jointd {

class TelemetryWriter {
 public:
  using EventHandler = std::function<void(const LoopEvent&)>;
  using RecordHandler = std::function<void(const FlightRecord&)>;

  /// Opens csv_path (empty: no telemetry file) and starts the thread. recorder (optional) must
  /// outlive the writer; on_record gets each record it writes or fails to write.
  /// Throws std::runtime_error when the file cannot be created.
  TelemetryWriter(SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, const std::string& csv_path,
                  EventHandler on_event, FlightRecorder* recorder = nullptr, RecordHandler on_record = {});
  /// Drains what is left, closes the file, joins.
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Stops the thread after a last full drain, flushes the file and writes the flight
  /// recorder's open window. Idempotent.
  void finish();
  std::uint64_t samples_written() const noexcept { return samples_written_; }

 private:
  void drain();
  void handle(const LoopEvent& event);
  void report(std::optional<FlightRecord> record);

  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  std::FILE* csv_ = nullptr;
  EventHandler on_event_;
  FlightRecorder* recorder_;
  RecordHandler on_record_;
  std::uint64_t samples_written_ = 0;
  std::jthread thread_;
};

}  // namespace jointd
