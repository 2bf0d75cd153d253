// The reference of the released arm (check_arm_fall.py): an arm of a URDF integrated from rest at
// the given positions under zero torque, as jointd-simdrive's own clock advances its coupled plant
// (hal/simdrive/arm_plant.hpp: period by period, RK4 with its substeps, the same
// integrate_arm_rk4). Prints every period's positions from t = 0.
//
//   arm_fall URDF BASE_LINK TIP_LINK PERIOD_S SUBSTEPS DURATION_S Q_1 ... Q_n   (chain order)
//   stdout: "t_s NAME_1 ... NAME_n" (the joints' names), then "t_s q_1 ... q_n" per period, rad
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "model/arm_rk4.hpp"
#include "model/joint_array.hpp"
#include "model/urdf_arm.hpp"

int main(int argc, char** argv) {
  if (argc < 8) {
    std::fprintf(stderr, "usage: arm_fall URDF BASE_LINK TIP_LINK PERIOD_S SUBSTEPS DURATION_S Q_1 ... Q_n\n");
    return 2;
  }
  try {
    jointd::UrdfArm arm = jointd::UrdfArm::from_urdf_file(argv[1], argv[2], argv[3]);
    const double period_s = std::stod(argv[4]);
    const int substeps = std::stoi(argv[5]);
    const double duration_s = std::stod(argv[6]);
    const std::size_t dof = arm.dof();
    if (static_cast<std::size_t>(argc - 7) != dof) {
      std::fprintf(stderr, "arm_fall: %zu positions given, the chain has %zu joints\n",
                   static_cast<std::size_t>(argc - 7), dof);
      return 2;
    }
    std::array<double, jointd::kMaxJoints> q{}, qd{}, tau{};
    for (std::size_t j = 0; j < dof; ++j) q[j] = std::stod(argv[7 + j]);
    const auto steps = static_cast<long>(duration_s / period_s);
    std::printf("t_s");
    for (const jointd::UrdfJoint& j : arm.joints()) std::printf(" %s", j.name.c_str());
    std::printf("\n");
    for (long k = 0; k <= steps; ++k) {
      std::printf("%.6f", static_cast<double>(k) * period_s);
      for (std::size_t j = 0; j < dof; ++j) std::printf(" %.9f", q[j]);
      std::printf("\n");
      jointd::integrate_arm_rk4(arm, {q.data(), dof}, {qd.data(), dof}, {tau.data(), dof}, period_s, substeps);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arm_fall: %s\n", e.what());
    return 1;
  }
  return 0;
}
