// jointd's loop and the offline simulator run one control step (control/control_step.hpp): on the
// in-process lock-step plant the loop's telemetry must equal simulate()'s tick record, column by
// column, tick by tick — the paper's run, a saturating and rate-limited one, a delayed one, an
// adaptive one.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/simulation_config.hpp"
#include "daemon/loop_config.hpp"
#include "hal/sim/sim_bus.hpp"
#include "sim/simulator.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

constexpr double kTolerance = 1e-12;

// One joint, the paper's arm and gains; `joint_extra` adds keys to the joint, `extra` at the top.
std::string config_text(const std::string& plant_inertia, int delay_ticks, const std::string& joint_extra,
                        double duration_s, const std::string& extra = "") {
  return extra + "controller: combined\ncontrol_period_s: 0.001\nhold_s: 0.2\non_complete: quick_stop\n"
         "realtime: {policy: ignore, priority: 80}\noverrun: {max_consecutive: 0, max_in_window: 0}\n"
         "telemetry: {ring_capacity_samples: 8192}\nbackend: sim\n"
         "sim: {delay_ticks: " + std::to_string(delay_ticks) + ", plant_substeps: 10}\n"
         "joints:\n  - name: shoulder\n"
         "    plant: {inertia_kgm2: " + plant_inertia + ", damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}\n" + joint_extra +
         "    trajectory:\n      torque_limit_policy: saturate\n"
         "      moves: [{target_rad: 1.0, duration_s: " + std::to_string(duration_s) + ", dwell_s: 0.3}]\n";
}

// The loop as jointd builds it (make_loop_joints, make_loop_setup) on the in-process plant,
// run to its end: every tick's telemetry.
std::vector<TelemetrySample> run_loop(const DaemonConfig& c) {
  std::vector<hal::SimJointSetup> plants;
  for (const DaemonJoint& j : c.joints) plants.push_back({j.plant, j.trajectory.initial_position_rad});
  hal::SimBus bus(plants, c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps);
  bus.configure();
  const LoopSetup setup = make_loop_setup(c);
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  ControlLoop loop(bus, make_loop_joints(c), setup, telemetry, events, heartbeat);
  EXPECT_TRUE(loop.run(std::stop_token{}).completed());
  std::vector<TelemetrySample> ticks;
  telemetry.drain([&](const TelemetrySample& s) { ticks.push_back(s); });
  return ticks;
}

void expect_same_ticks(const std::string& text) {
  const DaemonConfig c = test::load_daemon_text(text, "equivalence.yaml");
  const std::vector<TelemetrySample> loop = run_loop(c);
  const SimResult offline = simulate(to_sim_run(c), true);
  ASSERT_EQ(loop.size(), offline.ticks.size());
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const TelemetryJoint& a = loop[k].joints[0];
    const JointTick& b = offline.ticks[k].joints[0];
    ASSERT_NEAR(loop[k].time_s, offline.ticks[k].time_s, kTolerance) << "tick " << k;
    ASSERT_NEAR(a.desired_rad, b.desired_rad, kTolerance) << "desired, tick " << k;
    ASSERT_NEAR(a.position_rad, b.position_rad, kTolerance) << "position, tick " << k;
    ASSERT_NEAR(a.velocity_rad_s, b.velocity_rad_s, kTolerance) << "velocity, tick " << k;
    ASSERT_NEAR(a.feedforward_nm, b.feedforward_nm, kTolerance) << "feedforward, tick " << k;
    ASSERT_NEAR(a.feedback_nm, b.feedback_nm, kTolerance) << "feedback, tick " << k;
    ASSERT_NEAR(a.torque_nm, b.torque_nm, kTolerance) << "torque, tick " << k;
    ASSERT_NEAR(a.command_nm, b.command_nm, kTolerance) << "command, tick " << k;
    ASSERT_EQ(a.limit_flags, b.limit_flags) << "limit flags, tick " << k;
    ASSERT_NEAR(a.estimate.inertia_kgm2, b.estimate.inertia_kgm2, kTolerance) << "inertia estimate, tick " << k;
    ASSERT_NEAR(a.estimate.damping_nms, b.estimate.damping_nms, kTolerance) << "damping estimate, tick " << k;
    ASSERT_NEAR(a.estimate.gravity_torque_nm, b.estimate.gravity_torque_nm, kTolerance)
        << "gravity estimate, tick " << k;
  }
}

TEST(ControlStepEquivalence, ThePapersRun) { expect_same_ticks(config_text("1.0", 0, "", 1.0)); }

TEST(ControlStepEquivalence, ASaturatingAndRateLimitedRun) {
  const std::string text =
      config_text("1.2", 0, "    limits: {max_torque_nm: 8.0, max_torque_rate_nm_s: 400.0}\n", 0.5);
  const DaemonConfig c = test::load_daemon_text(text, "equivalence.yaml");
  const SimResult offline = simulate(to_sim_run(c), true);
  std::size_t saturated = 0, rate_limited = 0;
  for (const TickRecord& t : offline.ticks) {
    saturated += (t.joints[0].limit_flags & kTorqueSaturated) != 0;
    rate_limited += (t.joints[0].limit_flags & kTorqueRateLimited) != 0;
  }
  EXPECT_GT(saturated, 0u);  // both limits act in this run
  EXPECT_GT(rate_limited, 0u);
  expect_same_ticks(text);
}

TEST(ControlStepEquivalence, ADelayedRun) { expect_same_ticks(config_text("1.2", 1, "", 0.5)); }

TEST(ControlStepEquivalence, AnAdaptiveRun) {
  // jointd's `adaptation:` through make_loop_setup, with the plant's delay (sim.delay_ticks).
  const std::string text = config_text("1.2", 1, "", 0.5,
                                       "adaptation: {enabled: true, lower_bounds: {inertia_kgm2: 0.5, damping_nms: 0, "
                                       "gravity_torque_nm: 0}, upper_bounds: {inertia_kgm2: 2, damping_nms: 3, "
                                       "gravity_torque_nm: 3}}\n");
  const DaemonConfig c = test::load_daemon_text(text, "equivalence.yaml");
  EXPECT_EQ(make_loop_setup(c).adaptation.delay_ticks, 1);
  const SimResult offline = simulate(to_sim_run(c), true);
  EXPECT_GT(offline.ticks.back().joints[0].estimate.inertia_kgm2, 1.1);  // it adapts towards 1.2
  expect_same_ticks(text);
}

}  // namespace
}  // namespace jointd
