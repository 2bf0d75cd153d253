#include "control/tracking_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace jointd {
namespace {

TEST(TrackingMetrics, HandComputedValues) {
  TrackingMetrics m;
  for (double e : {0.1, -0.3, 0.2, 0.0}) m.add(e);
  EXPECT_EQ(m.count(), 4u);
  EXPECT_DOUBLE_EQ(m.e_max_rad(), 0.3);                                 // eq. 28: max |E|
  EXPECT_DOUBLE_EQ(m.rmse_rad(), std::sqrt((0.01 + 0.09 + 0.04) / 4));  // eq. 29
  EXPECT_DOUBLE_EQ(m.percent_error(1.0), 30.0);                         // eq. 30
  EXPECT_DOUBLE_EQ(m.percent_error(0.5), 60.0);
}

TEST(TrackingMetrics, EmptyAndStillTrajectoriesAreZero) {
  TrackingMetrics m;
  EXPECT_DOUBLE_EQ(m.rmse_rad(), 0.0);
  m.add(0.2);
  EXPECT_DOUBLE_EQ(m.percent_error(0.0), 0.0);
}

}  // namespace
}  // namespace jointd
