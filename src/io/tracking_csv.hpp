#pragma once
// The tracking columns every CSV of jointd starts with — jointsim's per-run files and jointd's
// telemetry — defined once, so that one reader (plot-run.gp, identification) takes both:
//   time_s, joint, theta_d_rad, theta_rad, theta_dot_rad_s, error_rad, u_ff_nm, u_fb_nm, u_nm
// Not real-time (stdio); for writer threads and offline tools.

#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace jointd {

inline constexpr const char* kTrackingCsvColumns =
    "time_s,joint,theta_d_rad,theta_rad,theta_dot_rad_s,error_rad,u_ff_nm,u_fb_nm,u_nm";

/// One row's tracking columns, without a line end; error_rad = position − desired.
void write_tracking_csv_columns(std::FILE* f, double time_s, std::size_t joint, double desired_rad, double position_rad,
                                double velocity_rad_s, double feedforward_nm, double feedback_nm, double torque_nm);

/// One row's tracking columns as read back.
struct TrackingCsvRow {
  double time_s = 0.0;
  std::size_t joint = 0;
  double desired_rad = 0.0;
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double error_rad = 0.0;
  double feedforward_nm = 0.0;
  double feedback_nm = 0.0;
  double torque_nm = 0.0;
};

/// Reads a CSV that starts with the tracking columns, in order (more columns may follow and are
/// ignored); '#' lines before the header (a flight record's) are skipped. Throws std::runtime_error naming the file and
/// line: unreadable file, a missing or misplaced column, a field that is not a finite number.
std::vector<TrackingCsvRow> read_tracking_csv(const std::string& path);

}  // namespace jointd
