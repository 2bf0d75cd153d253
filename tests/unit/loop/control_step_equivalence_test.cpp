// jointd's loop and the offline simulator run one arm tick (loop/arm_tick.hpp, and in it one
// control step per joint, control/control_step.hpp): on the in-process lock-step plant the loop's
// telemetry must equal simulate()'s tick record, column by column, tick by tick, and the run must
// end the same way (the same fault at the same tick) — the paper's run, a saturating and
// rate-limited one, a delayed one, an adaptive one, one with a following-error fault and its
// controlled stop, one with a stop request mid-move, its hold and a stop signal, one that
// completes with a controlled stop.

#include <gtest/gtest.h>

#include <stop_token>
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
  return extra +
         "controller: combined\ncontrol_period_s: 0.001\nhold_s: 0.2\non_complete: quick_stop\n"
         "realtime: {policy: ignore, priority: 80}\noverrun: {max_consecutive: 0, max_in_window: 0}\n"
         "telemetry: {ring_capacity_samples: 8192}\nbackend: sim\n"
         "sim: {delay_ticks: " +
         std::to_string(delay_ticks) +
         ", plant_substeps: 10}\n"
         "joints:\n  - name: shoulder\n"
         "    plant: {inertia_kgm2: " +
         plant_inertia +
         ", damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}\n"
         "    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}\n" +
         joint_extra +
         "    trajectory:\n      torque_limit_policy: saturate\n"
         "      moves: [{target_rad: 1.0, duration_s: " +
         std::to_string(duration_s) + ", dwell_s: 0.3}]\n";
}

// The in-process plant, and the requests of a SimRun delivered to the loop where it takes them
// in the tick they are for: a stop request before the tick's start (in the read before it), a
// stop signal or an estop during the tick's read.
class RequestingBus final : public hal::JointBus {
 public:
  RequestingBus(hal::SimBus& plant, const std::vector<SimRequest>& requests, std::stop_source& stop)
      : plant_(plant), requests_(requests), stop_(stop) {}
  ControlLoop* loop = nullptr;

  std::size_t joint_count() const noexcept override { return plant_.joint_count(); }
  void configure() override {}
  void activate() override {}
  void deactivate() noexcept override {}
  hal::IoStatus read(MonotonicClock::time_point deadline, JointArray<hal::JointFeedback>& fb) noexcept override {
    for (const SimRequest& r : requests_) {
      if (r.kind == SimRequest::Kind::stop_motion && r.tick == tick_ + 1) loop->stop_motion(++stop_id_);
      if (r.kind == SimRequest::Kind::stop_signal && r.tick == tick_) stop_.request_stop();
      if (r.kind == SimRequest::Kind::emergency_stop && r.tick == tick_) loop->emergency_stop();
    }
    ++tick_;
    return plant_.read(deadline, fb);
  }
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override { return plant_.write(torque_nm); }
  void halt(hal::DriveStop stop) noexcept override { plant_.halt(stop); }
  hal::IoFault io_fault() const noexcept override { return plant_.io_fault(); }

 private:
  hal::SimBus& plant_;
  const std::vector<SimRequest>& requests_;
  std::stop_source& stop_;
  std::size_t tick_ = 0;
  std::uint64_t stop_id_ = 0;
};

struct LoopRun {
  std::vector<TelemetrySample> ticks;
  LoopOutcome outcome;
};

// The loop as jointd builds it (make_loop_joints, make_loop_setup) on the in-process plant,
// run to its end: every tick's telemetry, and how it ended.
LoopRun run_loop(const DaemonConfig& c, const std::vector<SimRequest>& requests) {
  std::vector<hal::SimJointSetup> plants;
  for (const DaemonJoint& j : c.joints) plants.push_back({j.plant, j.trajectory.initial_position_rad});
  hal::SimBus plant(plants, c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps);
  plant.configure();
  std::stop_source stop;
  RequestingBus bus(plant, requests, stop);
  const LoopSetup setup = make_loop_setup(c);
  SpscRing<TelemetrySample> telemetry{16384};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  ControlLoop loop(bus, make_loop_joints(c), setup, telemetry, events, heartbeat);
  bus.loop = &loop;
  LoopRun run;
  run.outcome = loop.run(stop.get_token());
  telemetry.drain([&](const TelemetrySample& s) { run.ticks.push_back(s); });
  return run;
}

// Both runs of `text`; returns the offline one (for the test's own checks).
SimResult expect_same_ticks(const std::string& text, const std::vector<SimRequest>& requests = {}) {
  const DaemonConfig c = test::load_daemon_text(text, "equivalence.yaml");
  const LoopRun run = run_loop(c, requests);
  SimRun sim = to_sim_run(c);
  sim.requests = requests;
  SimResult offline = simulate(sim, true);
  EXPECT_EQ(run.outcome.fault, offline.fault);
  const std::vector<TelemetrySample>& loop = run.ticks;
  EXPECT_EQ(loop.size(), offline.ticks.size());
  for (std::size_t k = 0; k < std::min(loop.size(), offline.ticks.size()); ++k) {
    const StepOutput& a = loop[k].joints[0].step;
    const StepOutput& b = offline.ticks[k].joints[0];
    EXPECT_NEAR(loop[k].time_s, offline.ticks[k].time_s, kTolerance) << "tick " << k;
    EXPECT_NEAR(a.desired_rad, b.desired_rad, kTolerance) << "desired, tick " << k;
    EXPECT_NEAR(a.position_rad, b.position_rad, kTolerance) << "position, tick " << k;
    EXPECT_NEAR(a.velocity_rad_s, b.velocity_rad_s, kTolerance) << "velocity, tick " << k;
    EXPECT_NEAR(a.feedforward_nm, b.feedforward_nm, kTolerance) << "feedforward, tick " << k;
    EXPECT_NEAR(a.feedback_nm, b.feedback_nm, kTolerance) << "feedback, tick " << k;
    EXPECT_NEAR(a.torque_nm, b.torque_nm, kTolerance) << "torque, tick " << k;
    EXPECT_NEAR(a.command_nm, b.command_nm, kTolerance) << "command, tick " << k;
    EXPECT_EQ(a.limit_flags, b.limit_flags) << "limit flags, tick " << k;
    EXPECT_NEAR(a.estimate.inertia_kgm2, b.estimate.inertia_kgm2, kTolerance) << "inertia estimate, tick " << k;
    EXPECT_NEAR(a.estimate.damping_nms, b.estimate.damping_nms, kTolerance) << "damping estimate, tick " << k;
    EXPECT_NEAR(a.estimate.gravity_torque_nm, b.estimate.gravity_torque_nm, kTolerance)
        << "gravity estimate, tick " << k;
    if (::testing::Test::HasFailure()) return offline;  // the first tick that differs, not every one after it
  }
  return offline;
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

TEST(ControlStepEquivalence, AFollowingErrorFaultAndItsControlledStop) {
  // The plant is 50 % heavier than the model: the error passes 10 mrad during the move.
  const SimResult offline =
      expect_same_ticks(config_text("1.5", 0, "    limits: {max_following_error_rad: 0.01}\n", 0.5));
  ASSERT_TRUE(offline.fault);
  EXPECT_EQ(offline.fault->kind, FaultKind::following_error);
  EXPECT_EQ(offline.fault->reaction, FaultReaction::controlled_stop);
  EXPECT_GT(offline.ticks.size(), offline.fault->tick + 500);  // the stop (0.5 s), its hold at rest
}

TEST(ControlStepEquivalence, AStopRequestMidMoveItsHoldThenAStopSignal) {
  const std::vector<SimRequest> requests = {{700, SimRequest::Kind::stop_motion},
                                            {1400, SimRequest::Kind::stop_signal}};
  const SimResult offline = expect_same_ticks(config_text("1.2", 1, "", 1.0), requests);
  ASSERT_TRUE(offline.fault);
  EXPECT_EQ(offline.fault->kind, FaultKind::stop_requested);
  EXPECT_EQ(offline.fault->tick, 1400u);
  // Decelerated from tick 700, then held still until the signal.
  EXPECT_NEAR(offline.ticks[1399].joints[0].desired_rad, offline.ticks[1300].joints[0].desired_rad, 1e-12);
  EXPECT_LT(offline.ticks[1399].joints[0].desired_rad, 0.9);
}

TEST(ControlStepEquivalence, ACompletionWithAControlledStop) {
  std::string text = config_text("1.2", 0, "", 0.5);
  text.replace(text.find("on_complete: quick_stop"), 23, "on_complete: controlled_stop");
  const SimResult offline = expect_same_ticks(text);
  EXPECT_FALSE(offline.fault);
  EXPECT_GT(offline.ticks.size(), run_ticks(to_sim_run(test::load_daemon_text(text, "equivalence.yaml"))));
}

TEST(ControlStepEquivalence, AnEmergencyStop) {
  const SimResult offline =
      expect_same_ticks(config_text("1.0", 0, "", 1.0), {{900, SimRequest::Kind::emergency_stop}});
  ASSERT_TRUE(offline.fault);
  EXPECT_EQ(offline.fault->kind, FaultKind::emergency_stop);
  EXPECT_EQ(offline.ticks.size(), 901u);
}

}  // namespace
}  // namespace jointd
