#include "model/arm_rk4.hpp"

#include <array>
#include <cassert>

#include "model/joint_array.hpp"

namespace jointd {

void integrate_arm_rk4(ArmDynamics& model, std::span<double> q, std::span<double> qd, std::span<const double> tau,
                       double dt_s, int substeps) noexcept {
  const std::size_t n = model.dof();
  assert(n <= kMaxJoints && q.size() == n && qd.size() == n && tau.size() == n);
  using Stage = std::array<double, kMaxJoints>;
  Stage a1{}, a2{}, a3{}, a4{}, q2{}, v2{}, q3{}, v3{}, q4{}, v4{};
  const auto first = [n](Stage& s) { return std::span<double>(s.data(), n); };
  const double h = dt_s / substeps;
  for (int step = 0; step < substeps; ++step) {
    model.forward_dynamics(q, qd, tau, first(a1));
    for (std::size_t j = 0; j < n; ++j) q2[j] = q[j] + 0.5 * h * qd[j], v2[j] = qd[j] + 0.5 * h * a1[j];
    model.forward_dynamics(first(q2), first(v2), tau, first(a2));
    for (std::size_t j = 0; j < n; ++j) q3[j] = q[j] + 0.5 * h * v2[j], v3[j] = qd[j] + 0.5 * h * a2[j];
    model.forward_dynamics(first(q3), first(v3), tau, first(a3));
    for (std::size_t j = 0; j < n; ++j) q4[j] = q[j] + h * v3[j], v4[j] = qd[j] + h * a3[j];
    model.forward_dynamics(first(q4), first(v4), tau, first(a4));
    for (std::size_t j = 0; j < n; ++j) {
      q[j] += h / 6.0 * (qd[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
      qd[j] += h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
    }
  }
}

}  // namespace jointd
