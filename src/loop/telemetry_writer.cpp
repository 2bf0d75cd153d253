#include "loop/telemetry_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "loop/telemetry_csv.hpp"

namespace jointd {

namespace {
constexpr auto kPollPeriod = std::chrono::milliseconds(5);
}  // namespace

TelemetryWriter::TelemetryWriter(SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events,
                                 const std::string& csv_path, EventHandler on_event, FlightRecorder* recorder,
                                 RecordHandler on_record)
    : telemetry_(telemetry),
      events_(events),
      on_event_(std::move(on_event)),
      recorder_(recorder),
      on_record_(std::move(on_record)) {
  if (!csv_path.empty()) open_csv(csv_path);
  thread_ = std::jthread([this](std::stop_token stop) {
    while (!stop.stop_requested()) {
      drain();
      std::this_thread::sleep_for(kPollPeriod);
    }
  });
}

TelemetryWriter::~TelemetryWriter() { finish(); }

namespace {

// Keeps csv_path as csv_path.1 (.1 as .2, and so on; the oldest beyond `kept` dropped), then
// creates csv_path with its header; throws std::runtime_error naming the file and the reason.
std::FILE* start_generation(const std::string& csv_path, int kept) {
  const auto generation = [&](int n) { return csv_path + "." + std::to_string(n); };
  std::error_code ec;
  if (std::filesystem::exists(csv_path, ec)) {
    std::filesystem::remove(generation(kept), ec);
    for (int n = kept - 1; n >= 1; --n)
      if (std::filesystem::exists(generation(n), ec)) std::filesystem::rename(generation(n), generation(n + 1), ec);
    std::filesystem::rename(csv_path, generation(1), ec);
    if (ec)
      throw std::runtime_error("cannot keep the previous telemetry file " + csv_path + " as " + generation(1) + ": " +
                               ec.message());
  }
  std::FILE* f = std::fopen(csv_path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot create the telemetry file " + csv_path + ": " + std::strerror(errno));
  write_telemetry_csv_header(f);
  return f;
}

}  // namespace

void TelemetryWriter::open_csv(const std::string& csv_path, TelemetryCsvOptions options) {
  if (csv_.load(std::memory_order_acquire)) throw std::logic_error("the telemetry file is already open");
  if (options.every_n_ticks == 0) throw std::invalid_argument("every_n_ticks is 0; allowed: 1 or more");
  std::FILE* f = start_generation(csv_path, kCsvGenerationsKept);
  csv_path_ = csv_path;
  csv_options_ = std::move(options);
  csv_.store(f, std::memory_order_release);  // the thread writes rows from its next drain on
}

bool TelemetryWriter::rotate(std::FILE*& csv) {
  // Closed first, so that every row written so far is in the file kept as PATH.1.
  const bool closed = std::fclose(csv) == 0;
  csv = nullptr;
  try {
    if (!closed) throw std::runtime_error("cannot write the telemetry file " + csv_path_ + ": " + std::strerror(errno));
    csv = start_generation(csv_path_, kCsvGenerationsKept);
    ++rotations_;
    return true;
  } catch (const std::exception& e) {
    // Where the rows go on: the full file, wherever it is now, else a new one.
    csv = std::fopen(csv_path_.c_str(), "a");
    if (!csv) csv = std::fopen((csv_path_ + ".1").c_str(), "a");
    if (csv_options_.on_problem)
      csv_options_.on_problem(std::string("telemetry rotation stopped: ") + e.what() +
                              (csv ? "" : "; no file to go on in: telemetry rows are lost from here"));
    csv_options_.max_bytes = 0;
    return false;
  }
}

void TelemetryWriter::finish() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
  drain();
  if (std::FILE* f = csv_.exchange(nullptr, std::memory_order_acq_rel)) std::fclose(f);
  if (recorder_) report(recorder_->finish());
}

void TelemetryWriter::drain() {
  const auto handle_event = [this](const LoopEvent& e) { handle(e); };
  events_.drain(handle_event);
  std::optional<TelemetrySample> last;
  std::FILE* csv = csv_.load(std::memory_order_acquire);
  std::FILE* const opened = csv;
  telemetry_.drain([&](const TelemetrySample& s) {
    last = s;
    // Seeing this sample makes visible every event the loop pushed before it: handled first, a
    // fault reaches the flight recorder before any sample of a later tick.
    events_.drain(handle_event);
    ++samples_written_;
    if (csv && s.tick % csv_options_.every_n_ticks == 0) {
      write_telemetry_csv_rows(csv, s);
      // Between two samples: the next one's rows go to the new file.
      if (csv_options_.max_bytes > 0 && static_cast<std::uint64_t>(std::ftell(csv)) >= csv_options_.max_bytes)
        rotate(csv);
    }
    if (recorder_) report(recorder_->record(s));
  });
  if (csv != opened) csv_.store(csv, std::memory_order_release);
  if (last) {
    const std::lock_guard lock(latest_mutex_);
    latest_ = last;
  }
}

std::optional<TelemetrySample> TelemetryWriter::latest() const {
  const std::lock_guard lock(latest_mutex_);
  return latest_;
}

void TelemetryWriter::handle(const LoopEvent& event) {
  on_event_(event);
  if (recorder_) report(recorder_->on_event(event));
}

void TelemetryWriter::report(std::optional<FlightRecord> record) {
  if (record && on_record_) on_record_(*record);
}

}  // namespace jointd
