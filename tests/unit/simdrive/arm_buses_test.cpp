// Two SimDrives on two buses behind one coupled arm (hal/simdrive/arm_plant.hpp), driven as a
// lock-step master drives them: per cycle a SYNC on each bus, the TPDOs, then each drive's
// set-point. The buses' threads may handle a cycle's SYNCs in either order, and the buses' SYNC
// counts differ after enabling (a bus enabled first keeps its SYNC running, hal/can/sync_keeper.hpp).
// Whatever the order, every TPDO must report the arm at its SYNC and every torque must act one
// cycle after it was sent: the in-process integration with each joint's torque one tick late.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hal/can/cia402_objects.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sync.hpp"
#include "hal/simdrive/arm_plant.hpp"
#include "hal/simdrive/drive_units.hpp"
#include "hal/simdrive/sim_drive.hpp"
#include "model/arm_rk4.hpp"
#include "model/urdf_arm.hpp"

namespace jointd::simdrive {
namespace {

using namespace std::chrono_literals;
using can::Frame;

constexpr std::size_t kJoints = 2;
constexpr double kPeriodS = 0.001;
constexpr int kSubsteps = 4;
constexpr std::uint32_t kIncrements = 1u << 20;
constexpr std::array<std::uint32_t, kJoints> kRatedTorqueMnm{20000, 5000};
const can::NodeId kNode = *can::NodeId::from(1);  // node 1 on each bus

std::unique_ptr<UrdfArm> two_link() {
  return std::make_unique<UrdfArm>(UrdfArm::from_urdf_file("config/two-link.urdf", "base_link", "tool"));
}

/// The set-point the master sends after cycle k's TPDOs, ‰ of joint j's rated torque.
std::int16_t command_permille(std::size_t j, int k) {
  const double amplitude = j == 0 ? 400.0 : 300.0;
  return static_cast<std::int16_t>(std::lround(amplitude * std::sin(0.01 * k + static_cast<double>(j))));
}

/// Which bus's SYNC of cycle k is handled first, per pattern.
enum class Order { a_first, b_first, alternating, random };

bool b_first(Order order, int k, std::uint64_t& random_state) {
  switch (order) {
    case Order::a_first: return false;
    case Order::b_first: return true;
    case Order::alternating: return k % 2 == 1;
    case Order::random: random_state = random_state * 6364136223846793005ull + 1442695040888963407ull; break;
  }
  return (random_state >> 62) & 1u;
}

class TwoBuses {
 public:
  TwoBuses() : arm_(two_link(), {0.0, 0.0}, kPeriodS, kSubsteps) {
    DriveTiming timing;
    timing.period_s = kPeriodS;
    timing.heartbeat_ms = 0;
    timing.plant_substeps = kSubsteps;
    for (std::size_t j = 0; j < kJoints; ++j) {
      const DriveSettings settings{.node_id = kNode,
                                   .rated_torque_mnm = kRatedTorqueMnm[j],
                                   .increments_per_revolution = kIncrements,
                                   .arm_joint = j};
      drives_[j].emplace(settings, timing, FaultPlan{}, &arm_);
      drives_[j]->power_on(now_);
    }
  }

  /// docs/design.md's enable sequence on joint j's bus alone (CST, NMT start, shutdown, switch
  /// on, enable operation with zero torque), one SYNC per step.
  void enable(std::size_t j) {
    receive(j, can::encode_sdo_write_request(kNode, can::cia402::kModesOfOperation, can::SdoData::of(std::int8_t{10})));
    Frame start = can::encode_nmt_all(can::NmtCommand::start);
    start.data[1] = kNode.value();
    receive(j, start);
    sync(j);
    for (const std::uint16_t cw : {std::uint16_t{0x06}, std::uint16_t{0x07}, std::uint16_t{0x0F}}) {
      set_point(j, cw, 0);
      sync(j);
    }
    ASSERT_EQ(drives_[j]->power_state(), PowerState::operation_enabled);
  }

  /// A SYNC on joint j's bus alone (a bus's SYNC kept running while another enables).
  std::optional<std::int32_t> sync(std::size_t j) {
    now_ += 1ms;
    return tpdo_position(receive(j, can::encode_sync()));
  }
  void set_point(std::size_t j, std::uint16_t controlword, std::int16_t torque_permille) {
    receive(j, can::pack_pdo(can::default_rpdo1(kNode),
                             {.controlword = controlword, .target_torque_permille = torque_permille}));
  }
  JointState state(std::size_t j) const { return arm_.state(j); }

 private:
  std::vector<Frame> receive(std::size_t j, const Frame& f) {
    const auto out = drives_[j]->on_frame(f, now_);
    return {out.begin(), out.end()};
  }
  static std::optional<std::int32_t> tpdo_position(const std::vector<Frame>& frames) {
    can::ProcessData d;
    for (const Frame& f : frames) {
      if (can::unpack_pdo(can::default_tpdo1(kNode), f, d)) return d.position_actual_inc;
    }
    return std::nullopt;
  }

  ArmPlant arm_;
  std::array<std::optional<SimDrive>, kJoints> drives_;
  SimDrive::Time now_{};
};

/// From cycle `b_quiet_from` on, bus B sends nothing (its master side failed): its joint keeps
/// the torque latched at its last SYNC, and bus A's cycles go on stepping the arm.
void expect_cycles_match_the_one_tick_late_integration(Order order, int extra_syncs_on_a,
                                                       int b_quiet_from = std::numeric_limits<int>::max()) {
  SCOPED_TRACE("order " + std::to_string(static_cast<int>(order)) + ", bus A ahead by " +
               std::to_string(extra_syncs_on_a) + ", bus B quiet from cycle " + std::to_string(b_quiet_from));
  TwoBuses buses;
  buses.enable(0);
  buses.enable(1);
  // The arm hangs at rest (q = 0, zero torque): the SYNCs so far moved nothing.
  for (int i = 0; i < extra_syncs_on_a; ++i) buses.sync(0);

  auto model = two_link();
  std::array<double, kJoints> q{buses.state(0).position_rad, buses.state(1).position_rad};
  std::array<double, kJoints> qd{buses.state(0).velocity_rad_s, buses.state(1).velocity_rad_s};
  std::array<double, kJoints> acting_nm{};  // latched at the SYNC before
  std::array<double, kJoints> sent_nm{};    // sent after the last cycle's TPDOs
  std::uint64_t random_state = 12345;
  double moved_rad = 0.0;
  // Within B's drive's SYNC watchdog (0.1 s) once B is quiet.
  const int cycles = b_quiet_from > 1450 ? 1500 : b_quiet_from + 50;
  for (int k = 1; k <= cycles; ++k) {
    const bool b_quiet = k >= b_quiet_from;
    integrate_arm_rk4(*model, q, qd, acting_nm, kPeriodS, kSubsteps);  // the step of SYNC k
    acting_nm[0] = sent_nm[0];                                         // latched at SYNC k
    if (!b_quiet) acting_nm[1] = sent_nm[1];
    const std::array<std::size_t, kJoints> first_second = b_first(order, k, random_state)
                                                              ? std::array<std::size_t, kJoints>{1, 0}
                                                              : std::array<std::size_t, kJoints>{0, 1};
    for (const std::size_t j : first_second) {
      if (j == 1 && b_quiet) continue;
      const std::optional<std::int32_t> reported = buses.sync(j);
      ASSERT_TRUE(reported) << "cycle " << k << " joint " << j;
      ASSERT_EQ(*reported, position_increments(q[j], kIncrements)) << "cycle " << k << " joint " << j;
    }
    for (std::size_t j = 0; j < kJoints; ++j) {
      ASSERT_NEAR(buses.state(j).position_rad, q[j], 1e-12) << "cycle " << k << " joint " << j;
      ASSERT_NEAR(buses.state(j).velocity_rad_s, qd[j], 1e-12) << "cycle " << k << " joint " << j;
    }
    for (const std::size_t j : first_second) {
      if (j == 1 && b_quiet) continue;
      const std::int16_t permille = command_permille(j, k);
      buses.set_point(j, 0x0F, permille);
      sent_nm[j] = torque_nm(permille, kRatedTorqueMnm[j]);
    }
    moved_rad = std::max(moved_rad, std::abs(q[0]));
  }
  if (b_quiet_from > cycles) {
    EXPECT_GT(moved_rad, 0.1);  // the arm moved: a torque in the wrong step shows
  }
}

TEST(ArmOnTwoBuses, EveryCycleIsTheOneTickLateIntegrationWhicheverBusHandlesItsSyncFirst) {
  for (const Order order : {Order::a_first, Order::b_first, Order::alternating, Order::random}) {
    expect_cycles_match_the_one_tick_late_integration(order, 0);
  }
}

TEST(ArmOnTwoBuses, TheSameWhenOneBusSentMoreSyncsWhileTheOtherEnabled) {
  for (const int extra : {1, 3}) {
    for (const Order order : {Order::a_first, Order::b_first, Order::alternating, Order::random}) {
      expect_cycles_match_the_one_tick_late_integration(order, extra);
    }
  }
}

TEST(ArmOnTwoBuses, ABusWhoseSyncsStopHoldsNoOtherBusUp) {
  for (const Order order : {Order::a_first, Order::b_first, Order::random}) {
    expect_cycles_match_the_one_tick_late_integration(order, 1, 400);
  }
}

}  // namespace
}  // namespace jointd::simdrive
