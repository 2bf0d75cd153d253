#include "loop/telemetry_writer.hpp"

#include "control/tracking_csv.hpp"

#include <chrono>
#include <stdexcept>

namespace jointd {

namespace {
constexpr auto kPollPeriod = std::chrono::milliseconds(5);
constexpr const char* kLoopColumns = "tick,wake_latency_us,compute_us,status";  // after the tracking ones
}  // namespace

TelemetryWriter::TelemetryWriter(SpscRing<TelemetrySample>& telemetry, SpscRing<LoopEvent>& events,
                                 const std::string& csv_path, EventHandler on_event)
    : telemetry_(telemetry), events_(events), on_event_(std::move(on_event)) {
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "w");
    if (!csv_) throw std::runtime_error("cannot create the telemetry file " + csv_path);
    std::fprintf(csv_, "%s,%s\n", kTrackingCsvColumns, kLoopColumns);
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
}

void TelemetryWriter::drain() {
  events_.drain([this](const LoopEvent& e) { on_event_(e); });
  telemetry_.drain([this](const TelemetrySample& s) {
    ++samples_written_;
    if (!csv_) return;
    for (std::uint32_t j = 0; j < s.joint_count; ++j) {
      const TelemetryJoint& q = s.joints[j];
      write_tracking_csv_columns(csv_, s.time_s, j, q.desired_rad, q.position_rad, q.velocity_rad_s,
                                 q.feedforward_nm, q.feedback_nm, q.torque_nm);
      std::fprintf(csv_, ",%llu,%.3f,%.3f,%u\n", static_cast<unsigned long long>(s.tick),
                   1e-3 * static_cast<double>(s.wake_latency_ns), 1e-3 * static_cast<double>(s.compute_ns), s.status);
    }
  });
}

}  // namespace jointd
