// UrdfArm against closed forms: the planar two-link arm (config/two-link.urdf) against the double
// pendulum's M, C·q̇ and g; the paper's pendulum as a URDF (config/pendulum.urdf) against
// PendulumArm; every error a URDF can have; no allocation after construction.

#include "model/urdf_arm.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "model/arm_rk4.hpp"
#include "model/pendulum.hpp"
#include "model/pendulum_arm.hpp"
#include "support/alloc_counter.hpp"
#include "support/malloc_counter.hpp"

namespace jointd {
namespace {

constexpr double kG = 9.81;
constexpr double kPi = 3.141592653589793;

UrdfArm two_link() { return UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "tool"); }

// config/two-link.urdf: link1 l1 = 0.5 m, m1 = 2 kg, c1 = 0.25 m, I1 = 0.05 kg·m² about y at its
// centre of mass; link2 m2 = 1 kg, c2 = 0.2 m, I2 = 0.02 kg·m²; q measured from hanging down.
struct DoublePendulum {
  double l1 = 0.5, m1 = 2.0, c1 = 0.25, i1 = 0.05, m2 = 1.0, c2 = 0.2, i2 = 0.02;

  std::array<double, 4> mass(double q2) const {
    const double m12 = i2 + m2 * (c2 * c2 + l1 * c2 * std::cos(q2));
    return {i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * std::cos(q2)), m12, m12,
            i2 + m2 * c2 * c2};
  }
  std::array<double, 2> coriolis(double q2, double qd1, double qd2) const {
    const double h = m2 * l1 * c2 * std::sin(q2);
    return {-h * (2 * qd1 * qd2 + qd2 * qd2), h * qd1 * qd1};
  }
  std::array<double, 2> gravity(double q1, double q2) const {
    const double g12 = m2 * c2 * kG * std::sin(q1 + q2);
    return {(m1 * c1 + m2 * l1) * kG * std::sin(q1) + g12, g12};
  }
};

struct State {
  std::array<double, 2> q, qd, qdd;
};

std::vector<State> random_states(std::size_t n) {
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> position(-kPi, kPi), velocity(-4.0, 4.0), acceleration(-20.0, 20.0);
  std::vector<State> states(n);
  for (State& s : states)
    s = {{position(rng), position(rng)}, {velocity(rng), velocity(rng)}, {acceleration(rng), acceleration(rng)}};
  return states;
}

TEST(UrdfArm, TwoLinkJointsInChainOrderWithTheirLimitsAndDamping) {
  const UrdfArm arm = two_link();
  ASSERT_EQ(arm.dof(), 2u);
  const auto& joints = arm.joints();
  EXPECT_EQ(joints[0].name, "shoulder");
  EXPECT_EQ(joints[1].name, "elbow");
  EXPECT_EQ(joints[0].type, UrdfJointType::revolute);
  EXPECT_DOUBLE_EQ(joints[0].lower_rad, -kPi);
  EXPECT_DOUBLE_EQ(joints[0].upper_rad, kPi);
  EXPECT_DOUBLE_EQ(joints[0].velocity_rad_s, 5.0);
  EXPECT_DOUBLE_EQ(joints[0].effort_nm, 60.0);
  EXPECT_DOUBLE_EQ(joints[1].effort_nm, 30.0);
  EXPECT_DOUBLE_EQ(joints[0].damping_nms, 0.5);
  EXPECT_DOUBLE_EQ(joints[1].damping_nms, 0.5);
  EXPECT_DOUBLE_EQ(joints[1].friction_nm, 0.0);
}

TEST(UrdfArm, TwoLinkMassCoriolisAndGravityEqualTheDoublePendulum) {
  UrdfArm arm = two_link();
  const DoublePendulum dp;
  for (const State& s : random_states(300)) {
    std::array<double, 4> m{};
    std::array<double, 2> c{}, g{};
    arm.mass_matrix(s.q, m);
    arm.coriolis(s.q, s.qd, c);
    arm.gravity(s.q, g);
    const auto m_ref = dp.mass(s.q[1]);
    const auto c_ref = dp.coriolis(s.q[1], s.qd[0], s.qd[1]);
    const auto g_ref = dp.gravity(s.q[0], s.q[1]);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(m[i], m_ref[i], 1e-12) << "M[" << i << "]";
    for (std::size_t j = 0; j < 2; ++j) {
      EXPECT_NEAR(c[j], c_ref[j], 1e-12) << "C·q̇[" << j << "]";
      EXPECT_NEAR(g[j], g_ref[j], 1e-12) << "g[" << j << "]";
    }
  }
}

TEST(UrdfArm, TwoLinkInverseDynamicsIsMassTimesAccelerationPlusCoriolisGravityAndDamping) {
  UrdfArm arm = two_link();
  const DoublePendulum dp;
  for (const State& s : random_states(300)) {
    std::array<double, 2> tau{};
    arm.inverse_dynamics(s.q, s.qd, s.qdd, tau);
    const auto m = dp.mass(s.q[1]);
    const auto c = dp.coriolis(s.q[1], s.qd[0], s.qd[1]);
    const auto g = dp.gravity(s.q[0], s.q[1]);
    for (std::size_t j = 0; j < 2; ++j) {
      const double expected = m[2 * j] * s.qdd[0] + m[2 * j + 1] * s.qdd[1] + c[j] + g[j] + 0.5 * s.qd[j];
      EXPECT_NEAR(tau[j], expected, 1e-12) << "joint " << j;
    }
  }
}

TEST(UrdfArm, TwoLinkForwardDynamicsUndoesInverseDynamics) {
  UrdfArm arm = two_link();
  for (const State& s : random_states(300)) {
    std::array<double, 2> tau{}, qdd{};
    arm.inverse_dynamics(s.q, s.qd, s.qdd, tau);
    arm.forward_dynamics(s.q, s.qd, tau, qdd);
    for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(qdd[j], s.qdd[j], 1e-9) << "joint " << j;
  }
}

TEST(UrdfArm, PendulumUrdfEqualsThePapersPendulum) {
  UrdfArm urdf = UrdfArm::from_urdf_file("config/pendulum.urdf", "base_link", "pendulum");
  PendulumArm paper({PendulumParams{1.0, 1.0, 1.0}});
  ASSERT_EQ(urdf.dof(), 1u);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> position(-kPi, kPi), velocity(-4.0, 4.0), acceleration(-20.0, 20.0);
  for (int i = 0; i < 300; ++i) {
    const std::array<double, 1> q{position(rng)}, qd{velocity(rng)}, x{acceleration(rng)};
    std::array<double, 1> a{}, b{};
    urdf.inverse_dynamics(q, qd, x, a);
    paper.inverse_dynamics(q, qd, x, b);
    EXPECT_NEAR(a[0], b[0], 1e-12) << "inverse at q = " << q[0];
    urdf.gravity(q, a);
    paper.gravity(q, b);
    EXPECT_NEAR(a[0], b[0], 1e-12) << "gravity at q = " << q[0];
    urdf.forward_dynamics(q, qd, x, a);  // x as a torque
    paper.forward_dynamics(q, qd, x, b);
    EXPECT_NEAR(a[0], b[0], 1e-12) << "forward at q = " << q[0];
  }
}

TEST(PendulumArm, IsThePendulumOfModelPendulumPerJoint) {
  const std::vector<PendulumParams> joints{{1.0, 1.0, 1.0}, {0.5, 0.2, 3.0}};
  PendulumArm arm(joints);
  const std::array<double, 2> q{0.3, -1.2}, qd{0.7, 2.0}, x{-3.0, 5.0};
  std::array<double, 2> out{};
  arm.inverse_dynamics(q, qd, x, out);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(out[j], inverse_dynamics_nm(joints[j], q[j], qd[j], x[j]));
  arm.gravity(q, out);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(out[j], joints[j].gravity_torque_nm * std::sin(q[j]));
  arm.forward_dynamics(q, qd, x, out);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(out[j], acceleration_rad_s2(joints[j], JointState{q[j], qd[j]}, x[j]));
}

TEST(UrdfArm, GravityVectorIsTheOneGiven) {
  // Gravity up: the pendulum's holding torque changes sign.
  UrdfArm arm = UrdfArm::from_urdf_file("config/pendulum.urdf", "base_link", "pendulum", GravityVector{0, 0, 9.81});
  const std::array<double, 1> q{0.4};
  std::array<double, 1> g{};
  arm.gravity(q, g);
  EXPECT_NEAR(g[0], -std::sin(0.4), 1e-12);
}

std::string pendulum_with_joint(const std::string& joint_type, const std::string& extra = "") {
  return R"(<robot name="r"><link name="base_link"/>
    <joint name="j1" type=")" +
         joint_type + R"("><parent link="base_link"/><child link="l1"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/>)" +
         extra + R"(</joint>
    <link name="l1"><inertial><origin xyz="0 0 -1"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)";
}

TEST(UrdfArm, CoulombFrictionIsSmoothedByTanh) {
  UrdfArm arm = UrdfArm::from_urdf_string(
      pendulum_with_joint("continuous", R"(<dynamics damping="0.3" friction="2.0"/>)"), "base_link", "l1");
  EXPECT_EQ(arm.joints()[0].type, UrdfJointType::continuous);
  EXPECT_EQ(arm.joints()[0].lower_rad, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(arm.joints()[0].upper_rad, std::numeric_limits<double>::infinity());
  const double eps = UrdfArm::kCoulombSmoothing_rad_s;
  for (const double v : {0.0, eps, -eps, 3 * eps, 1.0}) {
    const std::array<double, 1> qd{v};
    std::array<double, 1> f{};
    arm.friction(qd, f);
    EXPECT_DOUBLE_EQ(f[0], 0.3 * v + 2.0 * std::tanh(v / eps)) << "at " << v << " rad/s";
  }
  // The same friction in the inverse and the forward dynamics.
  const std::array<double, 1> q{0.2}, qd{0.05}, qdd{1.5};
  std::array<double, 1> tau{}, back{};
  arm.inverse_dynamics(q, qd, qdd, tau);
  arm.forward_dynamics(q, qd, tau, back);
  EXPECT_NEAR(back[0], qdd[0], 1e-12);
}

TEST(UrdfArm, ACloneAndAMovedArmComputeTheSame) {
  UrdfArm arm = two_link();
  std::unique_ptr<ArmDynamics> copy = arm.clone();
  UrdfArm moved = std::move(arm);
  const std::array<double, 2> q{0.3, -0.8}, qd{1.0, -2.0}, qdd{3.0, 4.0};
  std::array<double, 2> a{}, b{};
  moved.inverse_dynamics(q, qd, qdd, a);
  copy->inverse_dynamics(q, qd, qdd, b);
  EXPECT_EQ(a, b);
  moved.forward_dynamics(q, qd, qdd, a);
  copy->forward_dynamics(q, qd, qdd, b);
  EXPECT_EQ(a, b);
}

TEST(UrdfArm, SixJointArmLoadsInChainOrderAndIsConsistent) {
  UrdfArm arm = UrdfArm::from_urdf_file("config/arm.urdf", "base_link", "tool0");
  ASSERT_EQ(arm.dof(), 6u);
  const std::array<const char*, 6> names{"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(arm.joints()[j].name, names[j]);
  EXPECT_DOUBLE_EQ(arm.joints()[1].effort_nm, 150.0);
  EXPECT_DOUBLE_EQ(arm.joints()[5].effort_nm, 28.0);
  // Stretched out horizontally (q = 0), the base joint (vertical axis) holds nothing and the
  // shoulder holds every link beyond it: Σ m·g·(horizontal distance of its centre of mass).
  const std::array<double, 6> zero{};
  std::array<double, 6> g{};
  arm.gravity(zero, g);
  EXPECT_NEAR(g[0], 0.0, 1e-12);
  const double moment = 8.393 * 0.2125 + 2.275 * (0.425 + 0.24225) + (1.219 + 1.219 + 0.1879) * (0.425 + 0.39225);
  EXPECT_NEAR(std::abs(g[1]), kG * moment, 1e-9);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    std::array<double, 6> q{}, qd{}, qdd{}, tau{}, back{};
    for (std::size_t j = 0; j < 6; ++j) q[j] = u(rng), qd[j] = u(rng), qdd[j] = 5 * u(rng);
    arm.inverse_dynamics(q, qd, qdd, tau);
    arm.forward_dynamics(q, qd, tau, back);
    for (std::size_t j = 0; j < 6; ++j) EXPECT_NEAR(back[j], qdd[j], 1e-8) << "joint " << j;
  }
}

TEST(ArmRk4, APendulumArmStepsExactlyAsTheSingleJointIntegrator) {
  const std::vector<PendulumParams> joints{{1.0, 1.0, 1.0}, {0.5, 0.2, 3.0}};
  PendulumArm arm(joints);
  std::array<double, 2> q{0.3, -1.2}, qd{0.7, 2.0};
  const std::array<double, 2> tau{1.5, -0.5};
  JointState x0{q[0], qd[0]}, x1{q[1], qd[1]};
  for (int i = 0; i < 100; ++i) {
    integrate_arm_rk4(arm, q, qd, tau, 0.001, 3);
    x0 = integrate_rk4(joints[0], x0, tau[0], 0.001, 3);
    x1 = integrate_rk4(joints[1], x1, tau[1], 0.001, 3);
  }
  EXPECT_EQ(q[0], x0.position_rad);
  EXPECT_EQ(qd[0], x0.velocity_rad_s);
  EXPECT_EQ(q[1], x1.position_rad);
  EXPECT_EQ(qd[1], x1.velocity_rad_s);
}

TEST(ArmRk4, TheTwoLinkArmWithoutDampingKeepsItsEnergy) {
  // Released from rest at q = (1, −0.5) under zero torque and zero damping, the energy stays.
  const std::string urdf = [] {
    std::ifstream in("config/two-link.urdf");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t at; (at = text.find(R"(damping="0.5")")) != std::string::npos;)
      text.replace(at, 13, R"(damping="0")");
    return text;
  }();
  UrdfArm arm = UrdfArm::from_urdf_string(urdf, "base_link", "tool");
  const DoublePendulum dp;
  const auto energy = [&](const std::array<double, 2>& q, const std::array<double, 2>& qd) {
    const auto m = dp.mass(q[1]);
    const double kinetic = 0.5 * (m[0] * qd[0] * qd[0] + 2 * m[1] * qd[0] * qd[1] + m[3] * qd[1] * qd[1]);
    const double potential =
        -(dp.m1 * dp.c1 + dp.m2 * dp.l1) * kG * std::cos(q[0]) - dp.m2 * dp.c2 * kG * std::cos(q[0] + q[1]);
    return kinetic + potential;
  };
  std::array<double, 2> q{1.0, -0.5}, qd{0.0, 0.0};
  const std::array<double, 2> tau{0.0, 0.0};
  const double e0 = energy(q, qd);
  for (int i = 0; i < 2000; ++i) integrate_arm_rk4(arm, q, qd, tau, 0.001, 1);
  EXPECT_NEAR(energy(q, qd), e0, 1e-8);
  EXPECT_GT(std::abs(qd[0]) + std::abs(qd[1]), 0.1);  // it did move
}

// ---- errors: each names the file (or source) and the element

void expect_error(const std::function<void()>& build, const std::vector<std::string>& parts) {
  try {
    build();
    ADD_FAILURE() << "no UrdfError";
  } catch (const UrdfError& e) {
    for (const auto& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(UrdfArmErrors, MissingFile) {
  expect_error([] { UrdfArm::from_urdf_file("config/no-such.urdf", "base_link", "tool"); },
               {"cannot read URDF file 'config/no-such.urdf'", "No such file"});
}

TEST(UrdfArmErrors, NotXmlOrNotARobot) {
  expect_error([] { UrdfArm::from_urdf_file("config/sim.yaml", "base_link", "tool"); },
               {"config/sim.yaml is not a valid URDF: "});
  expect_error(
      [] {
        UrdfArm::from_urdf_string("<robot name='r'><link name='a'/><link name='b'/></robot>", "a", "b", {},
                                  "two-roots.urdf");
      },
      {"two-roots.urdf is not a valid URDF: "});
}

TEST(UrdfArmErrors, LinkNotFoundNamesTheLinks) {
  expect_error(
      [] { UrdfArm::from_urdf_file("config/two-link.urdf", "base", "tool"); },
      {"config/two-link.urdf: base_link 'base' is no link of robot 'two_link'", "base_link, link1, link2, tool"});
  expect_error([] { UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "gripper"); },
               {"tip_link 'gripper' is no link"});
}

TEST(UrdfArmErrors, TipNotBelowBase) {
  expect_error([] { UrdfArm::from_urdf_file("config/two-link.urdf", "link2", "link1"); },
               {"config/two-link.urdf: tip_link 'link1' is not below base_link 'link2'", "root link: 'base_link'"});
}

TEST(UrdfArmErrors, NoDrivenJointBetweenBaseAndTip) {
  expect_error([] { UrdfArm::from_urdf_file("config/two-link.urdf", "link2", "tool"); },
               {"no revolute or continuous joint between base_link 'link2' and tip_link 'tool'"});
  expect_error([] { UrdfArm::from_urdf_file("config/two-link.urdf", "tool", "tool"); },
               {"no revolute or continuous joint"});
}

TEST(UrdfArmErrors, JointTypesNotDriven) {
  for (const std::string type : {"prismatic", "floating", "planar"})
    expect_error([&] { UrdfArm::from_urdf_string(pendulum_with_joint(type), "base_link", "l1", {}, "x.urdf"); },
                 {"x.urdf: joint 'j1' is " + type, "revolute and continuous joints only"});
}

TEST(UrdfArmErrors, BadDynamicsAndLimits) {
  expect_error(
      [] {
        UrdfArm::from_urdf_string(pendulum_with_joint("revolute", R"(<dynamics damping="-1"/>)"), "base_link", "l1", {},
                                  "x.urdf");
      },
      {"x.urdf: joint 'j1': <dynamics damping> and <dynamics friction> must be finite and >= 0"});
  std::string zero_effort = pendulum_with_joint("revolute");
  zero_effort.replace(zero_effort.find(R"(effort="1")"), 10, R"(effort="0")");
  expect_error([&] { UrdfArm::from_urdf_string(zero_effort, "base_link", "l1", {}, "x.urdf"); },
               {"x.urdf: joint 'j1': <limit velocity> and <limit effort> must be > 0"});
}

TEST(UrdfArmErrors, AJointThatMovesNoMassHasNoForwardDynamics) {
  // A link without <inertial> is massless: fine inside a chain, but not as all a joint moves.
  const std::string massless = R"(<robot name="r"><link name="base_link"/>
    <joint name="j1" type="revolute"><parent link="base_link"/><child link="l1"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint><link name="l1"/></robot>)";
  expect_error([&] { UrdfArm::from_urdf_string(massless, "base_link", "l1", {}, "m.urdf"); },
               {"m.urdf: the mass matrix of the chain 'base_link' → 'l1' at q = 0 is not positive definite"});
}

TEST(UrdfArm, AMasslessLinkInsideTheChainIsFine) {
  // A massless link between two joints (two joints on one axis point, as a wrist has).
  const std::string urdf = R"(<robot name="r"><link name="base_link"/>
    <joint name="j1" type="revolute"><parent link="base_link"/><child link="hub"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint><link name="hub"/>
    <joint name="j2" type="revolute"><parent link="hub"/><child link="l2"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <link name="l2"><inertial><origin xyz="0 0 -1"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link></robot>)";
  UrdfArm arm = UrdfArm::from_urdf_string(urdf, "base_link", "l2");
  EXPECT_EQ(arm.dof(), 2u);
}

TEST(UrdfArm, NeitherAllocatesNorFreesAfterConstruction) {
  UrdfArm arm = UrdfArm::from_urdf_file("config/arm.urdf", "base_link", "tool0");
  std::array<double, 6> q{0.1, -0.5, 0.7, 0.2, -0.3, 0.4}, qd{0.5, 0.4, -0.3, 0.2, 0.1, -0.6}, qdd{1, 2, 3, 4, 5, 6};
  std::array<double, 6> out{};
  std::array<double, 36> m{};
  test::start_counting_allocations();
  test::start_counting_mallocs();
  for (int i = 0; i < 10; ++i) {
    arm.inverse_dynamics(q, qd, qdd, out);
    arm.gravity(q, out);
    arm.forward_dynamics(q, qd, qdd, out);
    arm.mass_matrix(q, m);
    arm.coriolis(q, qd, out);
    q[0] += 0.01;
  }
  const std::size_t mallocs = test::stop_counting_mallocs();
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.deallocations, 0u);
  if (test::malloc_counting_available()) {
    EXPECT_EQ(mallocs, 0u);
  }
}

}  // namespace
}  // namespace jointd
