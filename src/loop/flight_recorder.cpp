#include "loop/flight_recorder.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "loop/telemetry_csv.hpp"
#include "safety/fault.hpp"

namespace jointd {

namespace {

// Two runs that fault at the same tick within one second (a restart loop) get -2, -3, ... rather
// than overwriting each other; beyond this many the directory is not one we should fill.
constexpr int kMaxNameTries = 100;

std::size_t window_ticks(double window_s, double period_s, const char* what) {
  if (!(window_s >= 0.0) || !std::isfinite(window_s))
    throw std::invalid_argument(std::string("flight recorder: ") + what + " must be a finite number >= 0");
  return static_cast<std::size_t>(std::llround(window_s / period_s));
}

std::string utc(std::chrono::system_clock::time_point t, const char* format) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[32];
  return std::string(text, std::strftime(text, sizeof text, format, &tm));
}

// The fault an event reports, if it is one a flight record is for. Every fault comes as
// LoopEventKind::fault (overrun_fault only details the overrun fault of the same tick); a
// requested stop is not one.
std::optional<RecordedFault> fault_of(const LoopEvent& e) {
  if (e.kind != LoopEventKind::fault) return std::nullopt;
  if (e.value < 0 || static_cast<std::size_t>(e.value) >= kFaultKindCount)
    return RecordedFault{e.tick, "unknown fault " + std::to_string(e.value), e.joint};
  const auto kind = static_cast<FaultKind>(e.value);
  if (kind == FaultKind::stop_requested) return std::nullopt;
  return RecordedFault{e.tick, std::string(to_string(kind)), e.joint};
}

}  // namespace

std::string describe(const FlightRecord& r) {
  std::string faults;
  for (std::size_t i = 0; i < r.faults.size(); ++i)
    faults += (i == 0   ? "fault "
               : i == 1 ? ", then "
                        : ", ") +
              r.faults[i].name + " at tick " + std::to_string(r.faults[i].tick);
  const std::string what = std::to_string(r.samples) + " samples, " + faults;
  if (r.error.empty()) return "flight recorder: wrote " + r.path + " (" + what + ")";
  return "flight recorder: cannot write " + r.path + ": " + r.error + " (" + what + ")";
}

FlightRecorder::FlightRecorder(FlightRecorderSetup setup) : setup_(std::move(setup)) {
  if (!(setup_.period_s > 0.0) || !std::isfinite(setup_.period_s))
    throw std::invalid_argument("flight recorder: period_s must be a finite number > 0");
  pre_ticks_ = window_ticks(setup_.pre_fault_s, setup_.period_s, "pre_fault_s");
  post_ticks_ = window_ticks(setup_.post_fault_s, setup_.period_s, "post_fault_s");
  buffer_.resize(pre_ticks_ + 1 + post_ticks_);  // value-initialised: every page touched now
}

std::optional<FlightRecord> FlightRecorder::record(const TelemetrySample& sample) {
  std::optional<FlightRecord> closed;
  // Before storing: the sample would overwrite the window's oldest one.
  if (open_ && sample.tick > open_->last_tick) closed = close_window();
  buffer_[next_] = sample;
  next_ = next_ + 1 == buffer_.size() ? 0 : next_ + 1;
  count_ = std::min(count_ + 1, buffer_.size());
  return closed;
}

std::optional<FlightRecord> FlightRecorder::on_event(const LoopEvent& event) {
  std::optional<RecordedFault> fault = fault_of(event);
  if (!fault) return std::nullopt;
  std::optional<FlightRecord> closed;
  if (open_ && event.tick > open_->last_tick) closed = close_window();
  if (open_) {
    if (open_->faults.size() < kMaxListedFaults)
      open_->faults.push_back(std::move(*fault));
    else
      ++open_->unlisted_faults;
    return closed;
  }
  const std::uint64_t k = event.tick;
  open_ = Window{k >= pre_ticks_ ? k - pre_ticks_ : 0, k, k + post_ticks_, setup_.wall_clock(), {std::move(*fault)}, 0};
  return closed;
}

std::optional<FlightRecord> FlightRecorder::finish() {
  if (!open_) return std::nullopt;
  return close_window();
}

std::optional<FlightRecord> FlightRecorder::close_window() {
  const Window window = std::move(*open_);
  open_.reset();
  return write(window);
}

FlightRecord FlightRecorder::write(const Window& w) const {
  FlightRecord r;
  r.faults = w.faults;
  const std::size_t oldest = count_ < buffer_.size() ? 0 : next_;
  const auto for_each_in_window = [&](auto&& f) {
    for (std::size_t i = 0; i < count_; ++i) {
      const TelemetrySample& s = buffer_[(oldest + i) % buffer_.size()];
      if (s.tick >= w.first_tick && s.tick <= w.last_tick) f(s);
    }
  };
  std::size_t before_fault = 0;
  for_each_in_window([&](const TelemetrySample& s) {
    ++r.samples;
    if (s.tick < w.fault_tick) ++before_fault;
  });

  try {
    const std::filesystem::path directory(setup_.directory);
    const std::string stem =
        (directory / ("jointd-flight-" + utc(w.seen, "%Y%m%dT%H%M%SZ") + "-tick" + std::to_string(w.fault_tick)))
            .string();
    r.path = stem + ".csv";
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    if (ec) {
      r.error = "cannot create " + setup_.directory + ": " + ec.message();
      return r;
    }
    std::FILE* f = nullptr;
    for (int n = 1; !f; ++n) {
      if (n > 1) r.path = stem + "-" + std::to_string(n) + ".csv";
      f = std::fopen(r.path.c_str(), "wx");  // x: never overwrite an earlier record
      if (!f && (errno != EEXIST || n == kMaxNameTries)) {
        r.error = std::strerror(errno);
        return r;
      }
    }
    write_header(f, w, r.samples, before_fault);
    write_telemetry_csv_header(f);
    for_each_in_window([&](const TelemetrySample& s) { write_telemetry_csv_rows(f, s); });
    // On disk before we report it: the fault may be followed by the daemon's exit or a power cut.
    bool ok = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0 && !std::ferror(f);
    const int write_errno = errno;
    ok = std::fclose(f) == 0 && ok;
    if (!ok) r.error = std::string("write failed, the file is incomplete: ") + std::strerror(write_errno);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

void FlightRecorder::write_header(std::FILE* f, const Window& w, std::size_t samples, std::size_t before_fault) const {
  std::fprintf(f, "# jointd flight record\n");
  if (!setup_.version.empty()) std::fprintf(f, "# version: jointd %s\n", setup_.version.c_str());
  std::fprintf(f, "# config: %s\n# config_sha256: %s\n", setup_.config_path.c_str(), setup_.config_sha256.c_str());
  for (const RecordedFault& fault : w.faults) {
    std::fprintf(f, "# fault: %s, tick %llu, time_s %.6f", fault.name.c_str(),
                 static_cast<unsigned long long>(fault.tick), static_cast<double>(fault.tick) * setup_.period_s);
    std::fprintf(f, ", joint %u", fault.joint);
    if (fault.joint < setup_.joint_names.size()) std::fprintf(f, " (%s)", setup_.joint_names[fault.joint].c_str());
    std::fprintf(f, "\n");
  }
  if (w.unlisted_faults > 0) std::fprintf(f, "# faults_not_listed: %zu\n", w.unlisted_faults);
  std::fprintf(f, "# utc: %s (the writer saw the first fault)\n", utc(w.seen, "%Y-%m-%dT%H:%M:%SZ").c_str());
  std::fprintf(f, "# window: ticks %llu to %llu (pre_fault_s %g, post_fault_s %g, period_s %g)\n",
               static_cast<unsigned long long>(w.first_tick), static_cast<unsigned long long>(w.last_tick),
               setup_.pre_fault_s, setup_.post_fault_s, setup_.period_s);
  std::fprintf(f, "# samples: %zu, %zu before the fault's tick\n", samples, before_fault);
}

}  // namespace jointd
