#pragma once
// The loop's test rig: one joint, the paper's pendulum in process, behind a bus that misbehaves on
// cue. Shared by the safety and service tests of the loop.

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "hal/sim/sim_bus.hpp"
#include "loop/control_loop.hpp"

namespace jointd::test {

using namespace std::chrono_literals;

// The in-process plant, with a fault injected from tick `from` on: a bus status with its detail,
// or feedback that is frozen or offset. Records every torque written and every halt.
class FaultyBus final : public hal::JointBus {
 public:
  FaultyBus() : plant_({{PendulumParams{}, 0.0}}, 0.001, 0, 2) { plant_.configure(); }

  std::size_t joint_count() const noexcept override { return 1; }
  void configure() override {}
  // Re-enabling takes a while, and the disabled joint does not wait: it swings for 10 s.
  void activate() override {
    for (int i = 0; i < 10'000; ++i) plant_.write(JointArray<double>(1));
    plant_.activate();
    halted.reset();
  }
  void deactivate() noexcept override {}
  hal::IoStatus read(MonotonicClock::time_point deadline, JointArray<hal::JointFeedback>& fb) noexcept override {
    plant_.read(deadline, fb);
    on_ = reads_ >= from && reads_ < until;
    const bool on = on_;
    ++reads_;
    if (on && freeze)
      fb[0] = frozen_;
    else
      frozen_ = fb[0];
    if (on) fb[0].state.position_rad += position_offset_rad;
    return on ? status : hal::IoStatus::ok;
  }
  hal::IoStatus write(const JointArray<double>& torque_nm) noexcept override {
    if (halted) ++writes_after_halt;
    torques.push_back(torque_nm[0]);
    plant_.write(torque_nm);
    ++tick_;
    return on_ ? write_status : hal::IoStatus::ok;
  }
  void halt(hal::DriveStop stop) noexcept override {
    halted = stop;
    halt_tick = tick_;
    plant_.halt(stop);
  }
  hal::IoFault io_fault() const noexcept override { return {detail, 0}; }

  std::uint64_t from = std::numeric_limits<std::uint64_t>::max();  // the fault is on in [from, until)
  std::uint64_t until = std::numeric_limits<std::uint64_t>::max();
  hal::IoStatus status = hal::IoStatus::ok;
  hal::IoStatus write_status = hal::IoStatus::ok;
  FaultKind detail = FaultKind::feedback_lost;
  bool freeze = false;
  double position_offset_rad = 0.0;

  std::vector<double> torques;  // reserved by the rig: the loop must not see an allocation
  std::optional<hal::DriveStop> halted;
  std::uint64_t halt_tick = 0;
  int writes_after_halt = 0;

 private:
  hal::SimBus plant_;
  hal::JointFeedback frozen_;
  std::uint64_t tick_ = 0;   // writes
  std::uint64_t reads_ = 0;  // ticks
  bool on_ = false;
};

// One joint, the paper's pendulum and gains, a 1 rad move in 1 s starting at once.
struct Rig {
  explicit Rig(JointLimits limits = {}, FaultSettings faults = {}, PendulumParams model = {}, bool service = false) {
    const TrajectorySpec move{0.0, 30.0, {MoveSpec{1.0, 1.0, 0.0, 0.5}}};
    std::vector<LoopJoint> joints;
    joints.push_back({TrajectoryTable(move, model, 0.001), Controller(ControllerMode::combined, {}), limits, model});
    setup.period = 1ms;
    setup.overrun = {0, 0, 1};
    setup.max_bad_io_ticks = 3;
    faults.controlled_stop_s = 0.1;
    setup.faults = faults;
    setup.service = service;
    bus.torques.reserve(100000);  // 100 s at 1 kHz: any test run here, its stops included
    loop.emplace(bus, std::move(joints), setup, telemetry, events, heartbeat);
  }
  LoopOutcome run(std::stop_token stop = {}) { return loop->run(stop); }
  // Largest torque step between consecutive ticks from tick `from` on.
  double max_step_from(std::size_t from) const {
    double m = 0;
    for (std::size_t i = std::max<std::size_t>(from, 1); i < bus.torques.size(); ++i)
      m = std::max(m, std::abs(bus.torques[i] - bus.torques[i - 1]));
    return m;
  }
  LoopSetup setup;
  FaultyBus bus;
  SpscRing<TelemetrySample> telemetry{4096};
  SpscRing<LoopEvent> events{1024};
  Heartbeat heartbeat;
  std::optional<ControlLoop> loop;
};

}  // namespace jointd::test
