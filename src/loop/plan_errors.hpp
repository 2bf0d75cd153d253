#pragma once
// The tracking error of a plan as the loop ran it: θ − θ_d of each recorded joint at each sample
// of its table, what iterative learning learns from between two runs of a service trajectory
// (daemon/service_learning.hpp). The loop writes a sample's error in the tick that tracks it; the
// record belongs to the plan (LoopPlan::errors) and is shared with whoever built it, who reads it
// only once the loop's snapshot shows the plan followed to its end (the snapshot's publication
// orders the writes before it: loop/seqlock.hpp).
//
// Construction allocates (off the RT thread, when the plan is built); record() is noexcept,
// allocation-free and O(1) (real-time safe).

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace jointd {

class PlanErrors {
 public:
  /// Room for samples[j] samples of joint j (0: joint j is not recorded); every sample not
  /// recorded reads NaN.
  explicit PlanErrors(const std::vector<std::size_t>& samples) {
    for (std::size_t n : samples) errors_rad_.emplace_back(n, std::numeric_limits<double>::quiet_NaN());
  }

  /// RT: θ − θ_d of `joint` at table sample `sample`; beyond the room, nothing.
  void record(std::size_t joint, std::size_t sample, double error_rad) noexcept {
    if (joint < errors_rad_.size() && sample < errors_rad_[joint].size()) errors_rad_[joint][sample] = error_rad;
  }

  /// The joint's record, sample by sample (empty: not recorded).
  std::span<const double> joint(std::size_t joint) const noexcept {
    return joint < errors_rad_.size() ? std::span<const double>(errors_rad_[joint]) : std::span<const double>();
  }

 private:
  std::vector<std::vector<double>> errors_rad_;
};

}  // namespace jointd
