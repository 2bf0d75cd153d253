#include "control/iterative_learning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "support/alloc_counter.hpp"

namespace jointd {
namespace {

const PendulumParams kModel{1.0, 1.0, 1.0};
const TrajectorySpec kMove{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 1.0}}};
constexpr std::size_t kTicks = 1000;

std::vector<double> bump(std::size_t centre, double height_rad) {
  std::vector<double> e(kTicks);
  for (std::size_t k = 0; k < kTicks; ++k) {
    const double x = (static_cast<double>(k) - static_cast<double>(centre)) / 30.0;
    e[k] = height_rad * std::exp(-x * x);
  }
  return e;
}

IterativeLearning learner(const LearningSettings& s, int delay_ticks) {
  return IterativeLearning(s, kModel, {10.0, 10.0}, TrajectoryTable(kMove, kModel, 0.001), kTicks, 0.001, delay_ticks);
}

TEST(IterativeLearning, TheCorrectionLeadsTheErrorByTheDelay) {
  LearningSettings s;
  s.repetitions = 2;
  IterativeLearning d0 = learner(s, 0), d3 = learner(s, 3);
  const std::vector<double> e = bump(500, 1e-3);
  d0.learn(e);
  d3.learn(e);
  // The table's cos θ_d differs little over 3 ticks; the shape is shifted by exactly 3 ticks.
  double peak = 0.0;
  for (std::size_t k = 300; k < 700; ++k) {
    EXPECT_NEAR(d3.correction_nm(k), d0.correction_nm(k + 3), 2e-3 * std::abs(d0.correction_nm(500)) + 1e-9) << k;
    peak = std::max(peak, std::abs(d0.correction_nm(k)));
  }
  EXPECT_GT(peak, 1e-3);
  // An arm that lags behind (e < 0) for a while needs more torque: the stiffness term k_p + mgl_e·cos θ_d.
  IterativeLearning lag = learner(s, 0);
  lag.learn(std::vector<double>(kTicks, -1e-3));
  for (std::size_t k = 100; k < 900; ++k) ASSERT_GT(lag.correction_nm(k), 0.0) << k;
  EXPECT_NEAR(lag.correction_nm(100), 1e-3 * (10.0 + 1.0), 1e-6);  // θ_d = 0 there
}

TEST(IterativeLearning, TheCorrectionIsBoundedAndIgnoresNonFiniteErrors) {
  LearningSettings s;
  s.repetitions = 2;
  s.max_correction_nm = 0.5;
  IterativeLearning l = learner(s, 1);
  std::vector<double> e = bump(500, 10.0);  // a huge error
  e[200] = std::numeric_limits<double>::quiet_NaN();
  e[201] = std::numeric_limits<double>::infinity();
  for (int rep = 0; rep < 5; ++rep) l.learn(e);
  double peak = 0.0;
  for (std::size_t k = 0; k < kTicks; ++k) {
    ASSERT_TRUE(std::isfinite(l.correction_nm(k))) << k;
    ASSERT_LE(std::abs(l.correction_nm(k)), 0.5) << k;
    peak = std::max(peak, std::abs(l.correction_nm(k)));
  }
  EXPECT_DOUBLE_EQ(peak, 0.5);
  EXPECT_DOUBLE_EQ(l.correction_nm(kTicks + 10), 0.0);
}

TEST(IterativeLearning, LearningAndReadingAllocateNothing) {
  LearningSettings s;
  s.repetitions = 2;
  IterativeLearning l = learner(s, 1);
  const std::vector<double> e = bump(500, 1e-3);
  double sum = 0.0;
  test::start_counting_allocations();
  l.learn(e);
  for (std::size_t k = 0; k < kTicks; ++k) sum += l.correction_nm(k);
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace jointd

#include <iostream>
#include <random>

#include "config/simulation_config.hpp"
#include "sim/simulator.hpp"

namespace jointd {
namespace {

// The error that learn() sees carries encoder-like noise (σ = 1e-4 rad); the E_max reported is
// the true one. The simulator itself has no noise, so the repetitions are driven here.
std::vector<double> learning_with_noisy_error(double q_filter_cutoff_hz, double gain, double noise_rad,
                                              int repetitions) {
  SimRun run;
  for (const SimRun& r : load_simulation_config("config/adaptive.yaml"))
    if (r.scenario == "learning") run = r;
  run.learning.q_filter_cutoff_hz = q_filter_cutoff_hz;
  run.learning.learning_gain = gain;
  const SimJoint& j = run.joints.at(0);
  const std::size_t ticks = run_ticks(run);
  std::vector<IterativeLearning> learners;
  learners.emplace_back(run.learning, j.model, j.gains, TrajectoryTable(j.trajectory, j.model, run.control_period_s),
                        ticks, run.control_period_s, run.delay_ticks);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, noise_rad);
  std::vector<double> e_max, error(ticks);
  for (int rep = 0; rep < repetitions; ++rep) {
    const SimResult r = simulate(run, true, &learners);
    e_max.push_back(r.joints[0].metrics.e_max_rad());
    for (std::size_t k = 0; k < ticks; ++k) error[k] = r.ticks[k].joints[0].error_rad() + n(rng);
    learners[0].learn(error);
  }
  return e_max;
}

TEST(IterativeLearning, WithANoisyErrorTheLearningHoversAroundTheGoal) {
  // Printed for docs/beyond-the-paper.md. Asserted for Q = 20 Hz, γ = 1: from repetition 4 on
  // E_max stays below 2.5e-3 rad and its mean over repetitions 11–20 below 1e-3 rad (without the
  // error's smoothing before P̂⁻¹ it stalled at 1e-2).
  for (const double fc : {20.0, 50.0})
    for (const double gain : {1.0, 0.5}) {
      const std::vector<double> e = learning_with_noisy_error(fc, gain, 1e-4, 20);
      double mean_late = 0.0;
      for (std::size_t r = 10; r < 20; ++r) mean_late += e[r] / 10.0;
      std::cout << "noisy error, Q " << fc << " Hz, gain " << gain << ": E_max per repetition";
      for (double v : e) std::cout << " " << v;
      std::cout << "; mean of 11-20 " << mean_late << "\n";
      if (fc == 20.0 && gain == 1.0) {
        EXPECT_LE(*std::max_element(e.begin() + 3, e.end()), 2.5e-3);
        EXPECT_LE(mean_late, 1e-3);
      }
    }
}

}  // namespace
}  // namespace jointd
