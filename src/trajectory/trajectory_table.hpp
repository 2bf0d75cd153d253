#pragma once
// The desired trajectory of one joint, precomputed at start-up for every control tick:
// a sequence of smoothed sine-pulse moves (paper II.B) and the inverse-dynamics feedforward
// u_ff = I·θ̈_d + b·θ̇_d + mgl_e·sin θ_d (eq. 24) of the controller's model.
//
// HoldCompensation makes the table anticipate the loop's zero-order hold and command delay: the
// torque computed at tick k acts, held constant, over [t_{k+d}, t_{k+d+1}). Sample k's
// feedforward is then the average of eq. 24 over that interval (exact for the inertia and
// damping terms, Simpson's rule for gravity), and its reference state, the one the
// feedback compares with, is θ_d(t_{k+d}). Why the average: a constant torque equal to the mean
// of the ideal one gives the model the ideal velocity change over the interval (to second order)
// and misses the position by only u̇_ff·Δt³/(12·I); the torque that lands exactly on both the
// desired position and velocity does not exist (one input, two conditions), and the one that
// lands on the position alone excites the sampled system's zero at −1 (docs/beyond-the-paper.md).
//
// Building a table allocates (start-up only); reading it is real-time safe.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "model/pendulum.hpp"
#include "trajectory/waypoint_path.hpp"

namespace jointd {

/// One move as a user configures it: wait start_delay_s (the paper's t1), then one sine period
/// of acceleration lasting duration_s (the paper's T) that brings the raw position to target_rad,
/// then hold for dwell_s. The smoothing filter lags the raw move by 2/ω_f: without a dwell, the
/// table runs its tail out after the move (trajectory_ticks).
struct MoveSpec {
  double target_rad = 1.0;
  double duration_s = 1.0;
  double start_delay_s = 0.5;
  double dwell_s = 0.0;
};

enum class TorqueLimitPolicy {
  refuse,      ///< a start-up error
  time_scale,  ///< slow each offending move down to the shortest duration that fits
  saturate,    ///< run it as given: the limiter clips the torque (to study saturation)
};

struct TrajectorySpec {
  double initial_position_rad = 0.0;
  double filter_cutoff_hz = 30.0;  ///< ω_f = 2π·filter_cutoff_hz
  std::vector<MoveSpec> moves;
  /// What to do when the feedforward needs more than the joint's torque limit allows
  /// (control/torque_feasibility.hpp).
  TorqueLimitPolicy torque_limit_policy = TorqueLimitPolicy::refuse;
  /// Torque kept free for the feedback when checking the feedforward against the limit, N·m.
  double feedback_reserve_nm = 0.0;
  /// A waypoint path instead of moves (trajectory/waypoint_path.hpp): when not empty, the
  /// trajectory is the quintic spline through these knots, not smoothed (it is C² already);
  /// moves is empty and initial_position_rad is the first knot's position.
  std::vector<Knot> knots{};

  /// Sum over moves of start delay, duration and dwell; a waypoint path's last knot's t_s.
  double total_duration_s() const noexcept;
  /// θ_max of eq. 30: the largest |target − initial position| over the moves (or the knots).
  double max_excursion_rad() const noexcept;
};

/// What follows the end of a trajectory (and its hold_s) when nothing else is planned:
enum class OnComplete : std::uint8_t {
  hold,             ///< keep the loop running at the final sample (static feedforward, PD) until stopped
  controlled_stop,  ///< decelerate to rest, hold, then disable (docs/faults.md, controlled stop)
  quick_stop,       ///< the drives' quick stop at once: an arm without brakes falls
};

/// The trajectory that resumes `spec`, elapsed_s into it, from a joint now at position_rad (after
/// a fault): the moves not yet finished — the one in progress planned again in full from
/// position_rad — or, when all were, the last one again, back to its target. A waypoint path
/// resumes as one move from position_rad to its last waypoint, as long as the whole path (a
/// path cannot be re-timed from an arbitrary state). Not real-time.
TrajectorySpec resume_from(const TrajectorySpec& spec, double elapsed_s, double position_rad);

/// How the table anticipates the zero-order hold and the command delay (off: the paper's values at t_k).
struct HoldCompensation {
  bool enabled = false;
  int delay_ticks = 0;  ///< d: the torque computed at tick k acts over [t_{k+d}, t_{k+d+1})
};

/// A trajectory that stays at position_rad (a table of 0.1 s, held after its end).
TrajectorySpec hold_at(double position_rad);

/// Samples in the trajectory's table at this control period: ticks 0 … round(duration/period),
/// and beyond, when the last move's dwell is too short for it, on until the smoothing filter has
/// settled to within 1e-9 rad of the final target (some 0.1 s at 30 Hz). A waypoint path: ticks 0
/// up to the first at or after its last knot (where it is at rest). Start-up only (allocates).
std::size_t trajectory_ticks(const TrajectorySpec& spec, double period_s);

/// The means of the regressor of eq. 1 (model/pendulum_regressor.hpp) over one period of the
/// desired motion: u = I·θ̈ + b·θ̇ + mgl_e·sin θ averaged over the period is I·acceleration +
/// b·velocity + mgl_e·sin_position. θ̈ and θ̇ are exact (the filter integrates them), ⟨sin θ⟩ is
/// Simpson's rule. The one place a held torque's average feedforward comes from: the table's
/// HoldCompensation and the adaptive feedforward (control/adaptive_feedforward.hpp) both use it.
struct IntervalMean {
  double acceleration_rad_s2 = 0.0;  ///< (θ̇(t_{k+1}) − θ̇(t_k)) / Δt
  double velocity_rad_s = 0.0;       ///< (θ(t_{k+1}) − θ(t_k)) / Δt
  double sin_position = 0.0;         ///< ⟨sin θ⟩ over [t_k, t_{k+1}]
};

/// Eq. 24 averaged over the period: the torque a model's feedforward holds over it.
inline double mean_feedforward_nm(const PendulumParams& p, const IntervalMean& m) noexcept {
  return p.inertia_kgm2 * m.acceleration_rad_s2 + p.damping_nms * m.velocity_rad_s +
         p.gravity_torque_nm * m.sin_position;
}

/// Desired state and feedforward at one control tick.
struct TrajectorySample {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double acceleration_rad_s2 = 0.0;
  double feedforward_nm = 0.0;  ///< eq. 24 at t_k; with HoldCompensation its average over the hold interval
  /// The desired state the feedback compares with: θ_d and θ̇_d at t_{k+d} with HoldCompensation
  /// (read only by a compensating Controller), at t_k otherwise.
  double reference_position_rad = 0.0;
  double reference_velocity_rad_s = 0.0;
  /// The desired motion's means over [t_k, t_{k+1}] (not shifted by HoldCompensation); the held
  /// sample past the end: at rest at the target.
  IntervalMean interval{};
};

class TrajectoryTable {
 public:
  /// trajectory_ticks(spec, period_s) samples, at t_k = k·period_s.
  TrajectoryTable(const TrajectorySpec& spec, const PendulumParams& model, double period_s,
                  HoldCompensation compensation = {});
  /// A table of samples built elsewhere (trajectory/arm_tables.hpp: the whole arm's feedforward).
  /// Precondition: samples not empty, the last one at rest (the sample held after the end).
  TrajectoryTable(std::vector<TrajectorySample> samples, double period_s, double max_excursion_rad)
      : samples_(std::move(samples)), period_s_(period_s), max_excursion_rad_(max_excursion_rad) {}

  std::size_t size() const noexcept { return samples_.size(); }
  double period_s() const noexcept { return period_s_; }
  double max_excursion_rad() const noexcept { return max_excursion_rad_; }
  /// max_k |feedforward_nm|: the torque the feedforward alone asks of the joint.
  double peak_feedforward_nm() const noexcept;
  /// Sample k; past the end, the last sample (the trajectory holds its final state): the final
  /// target at rest, θ̇_d = θ̈_d = 0, with the model's static torque mgl_e·sin θ_d as feedforward.
  const TrajectorySample& at(std::size_t k) const noexcept {
    return samples_[k < samples_.size() ? k : samples_.size() - 1];
  }

 private:
  std::vector<TrajectorySample> samples_;
  double period_s_;
  double max_excursion_rad_;
};

}  // namespace jointd
