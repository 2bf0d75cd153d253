#pragma once
// The desired trajectory of one joint, precomputed at start-up for every control tick:
// a sequence of smoothed sine-pulse moves (paper II.B) and the inverse-dynamics feedforward
// u_ff = I·θ̈_d + b·θ̇_d + mgl_e·sin θ_d (eq. 24) of the controller's model.
//
// Building a table allocates (start-up only); reading it is real-time safe.

#include <cstddef>
#include <vector>

#include "model/pendulum.hpp"

namespace jointd {

/// One move as a user configures it: wait start_delay_s (the paper's t1), then one sine period
/// of acceleration lasting duration_s (the paper's T) that brings the raw position to target_rad,
/// then hold for dwell_s.
struct MoveSpec {
  double target_rad = 1.0;
  double duration_s = 1.0;
  double start_delay_s = 0.5;
  double dwell_s = 0.0;
};

struct TrajectorySpec {
  double initial_position_rad = 0.0;
  double filter_cutoff_hz = 30.0;  ///< ω_f = 2π·filter_cutoff_hz
  std::vector<MoveSpec> moves;

  /// Sum over moves of start delay, duration and dwell.
  double total_duration_s() const noexcept;
  /// θ_max of eq. 30: the largest |target − initial position| over the moves.
  double max_excursion_rad() const noexcept;
};

/// The trajectory that resumes `spec`, elapsed_s into it, from a joint now at position_rad (after
/// a fault): the moves not yet finished — the one in progress planned again in full from
/// position_rad — or, when all were, the last one again, back to its target. Not real-time.
TrajectorySpec resume_from(const TrajectorySpec& spec, double elapsed_s, double position_rad);

/// Samples in the trajectory's table at this control period: ticks 0 … round(duration/period).
std::size_t trajectory_ticks(const TrajectorySpec& spec, double period_s) noexcept;

/// Desired state and feedforward at one control tick.
struct TrajectorySample {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
  double feedforward_nm = 0.0;
};

class TrajectoryTable {
 public:
  /// trajectory_ticks(spec, period_s) samples, at t_k = k·period_s.
  TrajectoryTable(const TrajectorySpec& spec, const PendulumParams& model, double period_s);

  std::size_t size() const noexcept { return samples_.size(); }
  double period_s() const noexcept { return period_s_; }
  double max_excursion_rad() const noexcept { return max_excursion_rad_; }
  /// Sample k; past the end, the last sample (the trajectory holds its final state).
  const TrajectorySample& at(std::size_t k) const noexcept {
    return samples_[k < samples_.size() ? k : samples_.size() - 1];
  }

 private:
  std::vector<TrajectorySample> samples_;
  double period_s_;
  double max_excursion_rad_;
};

}  // namespace jointd
