#include "loop/telemetry_writer.hpp"

#include <chrono>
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
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "w");
    if (!csv_) throw std::runtime_error("cannot create the telemetry file " + csv_path);
    write_telemetry_csv_header(csv_);
  }
  thread_ = std::jthread([this](std::stop_token stop) {
    while (!stop.stop_requested()) {
      drain();
      std::this_thread::sleep_for(kPollPeriod);
    }
  });
}

TelemetryWriter::~TelemetryWriter() { finish(); }

void TelemetryWriter::finish() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
  drain();
  if (csv_) {
    std::fclose(csv_);
    csv_ = nullptr;
  }
  if (recorder_) report(recorder_->finish());
}

void TelemetryWriter::drain() {
  const auto handle_event = [this](const LoopEvent& e) { handle(e); };
  events_.drain(handle_event);
  telemetry_.drain([&](const TelemetrySample& s) {
    // Seeing this sample makes visible every event the loop pushed before it: handled first, a
    // fault reaches the flight recorder before any sample of a later tick.
    events_.drain(handle_event);
    ++samples_written_;
    if (csv_) write_telemetry_csv_rows(csv_, s);
    if (recorder_) report(recorder_->record(s));
  });
}

void TelemetryWriter::handle(const LoopEvent& event) {
  on_event_(event);
  if (recorder_) report(recorder_->on_event(event));
}

void TelemetryWriter::report(std::optional<FlightRecord> record) {
  if (record && on_record_) on_record_(*record);
}

}  // namespace jointd
