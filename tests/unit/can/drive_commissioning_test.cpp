// Commissioning against a scripted drive as it ships, over a socketpair: the exact SDO sequence
// (golden frames), the refusals with their messages, the reset-node fallback, jointd's heartbeat.
#include "hal/can/drive_commissioning.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "frame_testing.hpp"
#include "hal/can/cia402_master.hpp"
#include "scripted_dictionary.hpp"

namespace jointd::can {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using namespace std::chrono_literals;
using test::DictionaryBus;
using test::ScriptedDictionary;

const NodeId kNode = *NodeId::from(1);

Frame r(std::uint16_t index, std::uint8_t sub) { return encode_sdo_read_request(kNode, {index, sub}); }
template <std::integral T>
Frame w(std::uint16_t index, std::uint8_t sub, T value) {
  return encode_sdo_write_request(kNode, {index, sub}, SdoData::of<T>(value));
}
std::uint32_t u32(std::uint32_t v) { return v; }
std::uint8_t u8(int v) { return static_cast<std::uint8_t>(v); }
std::uint16_t u16(int v) { return static_cast<std::uint16_t>(v); }

class Commissioning : public ::testing::Test {
 protected:
  void start(ScriptedDictionary drive) { bus_.emplace(std::vector{std::move(drive)}); }
  Cia402Bus make_master() { return Cia402Bus(setup_, CanSocket::adopt(bus_->master_fd(), "master-end")); }
  // The commissioning alone, on the drive as it is (no reset, no heartbeat).
  CommissionedDrive commission() {
    master_sdo_.emplace(*bus_);
    return commission_drive(master_sdo_->sdo, drive_, settings_);
  }
  std::string refusal() {
    try {
      commission();
    } catch (const CanError& e) {
      return e.what();
    }
    ADD_FAILURE() << "commissioning succeeded";
    return {};
  }
  ScriptedDictionary& scripted() { return bus_->drive(0); }

  Cia402BusSetup setup_ = [] {
    Cia402BusSetup s;
    s.interface = "pair";
    s.drives.push_back({});
    s.boot_timeout = 200ms;
    return s;
  }();
  DriveSetup drive_;
  CommissioningSettings settings_;
  std::optional<DictionaryBus> bus_;
  std::optional<test::MasterSdo> master_sdo_;
};

// The whole start-up on a drive as it ships, frame by frame: what docs/drives.md describes.
TEST_F(Commissioning, TheStartUpSequenceOnADriveAsShippedFrameByFrame) {
  start(ScriptedDictionary::as_shipped(kNode));
  Cia402Bus master = make_master();
  master.configure();
  const auto lock = bus_->lock();
  const std::vector<Frame> expected = {
      // safe start: a drive still enabled by a crashed run drops its torque first
      w(0x6040, 0, std::uint16_t{0}),
      w(0x6071, 0, std::int16_t{0}),
      // identity
      r(0x1000, 0),
      r(0x1008, 0),
      // RPDO1: invalid keeping its COB-ID, mapping cleared, entries, count, type, its deadline
      // (100 ms, read before write), valid
      r(0x1400, 1),
      w(0x1400, 1, u32(0x80000201)),
      w(0x1600, 0, u8(0)),
      w(0x1600, 1, u32(0x60400010)),
      w(0x1600, 2, u32(0x60710010)),
      w(0x1600, 0, u8(2)),
      w(0x1400, 2, u8(1)),
      r(0x1400, 5),
      w(0x1400, 5, u16(100)),
      w(0x1400, 1, u32(0x201)),
      // TPDO1: synchronous, so no timers
      r(0x1800, 1),
      w(0x1800, 1, u32(0x80000181)),
      w(0x1A00, 0, u8(0)),
      w(0x1A00, 1, u32(0x60410010)),
      w(0x1A00, 2, u32(0x60640020)),
      w(0x1A00, 3, u32(0x60770010)),
      w(0x1A00, 0, u8(3)),
      w(0x1800, 2, u8(1)),
      w(0x1800, 1, u32(0x181)),
      // RPDO2 not used: made invalid
      r(0x1401, 1),
      w(0x1401, 1, u32(0x80000301)),
      // TPDO2
      r(0x1801, 1),
      w(0x1801, 1, u32(0x80000281)),
      w(0x1A01, 0, u8(0)),
      w(0x1A01, 1, u32(0x606C0020)),
      w(0x1A01, 2, u32(0x60610008)),
      w(0x1A01, 0, u8(2)),
      w(0x1801, 2, u8(1)),
      w(0x1801, 1, u32(0x281)),
      // RPDO3, TPDO3 (its "no RTR" bit kept), RPDO4 not used; the drive has no TPDO4
      r(0x1402, 1),
      w(0x1402, 1, u32(0x80000401)),
      r(0x1802, 1),
      w(0x1802, 1, u32(0xC0000381)),
      r(0x1403, 1),
      w(0x1403, 1, u32(0x80000501)),
      r(0x1803, 1),
      // timing: 1 ms; 0x60C2's exponent first, −3
      r(0x1006, 0),
      w(0x1006, 0, u32(1000)),
      r(0x60C2, 2),
      w(0x60C2, 2, std::int8_t{-3}),
      r(0x60C2, 1),
      w(0x60C2, 1, u8(1)),
      // CST
      r(0x6502, 0),
      w(0x6060, 0, std::int8_t{10}),
      r(0x6061, 0),
      // units
      r(0x60A9, 0),
      r(0x6076, 0),
      // limits: 10 N·m at the joint is 5000 ‰ of 2 N·m; EMCY inhibit 10 ms
      r(0x6072, 0),
      w(0x6072, 0, u16(5000)),
      r(0x1015, 0),
      w(0x1015, 0, u16(100)),
      // heartbeat 0 as the drive has it: not written; master heartbeat watched: node 127,
      // 300 ms; then quick stop
      r(0x1017, 0),
      r(0x1016, 1),
      w(0x1016, 1, u32(0x007F012C)),
      r(0x6007, 0),
      w(0x6007, 0, std::int16_t{3}),
      // the first known statusword
      r(0x6041, 0),
  };
  EXPECT_EQ(scripted().sdo_requests, expected);
  // One frame in raw bytes, as candump shows it: 601#2300140101020080.
  EXPECT_EQ(scripted().sdo_requests.at(5), test::frame(0x601, {0x23, 0x00, 0x14, 0x01, 0x01, 0x02, 0x00, 0x80}));
  EXPECT_THAT(scripted().nmt_commands, ElementsAre(NmtCommand::reset_communication));
  EXPECT_EQ(scripted().get({0x6040, 0})->raw(), 0u);
  EXPECT_DOUBLE_EQ(master.rated_torque_nm(0), 2.0);
  EXPECT_THAT(master.setup_report(), HasSubstr("node 1 AB12 (device type 0x00020192): 1 RPDO(s), 2 TPDO(s)"));
}

TEST_F(Commissioning, ADriveThatIgnoresResetCommunicationIsResetOnce) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.reset_communications_ignored = 1;
  start(d);
  Cia402Bus master = make_master();
  master.configure();
  const auto lock = bus_->lock();
  EXPECT_THAT(scripted().nmt_commands, ElementsAre(NmtCommand::reset_communication, NmtCommand::reset_node));
}

TEST_F(Commissioning, NoBootUpAfterTheResetNodeEither) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(*NodeId::from(9));  // nobody at node 1
  start(d);
  Cia402Bus master = make_master();
  try {
    master.configure();
    FAIL() << "configure() succeeded without a boot-up";
  } catch (const CanError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no boot-up from node(s) 1 on master-end within 0.2 s after NMT reset "
                                    "communication and reset node"));
  }
}

TEST_F(Commissioning, ADriveThatRefusesTheSafeStartIsResetAsANode) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.write_aborts[ScriptedDictionary::key({0x6040, 0})] = SdoAbortCode::cannot_store_device_state;
  start(d);
  Cia402Bus master = make_master();
  try {
    master.configure();
  } catch (const CanError&) {
  }
  const auto lock = bus_->lock();
  ASSERT_FALSE(scripted().nmt_commands.empty());
  EXPECT_EQ(scripted().nmt_commands[0], NmtCommand::reset_node);
}

TEST_F(Commissioning, ASilentDriveIsStillResetThenCommissioned) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.answers_sdo = false;  // NMT stopped: no SDO until the reset
  start(d);
  setup_.sdo_timeout = 50ms;
  Cia402Bus master = make_master();
  master.configure();
  const auto lock = bus_->lock();
  EXPECT_THAT(scripted().nmt_commands, ElementsAre(NmtCommand::reset_communication));
  EXPECT_EQ(scripted().get({0x6060, 0})->raw(), 10u);
}

TEST_F(Commissioning, AProfileOtherThan402IsRefused) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x1000, 0}, SdoData::of(std::uint32_t{0x00030191}), false);
  start(d);
  EXPECT_THAT(refusal(), HasSubstr("node 1: device type (0x1000) is 0x00030191: device profile 401, not 402"));
}

TEST_F(Commissioning, AnotherVendorThanExpectedIsRefusedWithBothValues) {
  start(ScriptedDictionary::as_shipped(kNode));
  drive_.expected_vendor_id = 0x00000195;
  EXPECT_THAT(refusal(), HasSubstr("vendor-ID (0x1018:01) is 0x0000029C, the config expects 0x00000195"));
}

TEST_F(Commissioning, ExpectedIdentityMatches) {
  start(ScriptedDictionary::as_shipped(kNode));
  drive_.expected_vendor_id = 0x0000029C;
  drive_.expected_product_code = 0x00001234;
  EXPECT_EQ(commission().device_name, "AB12");
}

TEST_F(Commissioning, AMappingAbortNamesTheEntryAndTheDrivesText) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.write_aborts[ScriptedDictionary::key({0x1A00, 3})] = SdoAbortCode::object_not_mappable;
  start(d);
  const std::string e = refusal();
  EXPECT_THAT(e, HasSubstr("node 1: object 0x1A00:03: SDO write of 1618411536 aborted by the drive"));
  EXPECT_THAT(e, HasSubstr("(0x06040041)"));
}

TEST_F(Commissioning, AnUnknownVelocityUnitIsRefusedWithItsCode) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x60A9, 0}, SdoData::of(std::uint32_t{0x00B44800}));
  start(d);
  EXPECT_THAT(refusal(),
              HasSubstr("node 1: velocity unit 0x00B44800 (0x60A9, SI unit velocity) is not one jointd converts"));
}

TEST_F(Commissioning, TheVelocityUnitComesFrom60A9OrTheConfig) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x60A9, 0}, SdoData::of(std::uint32_t{0xFDB44700}));  // 0.001 rpm
  start(d);
  drive_.gear_ratio = 10.0;
  const DriveUnits u = commission().units;
  EXPECT_NEAR(u.velocity_rad_s(600'000), 2 * std::numbers::pi, 1e-12);  // 600 rpm at the motor, 1 rev/s
}

TEST_F(Commissioning, ADriveWithout60A9UsesTheConfiguredUnitAndSaysSo) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.objects.erase(ScriptedDictionary::key({0x60A9, 0}));
  d.objects.erase(ScriptedDictionary::key({0x1006, 0}));
  start(d);
  drive_.velocity_unit = kVelocityRpm;
  const CommissionedDrive c = commission();
  EXPECT_NEAR(c.units.velocity_rad_s(60), 2 * std::numbers::pi, 1e-12);
  EXPECT_THAT(c.report, HasSubstr(", no 0x1006, no 0x60A9"));
}

TEST_F(Commissioning, SupportedModesWithoutCstAreRefused) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x6502, 0}, SdoData::of(std::uint32_t{0x00000085}), false);
  start(d);
  EXPECT_THAT(refusal(),
              HasSubstr("supported drive modes (0x6502) is 0x00000085: bit 9 (cyclic synchronous torque) is clear"));
}

TEST_F(Commissioning, ASlowModeSwitchIsWaitedFor) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.mode_lag_reads = 3;
  start(d);
  settings_.mode_poll_interval = 10ms;
  commission();
  const auto lock = bus_->lock();
  EXPECT_EQ(std::count(scripted().sdo_requests.begin(), scripted().sdo_requests.end(), r(0x6061, 0)), 4);
}

TEST_F(Commissioning, AModeNeverReachedNamesTheLastValue) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.mode_never_follows = true;
  start(d);
  settings_.mode_switch_timeout = 100ms;
  settings_.mode_poll_interval = 10ms;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(refusal(),
              HasSubstr("modes of operation display (0x6061) still reads -1 0.1 s after setting 0x6060 = 10"));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
}

TEST_F(Commissioning, RatedTorqueZeroIsWrittenFromTheConfigOrRefused) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x6076, 0}, SdoData::of(std::uint32_t{0}));
  start(d);
  EXPECT_THAT(refusal(), HasSubstr("motor rated torque (0x6076) is 0 mN·m"));
  drive_.rated_torque_mnm = 1500;
  master_sdo_.reset();
  bus_.reset();
  start(d);
  EXPECT_DOUBLE_EQ(commission().units.rated_torque_nm, 1.5);
}

TEST_F(Commissioning, ZeroAtStartTakesThePositionAtStartUpAsTheOffset) {
  start(ScriptedDictionary::as_shipped(kNode));
  drive_.zero_at_start = true;
  drive_.direction = -1;
  const DriveUnits u = commission().units;
  EXPECT_EQ(u.position_offset_inc, 123456);
  EXPECT_DOUBLE_EQ(u.position_rad(123456), 0.0);
  EXPECT_LT(u.position_rad(123456 + 1000), 0.0);
}

TEST_F(Commissioning, OptionalObjectsAreWrittenWhenConfigured) {
  start(ScriptedDictionary::as_shipped(kNode));
  drive_.quick_stop_option_code = 6;
  drive_.abort_connection = AbortConnectionOption::disable_voltage;
  drive_.write_max_torque = false;
  settings_.consumer_time_ms = 150;
  settings_.heartbeat_producer_ms = 50;
  commission();
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x605A, 0})->raw(), 6u);
  EXPECT_EQ(scripted().get({0x6007, 0})->raw(), 2u);
  EXPECT_EQ(scripted().get({0x6072, 0})->raw(), 3000u);  // left as shipped
  EXPECT_EQ(scripted().get({0x1016, 1})->raw(), 0x007F0096u);
  EXPECT_EQ(scripted().get({0x1017, 0})->raw(), 50u);
}

// CiA 301: 0x1019 may change only while 0x1006 is 0 (CANopenNode refuses it otherwise), so the
// counter goes in between a 0x1006 of 0 and the period.
TEST_F(Commissioning, TheSyncCounterIsSetWhileTheCyclePeriodIsZero) {
  ScriptedDictionary drive = ScriptedDictionary::as_shipped(kNode);
  drive.set({0x1019, 0}, SdoData::of<std::uint8_t>(0));
  drive.set({0x1006, 0}, SdoData::of<std::uint32_t>(500));  // running at another period
  start(std::move(drive));
  settings_.sync_counter_overflow = 10;
  commission();
  const auto lock = bus_->lock();
  const std::vector<Frame>& sent = scripted().sdo_requests;
  const auto at = [&](const Frame& f) { return std::find(sent.begin(), sent.end(), f) - sent.begin(); };
  const auto zero = at(w(0x1006, 0, u32(0))), counter = at(w(0x1019, 0, u8(10))), period = at(w(0x1006, 0, u32(1000)));
  ASSERT_LT(period, static_cast<std::ptrdiff_t>(sent.size()));
  EXPECT_LT(zero, counter);
  EXPECT_LT(counter, period);
}

TEST_F(Commissioning, ThePdoMappingFromTheConfigIsWrittenAsGiven) {
  start(ScriptedDictionary::as_shipped(kNode));
  // Position and status in TPDO1, no velocity (the master estimates it), on its own COB-ID.
  PdoMapping m;
  m.rpdo_count = 1;
  m.rpdos[0] = default_rpdo1(kNode);
  m.tpdo_count = 1;
  m.tpdos[0].cob_id = 0x190;
  m.tpdos[0].add(pdo_object::kStatusword);
  m.tpdos[0].add(pdo_object::kPositionActual);
  drive_.mapping = m;
  commission();
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x1A00, 0})->raw(), 2u);
  EXPECT_EQ(scripted().get({0x1A00, 2})->raw(), 0x60640020u);
  EXPECT_EQ(scripted().get({0x1800, 1})->raw(), 0x190u);
  EXPECT_EQ(scripted().get({0x1801, 1})->raw(), 0x80000281u);  // TPDO2 not used: invalid
}

// --- read before write, optional objects -----------------------------------------------------

std::ptrdiff_t position_of(const std::vector<Frame>& sent, const Frame& f) {
  return std::find(sent.begin(), sent.end(), f) - sent.begin();
}

// CiA 301: the inhibit time may change only while the PDO is invalid; both timers go in the
// window between invalid and valid, for the event-driven PDOs only.
TEST_F(Commissioning, EventDrivenTpdosGetTheirTimersWhileThePdoIsInvalid) {
  start(ScriptedDictionary::as_shipped(kNode));
  drive_.mapping = compact_mapping(kNode);  // TPDO2: statusword, type 255; RPDO2: controlword, 255
  drive_.tpdo_event_timer_ms = 10;
  drive_.tpdo_inhibit_time_100us = 5;
  drive_.rpdo_deadline_ms = 20;
  commission();
  const auto lock = bus_->lock();
  const std::vector<Frame>& sent = scripted().sdo_requests;
  const auto at = [&](const Frame& f) { return position_of(sent, f); };
  const auto end = static_cast<std::ptrdiff_t>(sent.size());
  const auto invalid = at(w(0x1801, 1, u32(0x80000281))), inhibit = at(w(0x1801, 3, u16(5))),
             timer = at(w(0x1801, 5, u16(10))), valid = at(w(0x1801, 1, u32(0x281)));
  ASSERT_LT(valid, end);
  EXPECT_LT(invalid, inhibit);
  EXPECT_LT(inhibit, timer);
  EXPECT_LT(timer, valid);
  // The synchronous RPDO1 gets the deadline, inside its own window.
  const auto deadline = at(w(0x1400, 5, u16(20)));
  EXPECT_LT(at(w(0x1400, 1, u32(0x80000201))), deadline);
  EXPECT_LT(deadline, at(w(0x1400, 1, u32(0x201))));
  // The synchronous TPDO1 gets no timers; the event-driven RPDO2 no deadline (0, as it is).
  EXPECT_EQ(at(r(0x1800, 3)), end);
  EXPECT_EQ(at(r(0x1800, 5)), end);
  EXPECT_LT(at(r(0x1401, 5)), end);
  EXPECT_EQ(at(w(0x1401, 5, u16(0))), end);
  EXPECT_EQ(scripted().get({0x1801, 5})->raw(), 10u);
}

TEST_F(Commissioning, AValueTheDriveHasAlreadyIsNotWritten) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x6072, 0}, SdoData::of(std::uint16_t{5000}), false);  // read-only, and already right
  d.set({0x1015, 0}, SdoData::of(std::uint16_t{100}), false);
  start(d);
  const CommissionedDrive c = commission();
  const auto lock = bus_->lock();
  const std::vector<Frame>& sent = scripted().sdo_requests;
  EXPECT_EQ(position_of(sent, w(0x6072, 0, u16(5000))), static_cast<std::ptrdiff_t>(sent.size()));
  EXPECT_EQ(position_of(sent, w(0x1015, 0, u16(100))), static_cast<std::ptrdiff_t>(sent.size()));
  EXPECT_THAT(c.report, Not(HasSubstr("0x6072")));
}

TEST_F(Commissioning, MissingOrReadOnlyOptionalObjectsAreNotedAndStartUpGoesOn) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  for (const ObjectAddress a :
       {ObjectAddress{0x1015, 0}, ObjectAddress{0x1801, 5}, ObjectAddress{0x1801, 3}, ObjectAddress{0x1400, 5},
        ObjectAddress{0x6007, 0}, ObjectAddress{0x6502, 0}, ObjectAddress{0x1016, 1}})
    d.objects.erase(ScriptedDictionary::key(a));
  d.set({0x6072, 0}, SdoData::of(std::uint16_t{3000}), false);
  d.set({0x1017, 0}, SdoData::of(std::uint16_t{0}), false);
  d.set({0x605A, 0}, SdoData::of(std::int16_t{2}), false);
  d.set({0x1006, 0}, SdoData::of(std::uint32_t{0}), false);
  start(d);
  drive_.mapping = compact_mapping(kNode);
  drive_.quick_stop_option_code = 6;
  settings_.heartbeat_producer_ms = 10;
  const CommissionedDrive c = commission();
  EXPECT_THAT(c.report, HasSubstr(", no 0x1400:05, no 0x1801:03, no 0x1801:05, 0x1006 read-only (0, not 1000), "
                                  "no 0x6502, 0x6072 read-only (3000, not 5000), 0x605A read-only (2, not 6), "
                                  "no 0x1015, 0x1017 read-only (0, not 10), no 0x1016:01, no 0x6007"));
  EXPECT_EQ(c.heartbeat_producer_ms, 0);  // the drive sends none: nothing to watch
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x6060, 0})->raw(), 10u);  // commissioned all the same
}

TEST_F(Commissioning, TheHeartbeatTheDriveProducesIsReturned) {
  start(ScriptedDictionary::as_shipped(kNode));
  settings_.heartbeat_producer_ms = 10;
  EXPECT_EQ(commission().heartbeat_producer_ms, 10);
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x1017, 0})->raw(), 10u);
}

TEST_F(Commissioning, ARatedTorqueTheDriveComputesIsTakenFromIt) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x6076, 0}, SdoData::of(std::uint32_t{2500}), false);
  start(d);
  drive_.rated_torque_mnm = 2000;
  const CommissionedDrive c = commission();
  EXPECT_DOUBLE_EQ(c.units.rated_torque_nm, 2.5);
  EXPECT_THAT(c.report, HasSubstr("0x6076 read-only (2500, not 2000)"));
}

TEST_F(Commissioning, TheFirstStatuswordIsReadLastAndGivenToTheMaster) {
  start(ScriptedDictionary::as_shipped(kNode));
  EXPECT_EQ(commission().statusword, 0x0250);
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().sdo_requests.back(), r(0x6041, 0));
}

TEST_F(Commissioning, TheMasterKnowsTheStatuswordBeforeAnyTpdo) {
  start(ScriptedDictionary::as_shipped(kNode));
  Cia402Bus master = make_master();
  master.configure();
  EXPECT_EQ(master.status(0).statusword, 0x0250);
}

// --- 0x60C2 ----------------------------------------------------------------------------------

// A drive may take up the cycle only when it is written (jointd-simdrive as shipped sets bit 12
// only then): the timing goes out even when it is right already; its exponent only to change it.
TEST_F(Commissioning, TheTimingIsWrittenEvenWhenTheDriveHoldsItAlready) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x1006, 0}, SdoData::of(std::uint32_t{1000}));
  d.set({0x60C2, 1}, SdoData::of(std::uint8_t{1}));
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-3}));
  start(d);
  const CommissionedDrive c = commission();
  const auto lock = bus_->lock();
  const std::vector<Frame>& sent = scripted().sdo_requests;
  const auto end = static_cast<std::ptrdiff_t>(sent.size());
  EXPECT_LT(position_of(sent, w(0x1006, 0, u32(1000))), end);
  EXPECT_LT(position_of(sent, w(0x60C2, 1, u8(1))), end);
  EXPECT_EQ(position_of(sent, w(0x60C2, 2, std::int8_t{-3})), end);
  EXPECT_THAT(c.report, Not(HasSubstr("0x1006")));
}

TEST_F(Commissioning, ReadOnlyTimingThatHoldsThePeriodIsFine) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x1006, 0}, SdoData::of(std::uint32_t{1000}), false);
  d.set({0x60C2, 1}, SdoData::of(std::uint8_t{1}), false);
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-3}), false);
  start(d);
  const CommissionedDrive c = commission();
  EXPECT_THAT(c.report, Not(HasSubstr("0x1006")));
  EXPECT_THAT(c.report, Not(HasSubstr("0x60C2")));
}

TEST_F(Commissioning, AReadOnlyInterpolationValueAtAnotherPeriodIsRefused) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x60C2, 1}, SdoData::of(std::uint8_t{2}), false);
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-3}), false);
  start(d);
  EXPECT_THAT(refusal(), HasSubstr("node 1: 0x60C2:01 (interpolation time period value) is read-only and not 1 "
                                   "(1 × 10^-3 s, the control period of 1000 µs)"));
}

TEST_F(Commissioning, ADriveThatTakesOnlyExponentMinus3TakesAMillisecondPeriod) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.only_exponent = -3;
  start(d);
  settings_.period = 2ms;
  commission();
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x60C2, 1})->raw(), 2u);
  EXPECT_EQ(scripted().get({0x60C2, 2})->as<std::int8_t>(), -3);
}

TEST_F(Commissioning, APeriodTheDrivesOnlyExponentCannotExpressIsRefusedNamingIt) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.only_exponent = -3;
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-3}));
  start(d);
  settings_.period = 250us;
  EXPECT_THAT(
      refusal(),
      HasSubstr("node 1: 0x60C2 (interpolation time period) cannot hold the control period of 250 µs: the drive "
                "keeps exponent -3 (0x60C2:02) and refused 25 × 10^-5 (invalid value for parameter (download "
                "only), 0x06090030), 250 × 10^-6 (invalid value for parameter (download only), 0x06090030): "
                "choose a period its exponent expresses (a whole number × 10^-3 s, at most 255)"));
}

TEST_F(Commissioning, AReadOnlyExponentIsKeptWhereItExpressesThePeriod) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-4}), false);
  start(d);
  commission();  // 1 ms: −3 refused (read-only), then 10 × 10^-4
  const auto lock = bus_->lock();
  EXPECT_EQ(scripted().get({0x60C2, 1})->raw(), 10u);
  EXPECT_EQ(scripted().get({0x60C2, 2})->as<std::int8_t>(), -4);
}

TEST_F(Commissioning, AReadOnlyExponentThatCannotExpressThePeriodIsRefused) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.set({0x60C2, 2}, SdoData::of(std::int8_t{-3}), false);
  start(d);
  settings_.period = 500us;
  EXPECT_THAT(refusal(), HasSubstr("cannot hold the control period of 500 µs: the drive keeps exponent -3 (0x60C2:02) "
                                   "and refused 5 × 10^-4 (attempt to write a read only object, 0x06010002)"));
}

TEST_F(Commissioning, ADriveWithout60C2IsCommissionedAndNoted) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.objects.erase(ScriptedDictionary::key({0x60C2, 1}));
  d.objects.erase(ScriptedDictionary::key({0x60C2, 2}));
  start(d);
  EXPECT_THAT(commission().report, HasSubstr(", no 0x60C2"));
}

// --- what the SDO client tolerates, seen from the commissioning ------------------------------

TEST_F(Commissioning, AbortsThatDoNotEchoTheIndexAreStillAborts) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.aborts_without_index = true;
  d.objects.erase(ScriptedDictionary::key({0x60A9, 0}));  // missing: aborted naming 0x0000:00
  start(d);
  drive_.velocity_unit = kVelocityRpm;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(commission().report, HasSubstr(", no 0x60A9"));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 150ms);  // no SDO timeout (200 ms) on the way
}

TEST_F(Commissioning, AMappingAbortWithoutTheIndexStillNamesTheEntryAndTheCode) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.aborts_without_index = true;
  d.write_aborts[ScriptedDictionary::key({0x1A00, 3})] = SdoAbortCode::object_not_mappable;
  start(d);
  const std::string e = refusal();
  EXPECT_THAT(e, HasSubstr("node 1: object 0x1A00:03: SDO write of 1618411536 aborted by the drive"));
  EXPECT_THAT(e, HasSubstr("(0x06040041) (the abort names object 0x0000:00)"));
}

TEST_F(Commissioning, ADeviceNameLongerThan64BytesIsCutAndNoted) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.segmented_device_name = std::string(70, 'x') + "tail";
  start(d);
  const CommissionedDrive c = commission();
  EXPECT_EQ(c.device_name, std::string(64, 'x'));
  EXPECT_THAT(c.report, HasSubstr(", 0x1008 cut at 64 bytes"));
}

TEST_F(Commissioning, OptionalReadsThatTimeOutDoNotStopStartUp) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.silent_objects = {ScriptedDictionary::key({0x1008, 0}), ScriptedDictionary::key({0x60A9, 0})};
  start(d);
  drive_.velocity_unit = kVelocityRpm;
  const CommissionedDrive c = commission();
  EXPECT_THAT(c.report, HasSubstr(", 0x1008 not read (no valid answer)"));
  EXPECT_THAT(c.report, HasSubstr(", 0x60A9 not read (no valid answer)"));
  EXPECT_NEAR(c.units.velocity_rad_s(60), 2 * std::numbers::pi, 1e-12);  // the configured unit
}

TEST(InterpolationPeriod, ValueAndPowerOfTen) {
  EXPECT_EQ(interpolation_period(1ms), (InterpolationPeriod{1, -3}));
  EXPECT_EQ(interpolation_period(250us), (InterpolationPeriod{25, -5}));
  EXPECT_EQ(interpolation_period(100us), (InterpolationPeriod{1, -4}));
  EXPECT_EQ(interpolation_period(2500us), (InterpolationPeriod{25, -4}));
  EXPECT_EQ(interpolation_period(100ms), (InterpolationPeriod{100, -3}));  // −3 first
  EXPECT_EQ(interpolation_period(1s), (InterpolationPeriod{100, -2}));     // then coarser
  EXPECT_EQ(interpolation_period(1ms, -4), (InterpolationPeriod{10, -4}));
  EXPECT_FALSE(interpolation_period(250us, -3));
  EXPECT_FALSE(interpolation_period(std::chrono::nanoseconds(1'234'567)));
}

TEST(HeartbeatProducer, SendsOperationalAtItsPeriodOnItsOwnCobId) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0);
  CanSocket bus = CanSocket::adopt(fds[0], "bus");
  std::vector<std::chrono::steady_clock::time_point> at;
  {
    HeartbeatProducer producer(CanSocket::adopt(fds[1], "master"), *NodeId::from(100), 50ms);
    const auto end = CanSocket::Clock::now() + 520ms;
    while (CanSocket::Clock::now() < end) {
      const Received rx = bus.receive(end);
      if (rx.status != RxStatus::frame) continue;
      EXPECT_EQ(rx.frame, test::frame(0x700 + 100, {0x05}));
      at.push_back(std::chrono::steady_clock::now());
    }
    EXPECT_EQ(producer.failed(), 0u);
  }
  // At 0, 50, ..., 500 ms: 11, one either way for a loaded machine.
  EXPECT_GE(at.size(), 10u);
  EXPECT_LE(at.size(), 12u);
  for (std::size_t i = 1; i < at.size(); ++i) EXPECT_LT(at[i] - at[i - 1], 90ms);
  // Stopped with the producer: nothing more comes (its end of the pair is closed).
  EXPECT_NE(bus.receive(CanSocket::Clock::now() + 120ms).status, RxStatus::frame);
}

TEST_F(Commissioning, TheMasterProducesItsHeartbeatWhileItConfiguresAndAfter) {
  start(ScriptedDictionary::as_shipped(kNode));
  setup_.master_heartbeat = 20ms;
  Cia402Bus master = make_master();
  master.configure();
  std::this_thread::sleep_for(200ms);
  const auto lock = bus_->lock();
  EXPECT_GE(bus_->heartbeats().size(), 8u);
  EXPECT_GE(master.heartbeats_sent(), bus_->heartbeats().size());
  // The drive was told to watch it: 0x1016:01 = 127 << 16 | 300 ms.
  EXPECT_EQ(scripted().get({0x1016, 1})->raw(), 0x007F012Cu);
}

TEST_F(Commissioning, TheMastersSettingsReachTheDrive) {
  ScriptedDictionary d = ScriptedDictionary::as_shipped(kNode);
  d.mode_never_follows = true;
  start(d);
  setup_.mode_switch_timeout = 100ms;
  Cia402Bus master = make_master();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(master.configure(), CanError);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);  // not the default 5 s
}

TEST_F(Commissioning, WithoutAMasterHeartbeatNoDriveIsToldToWatchOne) {
  start(ScriptedDictionary::as_shipped(kNode));
  setup_.master_heartbeat = 0ms;
  Cia402Bus master = make_master();
  master.configure();
  EXPECT_EQ(master.heartbeats_sent(), 0u);
  const auto lock = bus_->lock();
  EXPECT_TRUE(bus_->heartbeats().empty());
  EXPECT_EQ(scripted().get({0x1016, 1})->raw(), 0u);  // as shipped
  EXPECT_EQ(scripted().get({0x6007, 0})->raw(), 1u);
}

}  // namespace
}  // namespace jointd::can
