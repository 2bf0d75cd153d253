#include "control/iterative_learning.hpp"

#include <gtest/gtest.h>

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
