#include "trajectory/arm_tables.hpp"

#include <algorithm>

#include "model/pendulum_arm.hpp"

namespace jointd {

namespace {

// Entry i of a path, the last one past its end (the joint holds its target).
std::size_t clamp_index(const HalfPeriodPath& p, std::size_t i) noexcept {
  return std::min(i, p.position_rad.size() - 1);
}

}  // namespace

HalfPeriodPath half_period_path(const TrajectorySpec& spec, double period_s) {
  const std::size_t ticks = trajectory_ticks(spec, period_s);
  // The kinematics alone: a table at half the period of a model without inertia, damping or
  // gravity (its feedforward is zero and unused).
  const TrajectoryTable half(spec, PendulumParams{0.0, 0.0, 0.0}, period_s / 2.0);
  HalfPeriodPath path;
  path.max_excursion_rad = spec.max_excursion_rad();
  const std::size_t n = 2 * (ticks - 1) + 1;
  path.position_rad.reserve(n);
  path.velocity_rad_s.reserve(n);
  path.acceleration_rad_s2.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The last entry is the table's held sample: the target exactly, at rest.
    const TrajectorySample& s = half.at(i + 1 < n ? i : half.size());
    path.position_rad.push_back(s.position_rad);
    path.velocity_rad_s.push_back(s.velocity_rad_s);
    path.acceleration_rad_s2.push_back(s.acceleration_rad_s2);
  }
  return path;
}

std::vector<TrajectoryTable> arm_feedforward_tables(const std::vector<HalfPeriodPath>& paths, ArmDynamics& arm,
                                                    double period_s, HoldCompensation compensation) {
  const std::size_t dof = paths.size();
  std::size_t halves = 0;
  for (const HalfPeriodPath& p : paths) halves = std::max(halves, p.position_rad.size());
  const std::size_t ticks = (halves + 1) / 2;
  const std::size_t d = compensation.enabled ? static_cast<std::size_t>(compensation.delay_ticks) : 0;

  std::vector<double> q(dof), qd(dof), qdd(dof), tau(dof), mean(dof);
  // τ_ID of all joints at half-period instant i, into tau.
  auto inverse_dynamics_at = [&](std::size_t i) {
    for (std::size_t j = 0; j < dof; ++j) {
      const std::size_t at = clamp_index(paths[j], i);
      q[j] = paths[j].position_rad[at];
      qd[j] = paths[j].velocity_rad_s[at];
      qdd[j] = paths[j].acceleration_rad_s2[at];
    }
    arm.inverse_dynamics(q, qd, qdd, tau);
  };

  std::vector<std::vector<TrajectorySample>> samples(dof);
  for (auto& s : samples) s.reserve(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    const std::size_t now = 2 * k, ahead = 2 * (k + d);
    if (compensation.enabled) {
      // Simpson's rule over [t_{k+d}, t_{k+d+1}]: the ends weigh 1, the midpoint 4.
      std::fill(mean.begin(), mean.end(), 0.0);
      for (std::size_t m = 0; m < 3; ++m) {
        inverse_dynamics_at(ahead + m);
        const double w = m == 1 ? 4.0 / 6.0 : 1.0 / 6.0;
        for (std::size_t j = 0; j < dof; ++j) mean[j] += w * tau[j];
      }
    } else {
      inverse_dynamics_at(now);
      mean = tau;
    }
    for (std::size_t j = 0; j < dof; ++j) {
      const HalfPeriodPath& p = paths[j];
      const std::size_t i = clamp_index(p, now), r = clamp_index(p, ahead);
      TrajectorySample s;
      s.position_rad = p.position_rad[i];
      s.velocity_rad_s = p.velocity_rad_s[i];
      s.acceleration_rad_s2 = p.acceleration_rad_s2[i];
      s.feedforward_nm = mean[j];
      s.reference_position_rad = p.position_rad[r];
      s.reference_velocity_rad_s = p.velocity_rad_s[r];
      samples[j].push_back(s);
    }
  }
  // The sample held after the end: every joint at rest at its target, the arm's g(q) to hold it.
  for (std::size_t j = 0; j < dof; ++j) q[j] = paths[j].position_rad.back();
  arm.gravity(q, tau);
  std::vector<TrajectoryTable> tables;
  tables.reserve(dof);
  for (std::size_t j = 0; j < dof; ++j) {
    samples[j].back() = {q[j], 0.0, 0.0, tau[j], q[j], 0.0, IntervalMean{}};
    tables.emplace_back(std::move(samples[j]), period_s, paths[j].max_excursion_rad);
  }
  return tables;
}

std::vector<TrajectoryTable> build_arm_tables(const std::vector<TrajectorySpec>& specs, ArmDynamics& arm,
                                              double period_s, HoldCompensation compensation) {
  std::vector<TrajectoryTable> tables;
  if (const auto* pendulums = dynamic_cast<const PendulumArm*>(&arm)) {
    for (std::size_t j = 0; j < specs.size(); ++j)
      tables.emplace_back(specs[j], pendulums->joint(j), period_s, compensation);
    return tables;
  }
  std::vector<HalfPeriodPath> paths;
  paths.reserve(specs.size());
  for (const TrajectorySpec& s : specs) paths.push_back(half_period_path(s, period_s));
  return arm_feedforward_tables(paths, arm, period_s, compensation);
}

}  // namespace jointd
