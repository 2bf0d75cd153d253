#pragma once
// The tracking columns every CSV of jointd starts with — jointsim's per-run files and jointd's
// telemetry — defined once, so that one reader (plot-run.gp, identification) takes both:
//   time_s, joint, theta_d_rad, theta_rad, theta_dot_rad_s, error_rad, u_ff_nm, u_fb_nm, u_nm
// Not real-time (stdio); for writer threads and offline tools.

#include <cstddef>
#include <cstdio>

namespace jointd {

inline constexpr const char* kTrackingCsvColumns =
    "time_s,joint,theta_d_rad,theta_rad,theta_dot_rad_s,error_rad,u_ff_nm,u_fb_nm,u_nm";

/// One row's tracking columns, without a line end; error_rad = position − desired.
void write_tracking_csv_columns(std::FILE* f, double time_s, std::size_t joint, double desired_rad,
                                double position_rad, double velocity_rad_s, double feedforward_nm,
                                double feedback_nm, double torque_nm);

}  // namespace jointd
