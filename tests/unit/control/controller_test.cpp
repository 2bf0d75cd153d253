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

// A pure inertia I = 2 (b = mgl_e = 0): under a constant torque u over h the state moves exactly
// by θ += θ̇·h + u·h²/(2I), θ̇ += u·h/I, which RK4 reproduces to rounding.
const PendulumParams kInertia{2.0, 0.0, 0.0};
constexpr double kH = 0.001;

JointState after(JointState x, double u) {
  return {x.position_rad + x.velocity_rad_s * kH + u * kH * kH / 4.0, x.velocity_rad_s + u * kH / 2.0};
}

TEST(Controller, CompensatedFeedbackActsOnTheStatePredictedOverTheDelay) {
  Controller c(ControllerMode::combined, kGains, {{true, 2}, kInertia, kH});
  TrajectorySample desired{0.0, 0.0, 0.0, 1.0, 0.5, 0.25};  // reference θ_d(t_{k+2}) = 0.5 rad, 0.25 rad/s
  const JointState x{0.1, -0.2};
  // Nothing sent yet: the two torques in flight are zero.
  const ControlOutput u0 = c.compute(desired, x);
  const JointState p0 = after(after(x, 0.0), 0.0);
  EXPECT_NEAR(u0.feedback_nm, -10.0 * (p0.position_rad - 0.5) - 5.0 * (p0.velocity_rad_s - 0.25), 1e-9);
  EXPECT_DOUBLE_EQ(u0.feedforward_nm, 1.0);
  const ControlOutput u1 = c.compute(desired, x);
  const JointState p1 = after(after(x, 0.0), u0.torque_nm);  // oldest first: 0 (never sent), then u0
  EXPECT_NEAR(u1.feedback_nm, -10.0 * (p1.position_rad - 0.5) - 5.0 * (p1.velocity_rad_s - 0.25), 1e-9);
  c.torque_sent(3.0);  // the limiter sent 3 N·m instead of u1
  const ControlOutput u2 = c.compute(desired, x);
  const JointState p2 = after(after(x, u0.torque_nm), 3.0);
  EXPECT_NEAR(u2.feedback_nm, -10.0 * (p2.position_rad - 0.5) - 5.0 * (p2.velocity_rad_s - 0.25), 1e-9);
}

TEST(Controller, CompensationWithoutDelayComparesWithTheReferenceOnly) {
  Controller c(ControllerMode::feedback, kGains, {{true, 0}, kInertia, kH});
  const TrajectorySample desired{1.0, 2.0, 3.0, 4.5, 1.0, 2.0};
  EXPECT_DOUBLE_EQ(c.compute(desired, kMeasured).torque_nm,
                   Controller(ControllerMode::feedback, kGains).compute(desired, kMeasured).torque_nm);
}

}  // namespace
}  // namespace jointd
