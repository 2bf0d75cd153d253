#pragma once
// A histogram of durations (wake-up latency, tick compute time) with fixed, linear bins:
// bin i counts durations in [i·bin_width, (i+1)·bin_width); durations of bin_count·bin_width or
// more go to an overflow bin. The exact maximum and the count are kept besides.
//
// percentile(q) is the upper edge of the bin holding the nearest-rank q-quantile (the
// ceil(q·count)-th smallest duration), capped at the exact maximum: never below the true
// quantile, and at most one bin width above it unless the quantile is in the overflow bin, where
// the maximum is all that is known.
//
// The bins are allocated in the constructor (start-up, may throw). add() is O(1), noexcept and
// allocation-free (real-time safe). Not synchronised: one thread adds and reads (e.g. the writer
// thread fed by the telemetry ring, or anyone after the loop's thread has joined).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace jointd {

class LatencyStats {
 public:
  /// Bins of bin_width covering [0, bin_count·bin_width). Throws std::invalid_argument unless
  /// bin_width > 0 and bin_count ≥ 1.
  LatencyStats(std::chrono::nanoseconds bin_width, std::size_t bin_count);

  /// Counts one duration. Negative durations count as zero.
  void add(std::chrono::nanoseconds duration) noexcept;

  std::uint64_t count() const noexcept { return count_; }
  /// The largest duration added (zero if none).
  std::chrono::nanoseconds max() const noexcept { return max_; }
  /// See the header comment; q is clamped to [0, 1] (0 gives the bound of the smallest duration).
  /// Zero if nothing was added. O(bin_count): for reporting, not for the loop.
  std::chrono::nanoseconds percentile(double q) const noexcept;

  /// Durations of at least bin_count·bin_width (they are in count() and max() too).
  std::uint64_t overflow_count() const noexcept { return bins_.back(); }

 private:
  std::chrono::nanoseconds bin_width_;
  std::vector<std::uint64_t> bins_;  // bin_count linear bins, then the overflow bin
  std::uint64_t count_ = 0;
  std::chrono::nanoseconds max_{0};
};

}  // namespace jointd
