// Uses the installed package as an embedding project would: the paper's combined controller on
// one sample, a CiA 402 RPDO1 frame, and a function of the master's library (so that jointd::can
// links the master, not only the codec's headers). Exit 0 and "consumer: ok" when all agree
// with what jointd's own tests expect; 1 with the difference otherwise.
#include <chrono>
#include <cmath>
#include <cstdio>

#include <jointd/control/controller.hpp>
#include <jointd/hal/can/drive_commissioning.hpp>
#include <jointd/hal/can/pdo_map.hpp>

int main() {
  int failures = 0;
  auto check = [&failures](bool ok, const char* what) {
    if (!ok) {
      std::printf("consumer: wrong %s\n", what);
      ++failures;
    }
  };

  // u = u_ff − k_p·(θ − θ_d) − k_d·(θ̇ − θ̇_d) with k_p = k_d = 10: 0.5 − 10·(0.1 − 0.2) − 10·(0 − 0.3) = 4.5 N·m.
  jointd::Controller controller(jointd::ControllerMode::combined, jointd::PdGains{});
  jointd::TrajectorySample desired;
  desired.position_rad = desired.reference_position_rad = 0.2;
  desired.velocity_rad_s = desired.reference_velocity_rad_s = 0.3;
  desired.feedforward_nm = 0.5;
  const jointd::ControlOutput out = controller.compute(desired, jointd::JointState{0.1, 0.0});
  check(std::abs(out.torque_nm - 4.5) < 1e-12, "combined torque");

  // RPDO1 of node 5: COB-ID 0x205, controlword 0x000F and 450 ‰ (0x01C2), little-endian.
  const auto node = jointd::can::NodeId::from(5);
  check(node.has_value(), "node-ID");
  if (node) {
    const jointd::can::Frame frame = jointd::can::pack_pdo(jointd::can::default_rpdo1(*node),
                                                           {.controlword = 0x000F, .target_torque_permille = 450});
    check(frame.cob_id == 0x205 && frame.dlc == 4, "RPDO1 COB-ID or length");
    check(frame.data[0] == 0x0F && frame.data[1] == 0x00 && frame.data[2] == 0xC2 && frame.data[3] == 0x01,
          "RPDO1 bytes");
  }

  // 0x60C2 for a 1 ms cycle: 1 × 10^−3 s.
  const auto period = jointd::can::interpolation_period(std::chrono::milliseconds(1));
  check(period.has_value() && period->value == 1 && period->exponent == -3, "interpolation period");

  if (failures == 0) std::printf("consumer: ok\n");
  return failures == 0 ? 0 : 1;
}
