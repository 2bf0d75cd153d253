#pragma once
// The non-RT side of the loop's rings: a thread that drains telemetry samples into a CSV file
// (loop/telemetry_csv.hpp: one row per joint per tick, units in the header), hands loop events to
// a callback (which logs them), and feeds both to the flight recorder, if there is one, whose
// records go to a second callback. It polls every few milliseconds; the RT thread never waits.
// Events reach the callbacks in the order the loop pushed them relative to the samples: every
// event pushed before a sample is handled before that sample.
//
// The CSV file may be capped (TelemetryCsvOptions::max_bytes): once it holds that many bytes, the writer
// thread (never the RT thread) closes it, keeps it as PATH.1 (PATH.1 → .2 → .3, the oldest
// dropped) and goes on in a new PATH, between two samples: no sample is dropped to rotate (the
// ring holds the loop's samples meanwhile). It may also keep one tick in every_n_ticks (by tick
// number); the flight recorder gets every tick either way.

#include <atomic>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "loop/flight_recorder.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/telemetry.hpp"

namespace jointd {

/// How the telemetry CSV is written (TelemetryWriter::open_csv).
struct TelemetryCsvOptions {
  std::uint64_t max_bytes = 0;      ///< rotate a file once it holds this many bytes; 0: never
  std::uint32_t every_n_ticks = 1;  ///< write the ticks whose number is a multiple of this (≥ 1)
  /// A rotation that failed, with its reason (the writer thread): the samples then go on into
  /// the file open, past max_bytes, and rotation is not tried again.
  std::function<void(const std::string&)> on_problem{};
};

class TelemetryWriter {
 public:
  using EventHandler = std::function<void(const LoopEvent&)>;
  using RecordHandler = std::function<void(const FlightRecord&)>;

  /// Starts the thread, and opens csv_path unless it is empty (as open_csv; jointd passes "" and
  /// opens it once start-up has succeeded). recorder (optional) must outlive the writer; on_record
  /// gets each record it writes or fails to write. Throws std::runtime_error when the file cannot
  /// be created.
  TelemetryWriter(SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events, const std::string& csv_path,
                  EventHandler on_event, FlightRecorder* recorder = nullptr, RecordHandler on_record = {});
  /// Drains what is left, closes the file, joins.
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// How many earlier telemetry files open_csv keeps: PATH.1 (the newest) … PATH.3.
  static constexpr int kCsvGenerationsKept = 3;
  /// Opens csv_path for the samples from now on, after moving an existing file to csv_path.1 (and
  /// .1 to .2 and so on, the oldest beyond kCsvGenerationsKept dropped): a run never overwrites
  /// an earlier one's telemetry. Call once start-up has succeeded, before the loop's first tick —
  /// a start that fails then leaves every file as it was. At most once; not concurrently with
  /// finish(). Throws std::runtime_error naming the file and the system's reason.
  void open_csv(const std::string& csv_path, TelemetryCsvOptions options = {});
  /// Stops the thread after a last full drain, flushes the file and writes the flight
  /// recorder's open window. Idempotent.
  void finish();
  std::uint64_t samples_written() const noexcept { return samples_written_; }
  /// Files the CSV was rotated out of while running (writer thread; read after finish()).
  std::uint64_t rotations() const noexcept { return rotations_; }
  /// The last sample drained (at most one poll, ~5 ms, old), if any: for status requests. Any thread.
  std::optional<TelemetrySample> latest() const;

 private:
  void drain();
  /// Writer thread: closes the full file, keeps it as PATH.1 and opens a new PATH; false (and
  /// on_problem told) when that fails, the samples going on into the file still open.
  bool rotate(std::FILE*& csv);
  void handle(const LoopEvent& event);
  void report(std::optional<FlightRecord> record);

  SpscRing<TelemetrySample>& telemetry_;
  SpscRing<LoopEvent>& events_;
  std::atomic<std::FILE*> csv_{nullptr};  // set by open_csv while the thread runs, then the thread's
  std::string csv_path_;                  // set by open_csv before csv_
  TelemetryCsvOptions csv_options_;       // set by open_csv before csv_
  std::uint64_t rotations_ = 0;
  EventHandler on_event_;
  FlightRecorder* recorder_;
  RecordHandler on_record_;
  std::uint64_t samples_written_ = 0;
  mutable std::mutex latest_mutex_;
  std::optional<TelemetrySample> latest_;
  std::jthread thread_;
};

}  // namespace jointd
