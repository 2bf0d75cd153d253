#include "control/tracking_csv.hpp"

namespace jointd {

void write_tracking_csv_columns(std::FILE* f, double time_s, std::size_t joint, double desired_rad,
                                double position_rad, double velocity_rad_s, double feedforward_nm,
                                double feedback_nm, double torque_nm) {
  std::fprintf(f, "%.6f,%zu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g", time_s, joint, desired_rad, position_rad,
               velocity_rad_s, position_rad - desired_rad, feedforward_nm, feedback_nm, torque_nm);
}

}  // namespace jointd
