#pragma once
// Offline identification of the pendulum's parameters (eq. 1) from recorded tracking data — a
// jointsim run CSV or jointd's telemetry (io/tracking_csv.hpp) — by linear least squares on
// the window-integrated equation of motion (model/pendulum_regressor.hpp): no numerical
// differentiation. Windows do not share samples, so that white measurement noise leaves the rows'
// residuals independent and the covariance σ²(XᵀX)⁻¹ of the estimate is an honest figure.
//
// The torque of a row is the command sent at its tick; it acts over the period delay_ticks later
// (zero-order hold), which the rows are aligned for. Left unset, the delay is found: the fit is
// made for every delay 0 … 15 and the one with the smallest residual wins.
//
// Not real-time (allocates). Throws IdentificationError with a message a user can act on.

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/tracking_csv.hpp"
#include "model/pendulum.hpp"

namespace jointd {

class IdentificationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdentificationOptions {
  int window_ticks = 40;                       ///< W: periods per window (noise on θ̇ is divided by W·Δt)
  std::optional<int> delay_ticks;              ///< the command delay; empty: found from the data
  std::size_t min_windows = 30;                ///< fewer rows than this is "too few rows"
  double max_condition_number = 1e3;           ///< of the column-scaled regressor; above: "not exciting"
  double max_relative_inertia_interval = 0.5;  ///< 95 % half-width / I above this: "not exciting"
};

struct ParameterEstimate {
  double value = 0.0;
  double standard_error = 0.0;
  double half_width_95 = 0.0;  ///< 1.96 standard errors: the 95 % interval is value ± this
};

struct JointIdentification {
  std::size_t joint = 0;
  PendulumParams params;                       ///< the estimate
  std::array<ParameterEstimate, 3> estimates;  ///< inertia_kgm2, damping_nms, gravity_torque_nm
  double residual_rms_nm = 0.0;                ///< RMS of the window-mean torque residual
  std::size_t windows = 0;                     ///< rows of the regression
  int delay_ticks = 0;
  bool delay_found = false;                ///< true: delay_ticks was chosen from the data
  double next_best_residual_rms_nm = 0.0;  ///< delay found: the residual of the runner-up delay
  double condition_number = 0.0;           ///< of the column-scaled regressor
  double period_s = 0.0;                   ///< the sample period found in time_s
};

inline constexpr std::array<const char*, 3> kPendulumParameterNames{"inertia_kgm2", "damping_nms", "gravity_torque_nm"};

/// One joint; `samples` are its rows in time order.
JointIdentification identify_joint(std::span<const TrackingCsvRow> samples, const IdentificationOptions& options);

/// Every joint in the rows (joints 0 … n−1, each present), in joint order.
std::vector<JointIdentification> identify_joints(const std::vector<TrackingCsvRow>& rows,
                                                 const IdentificationOptions& options);

/// A model file: `joints: [{model: {inertia_kgm2, damping_nms, gravity_torque_nm}}, …]` — the
/// `model` map of each joint of a jointd or jointsim config — with the figures as comments.
std::string model_yaml(const std::vector<JointIdentification>& joints, const std::string& source);

/// Human-readable report: per joint, each estimate with its 95 % interval, the residual RMS.
std::string identification_report(const std::vector<JointIdentification>& joints);

}  // namespace jointd
