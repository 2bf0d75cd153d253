#pragma once
// The flight recorder: the telemetry around a fault, kept in a file of its own. It sees every
// sample the telemetry writer drains (whether or not the telemetry CSV is on) and keeps the
// newest ones in a circular buffer sized at start-up. A fault event (LoopEventKind::fault, any
// but stop_requested) opens a window from pre_fault_s before the
// fault's tick to post_fault_s after it; once a sample past the window arrives, or the writer
// finishes, the window's samples go to
//   <directory>/jointd-flight-<UTC yyyymmddThhmmssZ>-tick<k>.csv
// (UTC: when the writer thread saw the fault, a poll period after it unless the writer is behind;
// k: the fault's tick; -2, -3, ... before .csv if that name is taken), a block of
// "# " lines — the faults, their ticks, joints and times, the config's path and SHA-256, jointd's
// version, the window — then the telemetry CSV's header and rows (loop/telemetry_csv.hpp). A
// further fault inside an open window is listed in that window's file; the window stays the
// first fault's, so the buffer never has to grow.
//
// Contract: one thread (the telemetry writer's) calls record/on_event/finish; samples arrive in
// tick order, and a fault's event before any sample of a later tick (TelemetryWriter delivers
// them so). Not real-time: writing a file allocates and does I/O. The buffer is allocated and
// touched in the constructor; record() copies one sample into it and allocates nothing unless it
// closes a window. Failures to write are returned as values (FlightRecord::error), never thrown.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "loop/telemetry.hpp"

namespace jointd {

struct FlightRecorderSetup {
  std::string directory;                 ///< where the files go; created when missing
  double period_s = 0.001;               ///< the loop's period: turns the windows' seconds into ticks
  double pre_fault_s = 5.0;              ///< kept before the fault's tick
  double post_fault_s = 0.5;             ///< recorded after it
  std::string config_path;               ///< for the header
  std::string config_sha256;             ///< hex digest of the config file's bytes, for the header
  std::string version;                   ///< jointd's version, for the header; empty: not listed
  std::vector<std::string> joint_names;  ///< for the header's fault lines; missing: the index only
  /// Names the file; a parameter so that tests can fix it.
  std::function<std::chrono::system_clock::time_point()> wall_clock = [] { return std::chrono::system_clock::now(); };
};

/// A fault a flight record covers.
struct RecordedFault {
  std::uint64_t tick = 0;
  std::string name;         ///< the FaultKind's name
  std::uint32_t joint = 0;  ///< the joint the loop reported it for
};

/// What became of one window.
struct FlightRecord {
  std::string path;
  std::size_t samples = 0;            ///< samples in the window (rows: samples × joints)
  std::vector<RecordedFault> faults;  ///< the first opened the window
  std::string error;                  ///< empty: written; else why the file is missing or incomplete
};

/// The log line: "flight recorder: wrote PATH (N samples, fault F at tick K)", or the failure.
std::string describe(const FlightRecord& record);

class FlightRecorder {
 public:
  /// Faults listed in one file's header; more are counted there.
  static constexpr std::size_t kMaxListedFaults = 16;

  /// Allocates the buffer: pre + 1 + post ticks' samples. Throws std::invalid_argument unless
  /// period_s > 0 and both windows are ≥ 0.
  explicit FlightRecorder(FlightRecorderSetup setup);

  /// One drained sample. Returns the record when the sample is past an open window, which it
  /// closes (the sample itself is kept for a later window).
  std::optional<FlightRecord> record(const TelemetrySample& sample);
  /// One loop event. A fault opens a window or joins the open one; a fault after the open
  /// window's end (its later samples never came) writes that window first and returns it.
  std::optional<FlightRecord> on_event(const LoopEvent& event);
  /// No more samples: writes the open window, if any.
  std::optional<FlightRecord> finish();

  std::size_t pre_fault_ticks() const noexcept { return pre_ticks_; }
  std::size_t post_fault_ticks() const noexcept { return post_ticks_; }
  std::size_t capacity_samples() const noexcept { return buffer_.size(); }

 private:
  struct Window {
    std::uint64_t first_tick;
    std::uint64_t fault_tick;
    std::uint64_t last_tick;
    std::chrono::system_clock::time_point seen;
    std::vector<RecordedFault> faults;
    std::size_t unlisted_faults = 0;
  };

  FlightRecord write(const Window& window) const;
  void write_header(std::FILE* f, const Window& window, std::size_t samples, std::size_t before_fault) const;
  std::optional<FlightRecord> close_window();

  FlightRecorderSetup setup_;
  std::size_t pre_ticks_;
  std::size_t post_ticks_;
  std::vector<TelemetrySample> buffer_;  // circular, oldest at next_ once full
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  std::optional<Window> open_;
};

}  // namespace jointd
