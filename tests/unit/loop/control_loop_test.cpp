#include "loop/control_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "config/daemon_config.hpp"
#include "config/simulation_config.hpp"
#include "daemon/loop_config.hpp"
#include "hal/sim/sim_bus.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/wait.hpp"

namespace jointd {
namespace {

// The loop as jointd builds it, on the in-process plant, from a config file.
struct LoopOnSimPlant {
  explicit LoopOnSimPlant(const DaemonConfig& c)
      : config(c), bus(setups(c), c.control_period_s, c.sim.delay_ticks, c.sim.plant_substeps) {
    bus.configure();
    loop.emplace(bus, make_loop_joints(c), make_loop_setup(c), telemetry, events, heartbeat);
  }
  static std::vector<hal::SimJointSetup> setups(const DaemonConfig& c) {
    std::vector<hal::SimJointSetup> s;
    for (const DaemonJoint& j : c.joints) s.push_back({j.plant, j.trajectory.initial_position_rad});
    return s;
  }
  DaemonConfig config;
  hal::SimBus bus;
  SpscRing<TelemetrySample> telemetry{8192};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

TEST(ControlLoop, OnTheInProcessPlantReproducesTheOfflineSimulatorExactly) {
  const DaemonConfig config = load_daemon_config("tests/data/daemon-short.yaml");
  LoopOnSimPlant rig(config);
  EXPECT_TRUE(rig.loop->run(std::stop_token{}).completed());
  const SimResult offline = simulate(to_sim_run(config), false);
  const LoopStats& st = rig.loop->stats();
  EXPECT_EQ(st.cycles, config.total_ticks());
  ASSERT_EQ(st.tracking.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(st.tracking[j].count(), offline.joints[j].metrics.count());
    EXPECT_NEAR(st.tracking[j].e_max_rad(), offline.joints[j].metrics.e_max_rad(), 1e-12);
    EXPECT_NEAR(st.tracking[j].rmse_rad(), offline.joints[j].metrics.rmse_rad(), 1e-12);
  }
  EXPECT_GT(st.tracking[0].e_max_rad(), 1e-3);  // the modelled error and delay are visible
}

TEST(ControlLoop, PushesOneTelemetrySamplePerTickAndBeatsTheHeartbeat) {
  LoopOnSimPlant rig(load_daemon_config("tests/data/daemon-short.yaml"));
  rig.loop->run(std::stop_token{});
  std::uint64_t expected_tick = 0;
  rig.telemetry.drain([&](const TelemetrySample& s) {
    EXPECT_EQ(s.tick, expected_tick++);
    EXPECT_EQ(s.joint_count, 2u);
  });
  EXPECT_EQ(expected_tick, rig.config.total_ticks());
  EXPECT_EQ(rig.heartbeat.count(), rig.config.total_ticks());
  EXPECT_EQ(rig.loop->stats().telemetry_dropped, 0u);
}

TEST(ControlLoop, AFullTelemetryRingDropsAndCountsInsteadOfBlocking) {
  LoopOnSimPlant rig(load_daemon_config("tests/data/daemon-short.yaml"));
  SpscRing<TelemetrySample> tiny(16);
  SpscRing<LoopEvent> events(1024);
  Heartbeat hb;
  ControlLoop loop(rig.bus, make_loop_joints(rig.config), make_loop_setup(rig.config), tiny, events, hb);
  EXPECT_TRUE(loop.run(std::stop_token{}).completed());
  EXPECT_EQ(loop.stats().telemetry_dropped, rig.config.total_ticks() - tiny.capacity());
}

TEST(ControlLoop, StopsWhenAsked) {
  LoopOnSimPlant rig(load_daemon_config("tests/data/daemon-short.yaml"));
  std::stop_source stop;
  std::jthread stopper([&] {
    EXPECT_TRUE(test::eventually([&] { return rig.loop->cycles() >= 50; }));
    stop.request_stop();
  });
  const LoopOutcome outcome = rig.loop->run(stop.get_token());
  ASSERT_TRUE(outcome.fault);
  EXPECT_EQ(outcome.fault->kind, FaultKind::stop_requested);
  EXPECT_EQ(outcome.fault->reaction, FaultReaction::controlled_stop);
  EXPECT_EQ(outcome.exit_code(), kExitOk);
  // The controlled stop follows the tick that saw the request: from rest, its 0.5 s deceleration
  // (faults.controlled_stop_s by default; its last tick at rest), then 0.1 s held at rest.
  EXPECT_EQ(rig.loop->stats().cycles, outcome.fault->tick + 500 + 100);
}

TEST(ControlLoop, TheTickAllocatesNothing) {
  LoopOnSimPlant rig(load_daemon_config("tests/data/daemon-short.yaml"));
  test::start_counting_allocations();
  rig.loop->run(std::stop_token{});
  const test::AllocationCounts counts = test::stop_counting_allocations();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(rig.loop->stats().cycles, rig.config.total_ticks());
}

}  // namespace
}  // namespace jointd
