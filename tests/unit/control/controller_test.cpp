#include "control/controller.hpp"

#include <gtest/gtest.h>

namespace jointd {
namespace {

const TrajectorySample kDesired{1.0, 2.0, 3.0, 4.5};
const JointState kMeasured{0.9, 2.5};
const PdGains kGains{10.0, 5.0};

TEST(Controller, FeedbackIsPd) {
  const ControlOutput u = Controller(ControllerMode::feedback, kGains).compute(kDesired, kMeasured);
  // −10·(0.9 − 1.0) − 5·(2.5 − 2.0) = 1.0 − 2.5
  EXPECT_DOUBLE_EQ(u.feedback_nm, -1.5);
  EXPECT_DOUBLE_EQ(u.feedforward_nm, 0.0);
  EXPECT_DOUBLE_EQ(u.torque_nm, -1.5);
}

TEST(Controller, FeedforwardIsTheTablesTorque) {
  const ControlOutput u = Controller(ControllerMode::feedforward, kGains).compute(kDesired, kMeasured);
  EXPECT_DOUBLE_EQ(u.feedforward_nm, 4.5);
  EXPECT_DOUBLE_EQ(u.feedback_nm, 0.0);
  EXPECT_DOUBLE_EQ(u.torque_nm, 4.5);
}

TEST(Controller, CombinedIsTheSum) {
  const ControlOutput u = Controller(ControllerMode::combined, kGains).compute(kDesired, kMeasured);
  EXPECT_DOUBLE_EQ(u.feedforward_nm, 4.5);
  EXPECT_DOUBLE_EQ(u.feedback_nm, -1.5);
  EXPECT_DOUBLE_EQ(u.torque_nm, 3.0);
}

TEST(Controller, ModeNamesRoundTrip) {
  for (ControllerMode m : {ControllerMode::feedback, ControllerMode::feedforward, ControllerMode::combined})
    EXPECT_EQ(controller_mode_from_string(to_string(m)), m);
  EXPECT_FALSE(controller_mode_from_string("pid").has_value());
}

TEST(Controller, CompensatedFeedbackComparesTheStateGivenWithTheReference) {
  // The caller passes the state predicted at t_{k+d} (control/arm_predictor.hpp).
  const TrajectorySample desired{1.0, 2.0, 3.0, 4.5, 0.5, 0.25};  // reference θ_d(t_{k+d}) = 0.5 rad, 0.25 rad/s
  const ControlOutput u = Controller(ControllerMode::combined, kGains, true).compute(desired, kMeasured);
  EXPECT_DOUBLE_EQ(u.feedback_nm, -10.0 * (0.9 - 0.5) - 5.0 * (2.5 - 0.25));
  EXPECT_DOUBLE_EQ(u.feedforward_nm, 4.5);
}

}  // namespace
}  // namespace jointd
