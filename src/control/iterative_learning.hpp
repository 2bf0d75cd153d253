#pragma once
// Iterative learning control across repetitions of the same move: a feedforward correction
// table c[k], added to u_ff, learned from the tracking error of the last repetition:
//
//   c_{j+1} = clamp(Q(c_j − γ·P̂⁻¹e_j), ±max_correction_nm)
//   (P̂⁻¹e)[k] = mean over ticks k+d and k+d+1 of  I·ë + (b + k_d)·ė + (k_p + mgl_e·cos θ_d)·e
//
// P̂⁻¹ is the model's inverse of the loop from a feedforward torque to the error (the pendulum,
// linearised about θ_d, under the PD), so the update is a model-inverse ("plant inversion") ILC.
// A command of tick k acts over [t_{k+d}, t_{k+d+1}] (d = delay_ticks, zero-order hold): hence
// the mean over those two ticks — the whole repetition is recorded, so the shift is non-causal
// and free. ė, ë are central differences of the recorded error, smoothed first by Q (P̂⁻¹ weighs
// noise by I·ω²). Q is a zero-phase low-pass
// (a first-order filter run forward, then backward) that keeps the learning from amplifying what
// the model cannot describe (noise, and the hold's Nyquist-rate ripple). With γ = 1 and a 20 %
// inertia error the error shrinks about sixfold per repetition until Q's floor.
//
// Construction allocates; correction_nm() is noexcept and O(1) (real-time safe); learn() runs
// between repetitions and is noexcept and allocation-free.

#include <cstddef>
#include <span>
#include <vector>

#include "control/controller.hpp"
#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

/// Off by default (repetitions = 0). See docs/config.md (`learning`).
struct LearningSettings {
  int repetitions = 0;               ///< K: runs of the move; the first one has no correction
  double learning_gain = 1.0;        ///< γ in (0, 2)
  double q_filter_cutoff_hz = 50.0;  ///< cut-off of Q, one pass (the two passes: −6 dB there)
  double max_correction_nm = 10.0;   ///< |c[k]| bound

  bool enabled() const noexcept { return repetitions > 0; }
};

class IterativeLearning {
 public:
  /// A table of `ticks` corrections, all zero. Preconditions: as validated by config loading.
  IterativeLearning(const LearningSettings& settings, const PendulumParams& model, const PdGains& gains,
                    const TrajectoryTable& table, std::size_t ticks, double period_s, int delay_ticks);

  /// The ticks of the correction table.
  std::size_t ticks() const noexcept { return correction_nm_.size(); }
  /// c[k]; 0 past the table's end.
  double correction_nm(std::size_t k) const noexcept { return k < correction_nm_.size() ? correction_nm_[k] : 0.0; }

  /// One learning step from the last repetition's error θ − θ_d at ticks 0 … ticks−1 (fewer: the
  /// missing or non-finite ones count as 0).
  void learn(std::span<const double> error_rad) noexcept;

 private:
  LearningSettings settings_;
  PendulumParams model_;
  PdGains gains_;
  double period_s_;
  int delay_ticks_;
  std::vector<double> stiffness_nm_per_rad_;  // k_p + mgl_e·cos θ_d[k]
  std::vector<double> correction_nm_;
  std::vector<double> inverse_nm_;  // scratch: P̂⁻¹e
  std::vector<double> error_rad_;   // scratch: Q e
};

}  // namespace jointd
