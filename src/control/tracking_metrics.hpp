#pragma once
// Tracking metrics of the paper (eqs. 27–30) over the samples given, E = θ_a − θ_d:
//   E_max = max|E|,  RMSE = sqrt(ΣE²/N),  percent error = 100·E_max/θ_max.
// Real-time safe: add() is O(1), no allocation.

#include <cstddef>

namespace jointd {

class TrackingMetrics {
 public:
  void add(double error_rad) noexcept;

  std::size_t count() const noexcept { return count_; }
  double e_max_rad() const noexcept { return e_max_rad_; }
  double rmse_rad() const noexcept;
  /// 100·E_max/θ_max; 0 when θ_max is 0 (a trajectory that does not move).
  double percent_error(double theta_max_rad) const noexcept;

 private:
  std::size_t count_ = 0;
  double e_max_rad_ = 0.0;
  double sum_sq_rad2_ = 0.0;
};

}  // namespace jointd
