// The CiA 402 master's lifecycle against a scripted drive (and the simulated drive) over a
// socketpair: SYNC without holes from NMT start to the stop, heartbeats in order, a reboot mid-run,
// a stale statusword at start-up, stops that end disabled, the master heartbeat following the
// ticks, the heartbeat consumer cleared on a clean stop, and the enable guard.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <numbers>
#include <optional>
#include <thread>

#include "hal/can/can_error.hpp"
#include "hal/can/cia402_arm.hpp"
#include "hal/can/cia402_master.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/sdo.hpp"
#include "safety/exit_code.hpp"
#include "scripted_drive.hpp"
#include "simulated_bus.hpp"
#include "support/wait.hpp"

namespace jointd::can {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace std::chrono_literals;

const NodeId kNode = *NodeId::from(1);

class Lifecycle : public ::testing::Test {
 protected:
  void start(PdoMapping mapping = default_mapping(*NodeId::from(1))) {
    int fds[2];
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
    injector_.emplace(CanSocket::adopt(::dup(fds[0]), "injector"));  // frames "from the bus"
    drive_.emplace(kNode, mapping);
    drive_->start(fds[0]);
    master_fd_ = fds[1];
    DriveSetup d;
    d.node = kNode;
    d.mapping = mapping;
    d.torque_limit_nm = 10.0;
    setup_.drives = {d};
    setup_.interface = "pair";
    setup_.state_timeout = 300ms;
    setup_.feedback_budget = 20ms;  // generous: the machine is shared
  }
  // No configure(): the SDO set-up is not what these tests are about.
  Cia402Bus make_bus() { return Cia402Bus(setup_, CanSocket::adopt(master_fd_, "master-end")); }
  void TearDown() override { drive_.reset(); }
  hal::IoStatus tick(Cia402Bus& bus, JointArray<hal::JointFeedback>& fb, double torque_nm = 0.0) {
    const hal::IoStatus s = bus.read(hal::Clock::now() + 200ms, fb);
    JointArray<double> u(bus.joint_count());
    for (double& t : u) t = torque_nm;
    bus.write(u);
    return s;
  }
  // `count` ticks at zero torque, a period apart (setup_.period), each read ok.
  void ticks_a_period_apart(Cia402Bus& bus, int count) {
    JointArray<hal::JointFeedback> fb(1);
    for (int k = 0; k < count; ++k) {
      EXPECT_EQ(tick(bus, fb), hal::IoStatus::ok) << k;
      std::this_thread::sleep_for(setup_.period);
    }
  }
  // Each answer of the drive was counted as the SYNC it answers: no extra TPDO, no duplicate, no
  // miss.
  static void expect_each_answer_counted_once(const Cia402Bus& bus) {
    EXPECT_EQ(bus.status(0).extra_tpdos, 0u);
    EXPECT_EQ(bus.status(0).duplicate_tpdos, 0u);
    EXPECT_EQ(bus.status(0).missed_syncs, 0u);
  }
  void inject(std::uint16_t cob_id, std::initializer_list<std::uint8_t> data) {
    Frame f{.cob_id = cob_id, .dlc = static_cast<std::uint8_t>(data.size())};
    std::copy(data.begin(), data.end(), f.data.begin());
    ASSERT_EQ(injector_->send(f), TxStatus::sent);
  }
  // Where in the drive's log of NMT commands and SDO requests 0x1016:01 was written with `value`;
  // nullopt when it was not.
  std::optional<std::size_t> consumer_write(std::uint32_t value) const {
    const std::vector<Frame> log = drive_->lifecycle_frames();
    for (std::size_t i = 0; i < log.size(); ++i) {
      const auto r = decode_sdo_request(kNode, log[i]);
      if (r && r->kind == SdoRequestKind::write && r->object == cia301::kConsumerHeartbeat1 && r->data.raw() == value)
        return i;
    }
    return std::nullopt;
  }
  // Where the last NMT command of `command` is in that log.
  std::optional<std::size_t> last_nmt(NmtCommand command) const {
    const std::vector<Frame> log = drive_->lifecycle_frames();
    for (std::size_t i = log.size(); i-- > 0;)
      if (const auto n = decode_nmt(log[i]); n && n->command == command) return i;
    return std::nullopt;
  }

  Cia402BusSetup setup_;
  std::optional<CanSocket> injector_;
  std::optional<test::ScriptedDrive> drive_;
  int master_fd_ = -1;
};

// The largest gap between two SYNCs the drive received, and after how many SYNCs it came.
struct SyncGap {
  std::chrono::nanoseconds largest{0};
  std::size_t after_syncs = 0;
};
SyncGap largest_sync_gap(const std::vector<test::ScriptedDrive::Event>& events) {
  SyncGap gap;
  std::size_t syncs = 0;
  std::optional<test::ScriptedDrive::Clock::time_point> last;
  for (const auto& e : events) {
    if (e.kind != test::ScriptedDrive::Event::sync_received) continue;
    ++syncs;
    if (last && e.at - *last > gap.largest) gap = {e.at - *last, syncs - 1};
    last = e.at;
  }
  return gap;
}

// activate() → the daemon's start-up (logging, a read() of where the joints are, the loop thread
// starting: 100 ms each here) → ticks → a quick stop → deactivate() with its SDOs: SYNC never
// pauses for more than a period plus the wake-up latency of a thread. The tolerance is for a
// shared machine (the keeper and the scripted drive are ordinary threads, 9 builds beside them);
// without the keeper the gaps are 100 ms.
TEST_F(Lifecycle, SyncHasNoHoleFromNmtStartThroughTheTicksToTheStop) {
  start();
  setup_.period = 2ms;
  Cia402Bus bus = make_bus();
  bus.activate();
  std::this_thread::sleep_for(100ms);  // the daemon logs and opens its telemetry
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(bus.read(hal::Clock::now() + 200ms, fb), hal::IoStatus::ok);  // where the joints are
  std::this_thread::sleep_for(100ms);                                     // the loop thread wakes up
  auto next = hal::Clock::now();
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(tick(bus, fb), hal::IoStatus::ok) << k;
    next += setup_.period;
    std::this_thread::sleep_until(std::chrono::steady_clock::now() + (next - hal::Clock::now()));
  }
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed"));
  const auto events = drive_->events();
  EXPECT_GT(std::count_if(events.begin(), events.end(),
                          [](const auto& e) { return e.kind == test::ScriptedDrive::Event::sync_received; }),
            100);
  const SyncGap gap = largest_sync_gap(events);
  EXPECT_LE(gap.largest, setup_.period + 25ms) << "after SYNC " << gap.after_syncs;
  RecordProperty("largest_sync_gap_us", static_cast<int>(gap.largest.count() / 1000));
  // On the sender's side (the keeper's wake-up latency alone).
  EXPECT_LE(bus.largest_kept_sync_gap(), setup_.period + 25ms);
  EXPECT_GE(bus.largest_kept_sync_gap(), setup_.period);
  RecordProperty("largest_kept_sync_gap_us", static_cast<int>(bus.largest_kept_sync_gap().count() / 1000));
  EXPECT_THAT(bus.stop_report(), HasSubstr("largest SYNC gap outside the loop"));
}

// The hand-over when the drive answers late: its answers to the keeper's last SYNCs come 30 ms
// after the first of them, so the first tick waits for them while the keeper fills the holes of
// that wait; the answers to those SYNCs come in the same burst. Each is counted as the keeper's
// SYNC it answers: no extra TPDO, and no debt left for the first ticks' own answers to pay (a
// miss, and a tick that waits out its whole budget).
TEST_F(Lifecycle, AnswersToTheKeepersSyncsSentDuringTheHandOverAreTheirsNotExtraTpdos) {
  start();
  setup_.period = 1ms;
  setup_.feedback_budget = 100ms;  // the drive's 30 ms are within it, whatever the machine's load
  Cia402Bus bus = make_bus();
  bus.activate();
  drive_->delay_next_answer(30ms);    // later answers queue behind it
  std::this_thread::sleep_for(20ms);  // the daemon's start-up
  ticks_a_period_apart(bus, 10);
  expect_each_answer_counted_once(bus);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
}

// A drive later than the hand-over's wait (its 20 ms budget): the first tick waits for it, and
// until the first write() the keeper fills the holes of that wait too. Those SYNCs are counted
// before their answers are taken: no duplicates, no miss, and the next tick does not wait out its
// deadline for answers already taken.
TEST_F(Lifecycle, AnswersToTheKeepersSyncsDuringTheFirstTicksWaitAreTheirsNotDuplicates) {
  start();
  setup_.period = 1ms;
  setup_.feedback_budget = 20ms;
  Cia402Bus bus = make_bus();
  bus.activate();
  drive_->delay_next_answer(100ms);  // within the first tick's deadline (200 ms)
  std::this_thread::sleep_for(50ms);
  ticks_a_period_apart(bus, 6);
  expect_each_answer_counted_once(bus);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
}

// A drive that stays late (each answer goes out once 3 more SYNCs came): a read() before the first
// write() ends with its own SYNC's answer, which the keeper's SYNCs filling its wait bring out; it
// does not chase the answers to those SYNCs (each would need more of them) up to its deadline.
TEST_F(Lifecycle, AWaitTheKeeperFillsEndsWithItsOwnAnswer) {
  start();
  setup_.period = 2ms;
  setup_.feedback_budget = 100ms;
  Cia402Bus bus = make_bus();
  bus.activate();
  drive_->hold_answers(1000, 3);
  std::this_thread::sleep_for(20ms);  // the daemon's start-up
  JointArray<hal::JointFeedback> fb(1);
  const auto before = hal::Clock::now();
  EXPECT_EQ(bus.read(before + 500ms, fb), hal::IoStatus::ok);  // where the joints are
  EXPECT_LT(hal::Clock::now() - before, 250ms);                // about four periods, on a loaded machine more
  EXPECT_TRUE(fb[0].fresh);
  expect_each_answer_counted_once(bus);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
}

// The first read() after activate() hands over from the keeper: it waits for the answers to the
// keeper's last SYNC before its own SYNC goes out. That wait is not the read's budget, which is
// the time after its own SYNC: a drive that answers every SYNC in 30 ms, within the 50 ms budget,
// is fresh at a read that begins just after a keeper's SYNC (its hand-over waits about 30 ms).
// The same through Cia402Arm::read(), which hands over on every bus before their SYNCs.
template <typename Bus>
void expect_first_read_fresh_after_a_keepers_sync(Bus& bus, test::ScriptedDrive& drive) {
  bus.activate();
  for (int i = 0; i < 100; ++i) drive.delay_next_answer(30ms);
  const auto syncs = [&drive] {
    const std::vector<test::ScriptedDrive::Event> e = drive.events();
    return std::count_if(e.begin(), e.end(), [](const auto& x) { return x.kind == x.sync_received; });
  };
  const auto before = syncs();
  ASSERT_TRUE(jointd::test::eventually([&] { return syncs() > before; }, 2s));  // the keeper's SYNC
  JointArray<hal::JointFeedback> fb(1);
  EXPECT_EQ(bus.read(hal::Clock::now() + 50ms, fb), hal::IoStatus::ok);
  EXPECT_TRUE(fb[0].fresh);
  EXPECT_EQ(bus.status(0).missed_syncs, 0u);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
}

TEST_F(Lifecycle, TheHandOversWaitIsNotTheFirstReadsBudget) {
  start();
  setup_.period = 100ms;
  setup_.feedback_budget = 50ms;
  Cia402Bus bus = make_bus();
  expect_first_read_fresh_after_a_keepers_sync(bus, *drive_);
}

TEST_F(Lifecycle, TheHandOversWaitIsNotTheFirstArmReadsBudget) {
  start();
  setup_.period = 100ms;
  setup_.feedback_budget = 50ms;
  std::vector<std::unique_ptr<Cia402Bus>> buses;
  buses.push_back(std::make_unique<Cia402Bus>(setup_, CanSocket::adopt(master_fd_, "master-end")));
  Cia402Arm arm(std::move(buses), std::vector<std::size_t>{0});
  expect_first_read_fresh_after_a_keepers_sync(arm, *drive_);
}

// Pre-operational heartbeats queued since configure() (or a stop) are read after the NMT start:
// they are not the drive's state now.
TEST_F(Lifecycle, PreOperationalHeartbeatsQueuedBeforeTheStartAreIgnored) {
  start();
  Cia402Bus bus = make_bus();
  for (int k = 0; k < 5; ++k) inject(0x701, {0x7F});
  std::this_thread::sleep_for(20ms);  // queued on the master's socket
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(tick(bus, fb), hal::IoStatus::ok) << k;
  EXPECT_FALSE(bus.status(0).heartbeat);
}

// A drive's own SYNC or error behaviour puts it in pre-operational mid-run: seen in that tick,
// named with the EMCY that came with it.
TEST_F(Lifecycle, APreOperationalHeartbeatMidRunIsHeartbeatLostNamedWithItsEmcy) {
  start();
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(tick(bus, fb), hal::IoStatus::ok) << k;
  inject(0x081, {0x00, 0x81, 0x11, 0, 0, 0, 0, 0});  // EMCY 0x8100, error register 0x11
  inject(0x701, {0x7F});
  std::this_thread::sleep_for(5ms);
  EXPECT_EQ(tick(bus, fb), hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::heartbeat_lost);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("node 1 went pre-operational (last EMCY 0x8100 monitoring, communication)"));
}

TEST_F(Lifecycle, ABootUpMidRunIsDriveRebootedInTheTickItArrives) {
  start();
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(tick(bus, fb), hal::IoStatus::ok) << k;
  inject(0x701, {0x00});
  std::this_thread::sleep_for(5ms);
  EXPECT_EQ(tick(bus, fb), hal::IoStatus::drive_fault);
  EXPECT_EQ(bus.io_fault().kind, FaultKind::drive_rebooted);
  EXPECT_EQ(exit_code(FaultKind::drive_rebooted), kExitDriveFault);
  EXPECT_FALSE(allows_controlled_stop(FaultKind::drive_rebooted));
  bus.halt(hal::DriveStop::disable);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("node 1 rebooted"));
}

// The drive answers the first SYNC after the start ('switch on disabled'), then nothing more:
// start-up names the missing feedback, not a state the drive may long have left.
TEST_F(Lifecycle, AStaleStatuswordAtStartUpIsMissingFeedbackNotTheDrivesState) {
  start();
  drive_->delay_next_answer(0ms);
  drive_->delay_next_answer(10s);  // and every later answer queues behind it
  Cia402Bus bus = make_bus();
  try {
    bus.activate();
    FAIL() << "activate() succeeded without feedback";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 1 did not reach 'operation enabled': missing feedback: no TPDO from it for"));
    EXPECT_THAT(e.what(), HasSubstr("the last statusword, that old, was 0x0060 ('switch on disabled')"));
    EXPECT_THAT(e.what(), HasSubstr("its NMT state is unknown"));
    EXPECT_THAT(e.what(), Not(HasSubstr("stuck in")));
  }
}

// 0x605A = 5..8: the quick stop leaves the drive in quick stop active (the scripted drive stays
// there); the stop ends with transition 12 all the same.
TEST_F(Lifecycle, AQuickStopEndsInSwitchOnDisabled) {
  start();
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) tick(bus, fb, 0.5);
  bus.halt(hal::DriveStop::quick_stop);
  bus.deactivate();
  EXPECT_EQ(drive_->controlword(), cia402::controlword::kDisableVoltage);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::switch_on_disabled);
  EXPECT_THAT(bus.stop_report(), HasSubstr("quick stop confirmed, then disable voltage"));
}

// Once disabled, the drive's consumer of the master heartbeat is cleared before the NMT command:
// no EMCY 0x8130 after a normal stop. The next activate() arms it again before the NMT start.
TEST_F(Lifecycle, ACleanStopClearsTheHeartbeatConsumerBeforeTheNmtCommandAndActivateArmsItAgain) {
  start();
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) tick(bus, fb);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("heartbeat consumers (0x1016:01) and SYNC periods (0x1006) cleared"));
  // The drive's thread logs what it took in: wait for it.
  ASSERT_TRUE(jointd::test::eventually([&] { return last_nmt(NmtCommand::enter_pre_operational).has_value(); }));
  const auto cleared = consumer_write(0);
  ASSERT_TRUE(cleared);
  EXPECT_LT(*cleared, *last_nmt(NmtCommand::enter_pre_operational));

  bus.activate();
  const auto armed = consumer_write(127u << 16 | 300u);
  ASSERT_TRUE(armed);
  EXPECT_LT(*armed, *last_nmt(NmtCommand::start));
  bus.deactivate();
}

// A drive that stops answering: the stop is not confirmed, and no SDO is tried on it.
TEST_F(Lifecycle, AStopThatIsNotConfirmedLeavesTheConsumerAlone) {
  start();
  Cia402Bus bus = make_bus();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  for (int k = 0; k < 3; ++k) tick(bus, fb);
  drive_->delay_next_answer(10s);
  bus.halt(hal::DriveStop::disable);
  bus.deactivate();
  EXPECT_THAT(bus.stop_report(), HasSubstr("stopping not confirmed"));
  ASSERT_TRUE(jointd::test::eventually([&] { return last_nmt(NmtCommand::enter_pre_operational).has_value(); }));
  EXPECT_FALSE(consumer_write(0));
}

// The scripted drive's joint turns 1000 increments a SYNC (6 rad/s at 1 ms) whether enabled or not.
PdoMapping mapping_without_velocity() {
  using namespace pdo_object;
  PdoMapping m = default_mapping(kNode);
  PdoLayout t;
  t.cob_id = 0x181;
  t.transmission_type = 1;
  for (const MappedObject& o : {kStatusword, kPositionActual, kTorqueActual}) EXPECT_TRUE(t.add(o));
  m.tpdos[0] = t;
  m.tpdo_count = 1;
  return m;
}

TEST_F(Lifecycle, AMovingJointIsNotEnabled) {
  start(mapping_without_velocity());
  setup_.enable_guard = {.max_velocity_rad_s = 0.05, .wait = 200ms};
  Cia402Bus bus = make_bus();
  try {
    bus.activate();
    FAIL() << "a moving joint was enabled";
  } catch (const hal::EnableRefused& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 1 not enabled: its joint still moves at 5.99 rad/s"));
  }
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::switched_on);
  EXPECT_NE(drive_->controlword(), cia402::controlword::kEnableOperation);
}

TEST_F(Lifecycle, AJointThatComesToRestIsEnabled) {
  start(mapping_without_velocity());
  setup_.enable_guard = {.max_velocity_rad_s = 0.05, .wait = 2s};
  std::atomic<bool> moving{true};
  drive_->set_position_of([&moving, last = std::int32_t{0}](std::uint64_t n) mutable {
    if (moving) last = static_cast<std::int32_t>(1000 * n);
    return last;
  });
  Cia402Bus bus = make_bus();
  const auto t0 = hal::Clock::now();
  std::jthread brake([&] {
    std::this_thread::sleep_for(150ms);
    moving = false;
  });
  bus.activate();
  EXPECT_GE(hal::Clock::now() - t0, 150ms);
  EXPECT_EQ(bus.status(0).power_state, cia402::PowerState::operation_enabled);
}

// The master heartbeat follows the ticks: when they stop, it stops; when they come again, so does it.
TEST(MasterHeartbeat, StopsWhenTheTicksStop) {
  test::SimulatedBus sim(1);
  Cia402BusSetup setup = sim.setup;
  setup.master_heartbeat = 10ms;
  Cia402Bus bus(setup, sim.master_socket("master-end"));
  bus.configure();
  bus.activate();
  JointArray<hal::JointFeedback> fb(1);
  const auto ticks_for = [&](std::chrono::milliseconds d) {
    const auto end = hal::Clock::now() + d;
    while (hal::Clock::now() < end) {
      bus.read(hal::Clock::now() + 20ms, fb);
      bus.write(JointArray<double>(1));
      std::this_thread::sleep_for(1ms);
    }
  };
  ticks_for(100ms);
  const std::uint64_t ticking = bus.heartbeats_sent();
  std::this_thread::sleep_for(100ms);  // a stalled loop: no SYNC either (the keeper was released)
  const std::uint64_t stalled = bus.heartbeats_sent();
  // At most kStillPeriods more: the heartbeat stands still once the ticks did for that long.
  EXPECT_LE(stalled - ticking, static_cast<std::uint64_t>(HeartbeatProducer::kStillPeriods));
  EXPECT_LT(stalled - ticking, 5u);  // 10 periods stalled
  ticks_for(100ms);
  EXPECT_GE(bus.heartbeats_sent() - stalled, 5u);
  bus.deactivate();
}

}  // namespace
}  // namespace jointd::can
