// What the arm model costs: one inverse dynamics sample (RNE + friction: what building a
// feedforward table costs per sample and joint set), one forward dynamics (M, C·q̇, g and the
// Cholesky solve), and one RK4 step of the coupled plant (four forward dynamics), for the paper's
// pendulum as PendulumArm and as a URDF, the two-link arm and the six-joint arm (config/*.urdf);
// and the delay compensation's prediction over one tick of delay (the tick's per-tick cost with
// `compensation: {delay_ticks: 1}`: one RK4 integration of ArmPredictor::kSubsteps steps).
// States vary per iteration so that KDL's per-joint pose cache does not help. Figures:
// docs/performance.md, "The arm model".
#include <benchmark/benchmark.h>

#include <array>
#include <memory>
#include <string>

#include "control/arm_predictor.hpp"
#include "model/arm_rk4.hpp"
#include "model/pendulum_arm.hpp"
#include "model/urdf_arm.hpp"

namespace {

using namespace jointd;

std::unique_ptr<ArmDynamics> make_arm(int which) {
  const std::string dir = JOINTD_CONFIG_DIR;
  switch (which) {
    case 0: return std::make_unique<PendulumArm>(std::vector<PendulumParams>{{1.0, 1.0, 1.0}});
    case 1: return UrdfArm::from_urdf_file(dir + "/pendulum.urdf", "base_link", "pendulum").clone();
    case 2: return UrdfArm::from_urdf_file(dir + "/two-link.urdf", "base_link", "tool").clone();
    default: return UrdfArm::from_urdf_file(dir + "/arm.urdf", "base_link", "tool0").clone();
  }
}

const char* label(int which) {
  static constexpr std::array<const char*, 4> labels{"PendulumArm, 1 joint", "pendulum.urdf, 1 joint",
                                                     "two-link.urdf, 2 joints", "arm.urdf (UR5), 6 joints"};
  return labels[static_cast<std::size_t>(which)];
}

struct Sample {
  std::array<double, 6> q{0.1, -0.5, 0.7, 0.2, -0.3, 0.4}, qd{0.5, 0.4, -0.3, 0.2, 0.1, -0.6}, qdd{1, 2, 3, 4, 5, 6},
      out{};
  void vary() noexcept {
    q[0] += 1e-6;
    if (q[0] > 1.0) q[0] = 0.0;
  }
};

std::span<double> first(std::array<double, 6>& a, std::size_t n) { return {a.data(), n}; }

void BM_InverseDynamics(benchmark::State& state) {
  auto arm = make_arm(static_cast<int>(state.range(0)));
  const std::size_t n = arm->dof();
  Sample s;
  for (auto _ : state) {
    arm->inverse_dynamics(first(s.q, n), first(s.qd, n), first(s.qdd, n), first(s.out, n));
    benchmark::DoNotOptimize(s.out);
    s.vary();
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void BM_ForwardDynamics(benchmark::State& state) {
  auto arm = make_arm(static_cast<int>(state.range(0)));
  const std::size_t n = arm->dof();
  Sample s;
  for (auto _ : state) {
    arm->forward_dynamics(first(s.q, n), first(s.qd, n), first(s.qdd, n), first(s.out, n));
    benchmark::DoNotOptimize(s.out);
    s.vary();
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void BM_PlantRk4Step(benchmark::State& state) {
  auto arm = make_arm(static_cast<int>(state.range(0)));
  const std::size_t n = arm->dof();
  Sample s;
  for (auto _ : state) {
    integrate_arm_rk4(*arm, first(s.q, n), first(s.qd, n), first(s.qdd, n), 0.001, 1);
    benchmark::DoNotOptimize(s.q);
    s.vary();
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

void BM_PredictOneTick(benchmark::State& state) {
  auto arm = make_arm(static_cast<int>(state.range(0)));
  const std::size_t n = arm->dof();
  ArmPredictor predictor(*arm, 1, 0.001);
  std::array<JointState, 6> measured{}, predicted{};
  const std::array<double, 6> torque{1, 2, 3, 4, 5, 6};
  for (auto _ : state) {
    predictor.predict({measured.data(), n}, {predicted.data(), n});
    predictor.sent({torque.data(), n});
    benchmark::DoNotOptimize(predicted);
    measured[0].position_rad = measured[0].position_rad > 1.0 ? 0.0 : measured[0].position_rad + 1e-6;
  }
  state.SetLabel(label(static_cast<int>(state.range(0))));
}

BENCHMARK(BM_InverseDynamics)->DenseRange(0, 3);
BENCHMARK(BM_ForwardDynamics)->DenseRange(0, 3);
BENCHMARK(BM_PlantRk4Step)->DenseRange(0, 3);
BENCHMARK(BM_PredictOneTick)->DenseRange(0, 3);

}  // namespace
