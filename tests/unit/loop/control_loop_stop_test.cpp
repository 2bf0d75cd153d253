// A controlled stop brings the joint to rest (docs/faults.md, "Controlled stop"): on the lock-step
// plant, with a wrong model (the plant's inertia 2.0 against the model's 1.0, so that the
// following error trips mid-move), a matched model stopped by a stop request (SIGTERM) mid-move,
// and a saturating torque limit. Each case: |θ̇| never exceeds its value at the fault by more than
// the torque-rate limit lets the torque at the fault act on, the joint ends inside its soft limits
// with |θ̇| ≤ 0.01 rad/s, and the stop takes at most the bound docs/faults.md states.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stop_token>
#include <vector>

#include "hal/sim/sim_bus.hpp"
#include "loop/control_loop.hpp"
#include "loop/stop_profile.hpp"

namespace jointd {
namespace {

using namespace std::chrono_literals;

// The in-process plant, recording the measured state of every tick and the halt; a stop request
// at read `stop_at`.
class RecordingBus final : public hal::JointBus {
 public:
  explicit RecordingBus(const PendulumParams& plant) : plant_({{plant, 0.0}}, 0.001, 0, 2) {
    plant_.configure();
    states.reserve(20'000);
  }
  std::size_t joint_count() const noexcept override { return 1; }
  void configure() override {}
  void activate() override { plant_.activate(); }
  void deactivate() noexcept override {}
  hal::IoStatus read(MonotonicClock::time_point deadline, JointArray<hal::JointFeedback>& fb) noexcept override {
    if (states.size() == stop_at) stop.request_stop();
    plant_.read(deadline, fb);
    states.push_back(fb[0].state);
    return hal::IoStatus::ok;
  }
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override { return plant_.write(torque_nm); }
  void halt(hal::DriveStop s) noexcept override {
    halted = s;
    halt_tick = states.size() - 1;
    plant_.halt(s);
  }
  hal::IoFault io_fault() const noexcept override { return {}; }

  std::vector<JointState> states;  // one per tick
  std::size_t stop_at = std::numeric_limits<std::size_t>::max();
  std::stop_source stop;
  std::optional<hal::DriveStop> halted;
  std::size_t halt_tick = 0;

 private:
  hal::SimBus plant_;
};

struct StopCase {
  PendulumParams plant{};
  JointLimits limits{};
  FaultSettings faults{};
};

JointLimits arm_limits() {  // config/sim.yaml's, with a following-error limit that trips mid-move
  JointLimits l;
  l.max_torque_nm = 20.0;
  l.max_torque_rate_nm_s = 10'000.0;
  l.min_position_rad = -0.5;
  l.max_position_rad = 1.5;
  l.max_velocity_rad_s = 4.0;
  l.max_following_error_rad = 0.02;
  return l;
}

struct StopRig {
  explicit StopRig(const StopCase& c) : bus(c.plant), limits(c.limits), plant(c.plant) {
    const TrajectorySpec move{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.5, 2.5}}};  // config/sim.yaml's move
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(move, PendulumParams{}, 0.001), Controller(ControllerMode::combined, {}),
                      c.limits, PendulumParams{}});
    LoopSetup setup;
    setup.period = 1ms;
    setup.overrun = {0, 0, 1};  // judged: the stop, not this machine's timing
    setup.faults = c.faults;
    setup.on_complete = OnComplete::quick_stop;
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  LoopOutcome run() { return loop->run(bus.stop.get_token()); }

  // The checks every case makes, from the tick the stop was decided in; the stop's duration, s.
  double check_stop(std::size_t fault_tick) const {
    EXPECT_TRUE(bus.halted.has_value());
    if (!bus.halted) return 0.0;
    EXPECT_EQ(*bus.halted, hal::DriveStop::disable);
    const double v0 = std::abs(bus.states.at(fault_tick).velocity_rad_s);
    // Until the rate limit has taken the torque at the fault away, it may go on accelerating the
    // joint: at most max_torque/I over max_torque/rate, plus the tick it was sent in.
    const double slack =
        limits.max_torque_nm / plant.inertia_kgm2 * (limits.max_torque_nm / limits.max_torque_rate_nm_s + 0.002);
    double v_max = 0.0;
    for (std::size_t k = fault_tick; k <= bus.halt_tick; ++k) {
      const JointState& s = bus.states[k];
      v_max = std::max(v_max, std::abs(s.velocity_rad_s));
      EXPECT_GE(s.position_rad, limits.min_position_rad) << "tick " << k;
      EXPECT_LE(s.position_rad, limits.max_position_rad) << "tick " << k;
    }
    EXPECT_LE(v_max, v0 + slack) << "faster than at the fault (" << v0 << " rad/s)";
    const JointState& end = bus.states.at(bus.halt_tick);
    EXPECT_LE(std::abs(end.velocity_rad_s), 0.01) << "disabled while moving";
    const double duration_s = static_cast<double>(bus.halt_tick - fault_tick) * 0.001;
    ::testing::Test::RecordProperty("stop_s", std::to_string(duration_s));
    ::testing::Test::RecordProperty("v_fault_rad_s", std::to_string(v0));
    ::testing::Test::RecordProperty("v_max_rad_s", std::to_string(v_max));
    ::testing::Test::RecordProperty("end_position_rad", std::to_string(end.position_rad));
    std::printf("stop: fault tick %zu, v %.3f rad/s (max %.3f), theta %.4f -> %.4f rad, %.3f s to disable\n",
                fault_tick, v0, v_max, bus.states[fault_tick].position_rad, end.position_rad, duration_s);
    return duration_s;
  }

  RecordingBus bus;
  JointLimits limits;
  PendulumParams plant;
  SpscRing<TelemetrySample> telemetry{65536};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

// The bound docs/faults.md states: the deceleration (at least faults.controlled_stop_s, 1.5·|θ̇|
// over the allowed deceleration when that is longer), then at most 2 s to be at rest for 0.1 s.
double stop_bound_s(const StopCase& c, double v0_rad_s) {
  return std::max(c.faults.controlled_stop_s, 1.5 * v0_rad_s / stop_deceleration_rad_s2(c.limits, PendulumParams{})) +
         2.1;
}

TEST(ControlledStop, AFollowingErrorWithAWrongModelDeceleratesFromTheMeasuredStateToRest) {
  StopCase c{PendulumParams{2.0, 1.0, 1.0}, arm_limits(), {}};
  StopRig rig(c);
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::controlled_stop);
  const std::size_t fault_tick = outcome.fault->tick;
  EXPECT_GT(std::abs(rig.bus.states[fault_tick].velocity_rad_s), 0.3);  // mid-move
  const double stop_s = rig.check_stop(fault_tick);
  EXPECT_LE(stop_s, stop_bound_s(c, std::abs(rig.bus.states[fault_tick].velocity_rad_s)));
}

TEST(ControlledStop, AStopRequestMidMoveStopsLikeJointctlStop) {
  StopCase c{PendulumParams{}, arm_limits(), {}};
  StopRig rig(c);
  rig.bus.stop_at = 1000;  // half-way through the move: 0.5 s after it started
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::stop_requested);
  const std::size_t fault_tick = outcome.fault->tick;
  EXPECT_EQ(fault_tick, 1000u);
  const double v0 = std::abs(rig.bus.states[fault_tick].velocity_rad_s);
  EXPECT_GT(v0, 1.0);
  const double stop_s = rig.check_stop(fault_tick);
  EXPECT_LE(stop_s, stop_bound_s(c, v0));
  // From the desired state at 0.5 rad/s·... to rest where the plan says: not past it.
  const TrajectoryTable table(TrajectorySpec{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.5, 2.5}}}, PendulumParams{}, 0.001);
  const TrajectorySample from = table.at(fault_tick);
  const PlannedStop plan =
      plan_stop(from, c.faults.controlled_stop_s, 0.001, stop_deceleration_rad_s2(c.limits, {}), c.limits);
  EXPECT_NEAR(rig.bus.states[rig.bus.halt_tick].position_rad, plan.profile.rest_position_rad(), 0.005);
  EXPECT_LT(plan.profile.rest_position_rad(), 1.0);  // short of the move's target
}

TEST(ControlledStop, WithASaturatingTorqueLimitTheStopTakesLongerAndStillEndsAtRest) {
  JointLimits limits = arm_limits();
  limits.max_torque_nm = 4.0;  // the move needs ~9.5 N·m: saturated, it lags into a following error
  StopCase c{PendulumParams{}, limits, {}};
  StopRig rig(c);
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::controlled_stop);
  const std::size_t fault_tick = outcome.fault->tick;
  const double v0 = std::abs(rig.bus.states[fault_tick].velocity_rad_s);
  const double stop_s = rig.check_stop(fault_tick);
  EXPECT_LE(stop_s, stop_bound_s(c, v0));
}

TEST(ControlledStop, AWrongModelWithSaturationEndsAtRestToo) {
  JointLimits limits = arm_limits();
  limits.max_torque_nm = 6.0;
  StopCase c{PendulumParams{2.0, 1.0, 1.0}, limits, {}};
  StopRig rig(c);
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  const std::size_t fault_tick = outcome.fault->tick;
  const double stop_s = rig.check_stop(fault_tick);
  EXPECT_LE(stop_s, stop_bound_s(c, std::abs(rig.bus.states[fault_tick].velocity_rad_s)));
}

TEST(ControlledStop, ThatCannotComeToRestInsideASoftLimitIsAQuickStopAndSaysSo) {
  // The wrong model's following error comes at θ ≈ 0.033 rad, 0.48 rad/s: at the allowed
  // deceleration (9.5 rad/s²) it needs 0.018 rad more to stop, beyond a limit 0.01 rad away.
  JointLimits limits = arm_limits();
  StopCase probe{PendulumParams{2.0, 1.0, 1.0}, limits, {}};
  StopRig first(probe);
  const LoopOutcome where = first.run();
  ASSERT_TRUE(where.fault);
  limits.max_position_rad = first.bus.states[where.fault->tick].position_rad + 0.01;
  StopRig rig(StopCase{PendulumParams{2.0, 1.0, 1.0}, limits, {}});
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::quick_stop);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::quick_stop);
  EXPECT_EQ(rig.bus.halt_tick, outcome.fault->tick);  // at once
  bool said = false;
  rig.events.drain([&](const LoopEvent& e) {
    if (e.kind == LoopEventKind::stop_escalated) {
      said = true;
      EXPECT_EQ(static_cast<FaultKind>(e.value), FaultKind::following_error);
    }
  });
  EXPECT_TRUE(said);
}

TEST(ControlledStop, AfterControlledStopHoldKeepsHoldingUntilAStopRequest) {
  StopCase c{PendulumParams{2.0, 1.0, 1.0}, arm_limits(), {}};
  c.faults.after_controlled_stop = AfterControlledStop::hold;
  StopRig rig(c);
  rig.bus.stop_at = 4000;  // long after the fault at ~0.7 s and its stop (0.75 s)
  const LoopOutcome outcome = rig.run();
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::following_error);
  ASSERT_TRUE(rig.bus.halted);
  EXPECT_GE(rig.bus.halt_tick, 4000u);  // held until asked
  EXPECT_EQ(*rig.bus.halted, hal::DriveStop::disable);
  // Held at rest where the stop planned it (θ0 + T·v0/2): over the last second only the PD's
  // settling, a few mrad.
  const std::size_t fault_tick = outcome.fault->tick;
  const JointState& at_fault = rig.bus.states[fault_tick];
  const double rest_rad = at_fault.position_rad + 0.5 * at_fault.velocity_rad_s / 2.0;
  EXPECT_NEAR(rig.bus.states[rig.bus.halt_tick].position_rad, rest_rad, 5e-3);
  EXPECT_NEAR(rig.bus.states[rig.bus.halt_tick].position_rad, rig.bus.states[3000].position_rad, 5e-3);
  EXPECT_LE(std::abs(rig.bus.states[rig.bus.halt_tick].velocity_rad_s), 0.01);
}

TEST(StopPlan, ShortensTheStopToComeToRestInsideTheSoftLimitAndSaysWhenItCannot) {
  JointLimits limits;
  limits.max_position_rad = 0.3;
  const TrajectorySample from{0.0, 1.0, 0.0};
  // 0.5 s would end at 0.25 rad: inside, as planned.
  PlannedStop plan = plan_stop(from, 0.5, 0.001, 10.0, limits);
  EXPECT_TRUE(plan.inside_limits);
  EXPECT_DOUBLE_EQ(plan.profile.duration_s(), 0.5);
  // 1 s would end at 0.5 rad: shortened to end at the limit.
  plan = plan_stop(from, 1.0, 0.001, 10.0, limits);
  EXPECT_TRUE(plan.inside_limits);
  EXPECT_NEAR(plan.profile.rest_position_rad(), 0.3, 1e-6);
  EXPECT_LE(plan.profile.rest_position_rad(), 0.3);
  // At most 2 rad/s²: 0.75 s, 0.375 rad at the least: it cannot.
  plan = plan_stop(from, 0.5, 0.001, 2.0, limits);
  EXPECT_FALSE(plan.inside_limits);
}

}  // namespace
}  // namespace jointd
