#include "control/tracking_metrics.hpp"

#include <cmath>

namespace jointd {

void TrackingMetrics::add(double error_rad) noexcept {
  ++count_;
  const double e = std::abs(error_rad);
  if (e > e_max_rad_) e_max_rad_ = e;
  sum_sq_rad2_ += error_rad * error_rad;
}

double TrackingMetrics::rmse_rad() const noexcept {
  return count_ == 0 ? 0.0 : std::sqrt(sum_sq_rad2_ / static_cast<double>(count_));
}

double TrackingMetrics::percent_error(double theta_max_rad) const noexcept {
  return theta_max_rad > 0.0 ? 100.0 * e_max_rad_ / theta_max_rad : 0.0;
}

}  // namespace jointd
