#include "loop/latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jointd {

LatencyStats::LatencyStats(std::chrono::nanoseconds bin_width, std::size_t bin_count) : bin_width_(bin_width) {
  if (bin_width <= std::chrono::nanoseconds::zero())
    throw std::invalid_argument("LatencyStats bin width must be positive");
  if (bin_count == 0) throw std::invalid_argument("LatencyStats needs at least one bin");
  bins_.assign(bin_count + 1, 0);
}

void LatencyStats::add(std::chrono::nanoseconds duration) noexcept {
  const std::chrono::nanoseconds d = std::max(duration, std::chrono::nanoseconds::zero());
  const auto overflow_bin = static_cast<std::uint64_t>(bins_.size() - 1);
  const auto bin = static_cast<std::uint64_t>(d / bin_width_);
  ++bins_[std::min(bin, overflow_bin)];
  ++count_;
  max_ = std::max(max_, d);
}

std::chrono::nanoseconds LatencyStats::percentile(double q) const noexcept {
  if (count_ == 0) return std::chrono::nanoseconds::zero();
  // The relative tolerance keeps a q·count that rounding puts just above an integer (0.07·100 is
  // 7.000000000000001) from moving the rank up by one.
  const double scaled = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_) * (1.0 - 1e-12);
  const auto rank = std::clamp(static_cast<std::uint64_t>(std::ceil(scaled)), std::uint64_t{1}, count_);
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i + 1 < bins_.size(); ++i) {
    cumulative += bins_[i];
    if (cumulative >= rank) return std::min(max_, bin_width_ * static_cast<std::int64_t>(i + 1));
  }
  return max_;
}

}  // namespace jointd
