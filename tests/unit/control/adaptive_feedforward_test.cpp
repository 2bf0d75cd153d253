#include "control/adaptive_feedforward.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "model/lockstep_plant.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"

namespace jointd {
namespace {

const PendulumParams kNominal{1.0, 1.0, 1.0};
const TrajectorySpec kMove{0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 1.0}}};

AdaptationSettings bounded() {
  AdaptationSettings a;
  a.enabled = true;
  a.min_params = {0.5, 0.0, 0.0};
  a.max_params = {2.0, 3.0, 3.0};
  return a;
}

SimRun run_on(const PendulumParams& plant, const AdaptationSettings& adaptation) {
  SimRun run;
  run.scenario = "adaptive";
  run.controller = ControllerMode::combined;
  run.delay_ticks = 1;
  run.adaptation = adaptation;
  run.joints.push_back({plant, kNominal, {10.0, 10.0}, kMove});
  return run;
}

TEST(AdaptiveFeedforward, EstimatesStayWithinTheBoundsWhenThePlantIsOutsideThem) {
  AdaptationSettings a = bounded();
  a.max_prediction_error_nm = 1e9;  // never fall back: projection alone must bound
  const SimResult r = simulate(run_on({3.0, 1.0, 1.0}, a), true);
  ASSERT_FALSE(r.joints[0].fell_back);
  for (const TickRecord& t : r.ticks) {
    const PendulumParams& p = t.joints[0].estimate;
    ASSERT_GE(p.inertia_kgm2, 0.5);
    ASSERT_LE(p.inertia_kgm2, 2.0);
    ASSERT_GE(p.damping_nms, 0.0);
    ASSERT_LE(p.damping_nms, 3.0);
    ASSERT_GE(p.gravity_torque_nm, 0.0);
    ASSERT_LE(p.gravity_torque_nm, 3.0);
  }
  // Without the projection the inertia estimate heads for the plant's 3 kg·m².
  double highest = 0.0;
  for (const TickRecord& t : r.ticks) highest = std::max(highest, t.joints[0].estimate.inertia_kgm2);
  EXPECT_DOUBLE_EQ(highest, 2.0);
}

TEST(AdaptiveFeedforward, APlantItCannotDescribeSwitchesItBackToTheNominalModel) {
  // I = 3 is outside the bounds: the projected estimate cannot follow, the prediction error grows.
  const SimRun run = run_on({3.0, 1.0, 1.0}, bounded());
  const SimResult r = simulate(run, true);
  ASSERT_TRUE(r.joints[0].fell_back);
  const auto fallback_tick = static_cast<std::size_t>(std::llround(r.joints[0].fallback_time_s / run.control_period_s));
  ASSERT_LT(fallback_tick + 1, r.ticks.size());
  EXPECT_NE(r.ticks[fallback_tick - 1].joints[0].estimate.inertia_kgm2, kNominal.inertia_kgm2);
  for (std::size_t k = fallback_tick; k < r.ticks.size(); ++k)
    ASSERT_DOUBLE_EQ(r.ticks[k].joints[0].estimate.inertia_kgm2, kNominal.inertia_kgm2) << k;
}

TEST(AdaptiveFeedforward, ANonFiniteMeasurementFallsBackAndTheFeedforwardIsTheNominalModels) {
  const TrajectoryTable table(kMove, kNominal, 0.001);
  AdaptiveFeedforward adaptive(bounded(), kNominal, 0.001, 1);
  AdaptiveFeedforward reference(bounded(), kNominal, 0.001, 1);  // never adapts: no data
  adaptive.observe({0.0, 0.0}, table, 0);
  adaptive.command_sent(0.0);
  ASSERT_EQ(adaptive.state(), AdaptationState::adapting);
  adaptive.observe({std::numeric_limits<double>::quiet_NaN(), 0.0}, table, 1);
  EXPECT_EQ(adaptive.state(), AdaptationState::fallen_back);
  EXPECT_EQ(adaptive.fallback_tick(), 1u);
  for (std::size_t k : {0u, 300u, 500u})
    EXPECT_DOUBLE_EQ(adaptive.feedforward_nm(table, k), reference.feedforward_nm(table, k));
  adaptive.reset();
  EXPECT_EQ(adaptive.state(), AdaptationState::adapting);
}

TEST(AdaptiveFeedforward, WithTheNominalModelTheLeadIsTheHoldCompensatedTablesFeedforward) {
  // The torque of tick k acts over [t_{k+d}, t_{k+d+1}]: the mean of eq. 24 over that period, as
  // a table built with HoldCompensation for the same delay holds it (one implementation).
  const TrajectoryTable table(kMove, kNominal, 0.001);
  const TrajectoryTable compensated(kMove, kNominal, 0.001, HoldCompensation{true, 2});
  const AdaptiveFeedforward adaptive(bounded(), kNominal, 0.001, 2);
  for (std::size_t k : {0u, 260u, 400u, 600u, 5000u}) {
    EXPECT_NEAR(adaptive.feedforward_nm(table, k), compensated.at(k).feedforward_nm, 1e-12) << k;
    // and not the two samples' average (which is off by ~θ⃛·Δt²/12 in I·θ̈)
    if (k == 260u) {
      EXPECT_GT(std::abs(adaptive.feedforward_nm(table, k) -
                         0.5 * (table.at(k + 2).feedforward_nm + table.at(k + 3).feedforward_nm)),
                1e-9);
    }
  }
}

TEST(AdaptiveFeedforward, ATickAllocatesNothing) {
  const TrajectoryTable table(kMove, kNominal, 0.001);
  AdaptiveFeedforward adaptive(bounded(), kNominal, 0.001, 1);
  double u = 0.0;
  test::start_counting_allocations();
  for (std::size_t k = 0; k < 1000; ++k) {
    adaptive.observe({1e-3 * static_cast<double>(k), 0.1}, table, k);
    u = adaptive.feedforward_nm(table, k);
    adaptive.command_sent(u);
  }
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_TRUE(std::isfinite(u));
}

// A made-up measurement near tick k of `table`.
JointState near(const TrajectoryTable& table, std::size_t k) {
  const double wobble = 0.01 * std::sin(0.05 * static_cast<double>(k));
  return {table.at(k).position_rad + wobble, table.at(k).velocity_rad_s - wobble};
}

// Estimator `a` adapts over table `first` on the arm (I = 1.2), then (restart() when `halted`)
// goes on to table `second` from k = 0; a fresh estimator started from a's estimate there is fed
// the same measurements and commands: every row they form must be the same.
void expect_rows_of_a_fresh_estimator(int delay_ticks, bool halted) {
  const double dt = 0.001;
  const TrajectoryTable first(kMove, kNominal, dt);
  const TrajectoryTable second(TrajectorySpec{1.0, 30.0, {MoveSpec{0.0, 0.5, 0.0, 0.5}}}, kNominal, dt);
  LockstepPlant arm({1.2, 1.0, 1.0}, {0.0, 0.0}, dt, delay_ticks, 10);
  Controller pd(ControllerMode::combined, {10.0, 10.0});
  AdaptiveFeedforward a(bounded(), kNominal, dt, delay_ticks);
  auto command = [&](const TrajectoryTable& table, std::size_t k) {
    const ControlOutput u = pd.compute(table.at(k), arm.state());
    return u.torque_nm - u.feedforward_nm + a.feedforward_nm(table, k);
  };
  for (std::size_t k = 0; k < 1500; ++k) {
    a.observe(arm.state(), first, k);
    const double u = command(first, k);
    arm.step(u);
    a.command_sent(u);
  }
  ASSERT_GT(a.rows_formed(), 0u);
  ASSERT_EQ(a.state(), AdaptationState::adapting);
  ASSERT_NEAR(a.estimate().inertia_kgm2, 1.2, 0.01);  // it has moved from 1.0: the test can tell
  if (halted) a.restart();
  AdaptiveFeedforward fresh(bounded(), a.estimate(), dt, delay_ticks);
  const std::uint64_t rows_before = a.rows_formed();
  for (std::size_t k = 0; k < second.size(); ++k) {
    const JointState measured = arm.state();
    a.observe(measured, second, k);
    fresh.observe(measured, second, k);
    // No row mixes the tables: the first is W ticks into the second.
    ASSERT_EQ(a.rows_formed() - rows_before, fresh.rows_formed()) << "tick " << k;
    if (fresh.rows_formed() > 0) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(a.last_row().phi[i], fresh.last_row().phi[i]) << "tick " << k << ", φ" << i;
        ASSERT_EQ(a.last_instrument()[i], fresh.last_instrument()[i]) << "tick " << k << ", z" << i;
      }
      ASSERT_EQ(a.last_row().torque_nm, fresh.last_row().torque_nm) << "tick " << k;
    }
    const double u = command(second, k);
    arm.step(u);
    a.command_sent(u);
    fresh.command_sent(u);
  }
  EXPECT_GT(fresh.rows_formed(), 900u);
  EXPECT_EQ(a.state(), AdaptationState::adapting);
}

TEST(AdaptiveFeedforward, ANewTableRestartsTheWindowTheRowsAreAFreshEstimatorsStartedFromTheEstimate) {
  // Straight from one table to the next: with no delay no row reaches back before the new table
  // (with one, its first rows pair the periods with the commands really sent before it).
  expect_rows_of_a_fresh_estimator(0, false);
  // After a halt (restart()): the commands before it are 0, as a fresh estimator takes them.
  expect_rows_of_a_fresh_estimator(1, true);
}

TEST(AdaptiveFeedforward, ATickOffATableEndsTheWindow) {
  const double dt = 0.001;
  const TrajectoryTable table(kMove, kNominal, dt);
  AdaptiveFeedforward a(bounded(), kNominal, dt, 1);
  for (std::size_t k = 0; k < 20; ++k) {
    a.observe(near(table, k), table, k);
    a.command_sent(0.0);
  }
  const std::uint64_t rows = a.rows_formed();
  EXPECT_EQ(rows, 10u);                  // ticks 10 … 19, W = 10
  a.observe_off_table(near(table, 20));  // e.g. a stop profile's sample
  a.command_sent(0.0);
  for (std::size_t k = 21; k < 31; ++k) {  // the same table again, its k consecutive: still a new window
    a.observe(near(table, k), table, k);
    a.command_sent(0.0);
  }
  EXPECT_EQ(a.rows_formed(), rows);
  a.observe(near(table, 31), table, 31);
  EXPECT_EQ(a.rows_formed(), rows + 1);
}

}  // namespace
}  // namespace jointd

namespace jointd {
namespace {

struct NoisyRun {
  double e_max_rad = 0.0;            ///< true θ − θ_d, over the whole run
  double last_move_e_max_rad = 0.0;  ///< over the last move
  PendulumParams final_estimate;
  bool fell_back = false;
};

// The simulator has no measurement noise: this loop adds it to what the controller and the
// estimator see (not to the error measured), σ = 1e-4 rad and 2e-3 rad/s as an encoder's.
NoisyRun run_with_noise(const AdaptationSettings& a, double noise_scale) {
  const PendulumParams plant{1.2, 1.0, 1.0};
  const TrajectorySpec out_and_back{
      0.0, 30.0, {MoveSpec{1.0, 0.5, 0.25, 1.5}, MoveSpec{0.0, 0.5, 0.25, 1.5}, MoveSpec{1.0, 0.5, 0.25, 1.5}}};
  const double dt = 0.001;
  const TrajectoryTable table(out_and_back, kNominal, dt);
  LockstepPlant arm(plant, {0.0, 0.0}, dt, 1, 10);
  Controller pd(ControllerMode::combined, {10.0, 10.0});
  AdaptiveFeedforward adaptive(a, kNominal, dt, 1);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  NoisyRun r;
  const std::size_t last_move = static_cast<std::size_t>(std::llround(2 * (0.25 + 0.5 + 1.5) / dt));
  for (std::size_t k = 0; k < table.size(); ++k) {
    const JointState truth = arm.state();
    const JointState seen{truth.position_rad + 1e-4 * noise_scale * n(rng),
                          truth.velocity_rad_s + 2e-3 * noise_scale * n(rng)};
    ControlOutput u = pd.compute(table.at(k), seen);
    adaptive.observe(seen, table, k);
    const double ff = adaptive.feedforward_nm(table, k);
    const double torque = u.torque_nm - u.feedforward_nm + ff;
    arm.step(torque);
    adaptive.command_sent(torque);
    const double e = std::abs(truth.position_rad - table.at(k).position_rad);
    r.e_max_rad = std::max(r.e_max_rad, e);
    if (k >= last_move) r.last_move_e_max_rad = std::max(r.last_move_e_max_rad, e);
  }
  r.final_estimate = adaptive.estimate();
  r.fell_back = adaptive.state() == AdaptationState::fallen_back;
  return r;
}

TEST(AdaptiveFeedforward, UnderMeasurementNoiseTheEstimateAndTheTrackingStayClose) {
  // Three moves, out, back, out again; the figures are printed for docs/beyond-the-paper.md.
  for (const double scale : {0.0, 1.0}) {
    const NoisyRun r = run_with_noise(bounded(), scale);
    std::cout << "noise x" << scale << ": E_max " << r.e_max_rad << " rad, last move " << r.last_move_e_max_rad
              << " rad, final estimate " << r.final_estimate.inertia_kgm2 << " " << r.final_estimate.damping_nms << " "
              << r.final_estimate.gravity_torque_nm << (r.fell_back ? ", fell back" : "") << "\n";
    EXPECT_FALSE(r.fell_back) << scale;
    EXPECT_LE(r.e_max_rad, 1e-3) << scale;
    EXPECT_LE(r.last_move_e_max_rad, 1e-4) << scale;  // once converged
    EXPECT_NEAR(r.final_estimate.inertia_kgm2, 1.2, 0.01 * 1.2) << scale;
    EXPECT_NEAR(r.final_estimate.damping_nms, 1.0, 0.01) << scale;
    EXPECT_NEAR(r.final_estimate.gravity_torque_nm, 1.0, 0.01) << scale;
  }
}

}  // namespace
}  // namespace jointd
