#include "hal/can/cia402_master.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <thread>

#include "hal/can/bus_load.hpp"
#include "hal/can/can_error.hpp"
#include "hal/can/cia402_objects.hpp"
#include "hal/can/drive_commissioning.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/sdo_client.hpp"
#include "hal/can/sync.hpp"

namespace jointd::can {

namespace {

using cia402::PowerState;
namespace cw = cia402::controlword;

std::string hex(unsigned value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, value);
  return buf;
}

// Far more than the few frames per drive a late cycle leaves (TPDOs, EMCY, heartbeat, SDO) for
// the most drives; a few hundred microseconds of decoding at most.
constexpr std::size_t kMaxLateFrames = 16 * kMaxJoints;

// Error frames accumulate: what was ever reported stays visible.
ErrorFrame merge(ErrorFrame a, const ErrorFrame& b) {
  a.tx_timeout |= b.tx_timeout;
  a.controller |= b.controller;
  a.rx_overflow |= b.rx_overflow;
  a.tx_overflow |= b.tx_overflow;
  a.rx_warning |= b.rx_warning;
  a.tx_warning |= b.tx_warning;
  a.rx_passive |= b.rx_passive;
  a.tx_passive |= b.tx_passive;
  a.bus_off |= b.bus_off;
  a.restarted |= b.restarted;
  return a;
}

std::string seconds_text(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", std::chrono::duration<double>(d).count());
  return buf;
}

// The fault an error frame stands for, worst first; none for warnings and recoveries.
std::optional<FaultKind> bus_fault_of(const ErrorFrame& e) {
  if (e.bus_off) return FaultKind::bus_off;
  if (e.error_passive()) return FaultKind::bus_error_passive;
  if (e.rx_overflow || e.tx_overflow) return FaultKind::controller_overflow;
  if (e.tx_timeout) return FaultKind::tx_queue_full;
  return std::nullopt;
}

// FaultKind lists the bus faults worst first.
std::optional<FaultKind> worse(std::optional<FaultKind> a, std::optional<FaultKind> b) {
  if (!a) return b;
  if (!b) return a;
  return std::min(*a, *b);
}

std::string node_name(NodeId n) { return "node " + std::to_string(n.value()); }

// The controlword that moves a drive one step towards operation enabled.
std::uint16_t enable_step(PowerState s, bool fault_reset_edge) {
  switch (s) {
    case PowerState::switch_on_disabled: return cw::kShutdown;
    case PowerState::ready_to_switch_on: return cw::kSwitchOn;
    case PowerState::switched_on:
    case PowerState::operation_enabled: return cw::kEnableOperation;
    case PowerState::fault: return fault_reset_edge ? cw::kFaultReset : cw::kDisableVoltage;
    default: return cw::kDisableVoltage;  // quick stop active, not ready, unknown: towards switch on disabled
  }
}

}  // namespace

double cyclic_bus_load(std::size_t drives, double rate_hz, double bitrate_bit_s) noexcept {
  std::array<std::uint8_t, 1 + 3 * kMaxJoints> sizes{};
  std::size_t n = 0;
  sizes[n++] = 0;  // SYNC
  for (std::size_t i = 0; i < drives && n + 3 <= sizes.size(); ++i) {
    sizes[n++] = kRpdo1Dlc;
    sizes[n++] = kTpdo1Dlc;
    sizes[n++] = kTpdo2Dlc;
  }
  return bus_load_fraction(std::span(sizes.data(), n), rate_hz, bitrate_bit_s);
}

Cia402Bus::Cia402Bus(Cia402BusSetup setup) : setup_(std::move(setup)) {
  // Until the budget is derived from the mapping's bus time: half of a 1 ms period.
  if (!setup_.feedback_budget) setup_.feedback_budget = std::chrono::microseconds(500);
  for (const DriveSetup& d : setup_.drives) drives_.push_back({d, configured_units(d), {}, {}});
}

Cia402Bus::Cia402Bus(Cia402BusSetup setup, CanSocket socket) : Cia402Bus(std::move(setup)) {
  socket_.emplace(std::move(socket));
}

Cia402Bus::~Cia402Bus() { deactivate(); }

void Cia402Bus::open_socket() {
  std::vector<std::uint16_t> ids;
  for (const Drive& d : drives_)
    for (std::uint16_t id : {emcy_cob_id(d.setup.node), tpdo1_cob_id(d.setup.node), tpdo2_cob_id(d.setup.node),
                             sdo_response_cob_id(d.setup.node), heartbeat_cob_id(d.setup.node)})
      ids.push_back(id);
  socket_.emplace(CanSocket::open(setup_.interface, ids));
}

void Cia402Bus::dispatch(const Frame& f) noexcept {
  for (Drive& d : drives_) {
    const NodeId n = d.setup.node;
    if (f.cob_id == tpdo1_cob_id(n)) {
      if (const auto p = decode_tpdo1(n, f)) {
        // A drive sends one per SYNC ("fresh" since; before the first SYNC none). A second is a late
        // answer to an earlier SYNC or another sender: counted, and taken like the first, since
        // a late answer is the newer news.
        if (d.tpdo1_fresh) ++d.status.extra_tpdos;
        d.feedback.state.position_rad = d.units.position_rad(p->position_actual_inc);
        d.feedback.torque_nm = d.units.torque_nm(p->torque_actual_permille);
        d.status.statusword = p->statusword;
        d.status.power_state = cia402::decode_power_state(p->statusword);
        d.tpdo1_fresh = true;
        d.statusword_seen = true;
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == tpdo2_cob_id(n)) {
      if (const auto p = decode_tpdo2(n, f)) {
        if (d.tpdo2_fresh) ++d.status.extra_tpdos;
        d.feedback.state.velocity_rad_s = d.units.velocity_rad_s(p->velocity_actual_inc_s);
        d.tpdo2_fresh = true;
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == emcy_cob_id(n)) {
      if (const auto e = decode_emcy(n, f)) {
        d.status.last_emcy_code = e->error_code;
        if (!e->is_error_reset()) ++d.status.emcy_count;
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == heartbeat_cob_id(n)) {
      if (const auto h = decode_heartbeat(n, f)) {
        if (*h == NmtState::boot_up)
          d.booted = true;  // a boot-up is no heartbeat: the drive is not yet started
        else {
          d.status.heartbeat = *h;
          d.status.heartbeat_at = hal::Clock::now();
        }
      } else {
        ++d.status.malformed_frames;
      }
    } else if (f.cob_id == sdo_response_cob_id(n)) {
      // SdoClient takes the response it waits for: what comes here was not asked for.
      ++(decode_sdo_response(n, f) ? d.status.unexpected_frames : d.status.malformed_frames);
    } else {
      continue;
    }
    return;
  }
  ++foreign_frames_;
}

std::string Cia402Bus::bad_input_report() const {
  std::string report;
  for (const Drive& d : drives_)
    if (d.status.malformed_frames + d.status.unexpected_frames + d.status.extra_tpdos > 0)
      report += node_name(d.setup.node) + ": " + std::to_string(d.status.malformed_frames) + " malformed, " +
                std::to_string(d.status.unexpected_frames) + " unexpected frame(s), " +
                std::to_string(d.status.extra_tpdos) + " extra TPDO(s); ";
  if (foreign_frames_ > 0) report += std::to_string(foreign_frames_) + " frame(s) for no drive of ours; ";
  if (socket_ && socket_->stats().rx_ignored > 0)
    report += std::to_string(socket_->stats().rx_ignored) + " record(s) that are no classic CAN frame; ";
  return report.empty() ? report : "bad input ignored: " + report.substr(0, report.size() - 2);
}

void Cia402Bus::begin_cycle() noexcept {
  // SYNC carries no counter, so a TPDO cannot say which SYNC it answers. A drive that missed the
  // last cycle's deadline may still be answering that SYNC: wait (bounded) for that answer, so
  // that it cannot be taken for the answer to the SYNC about to be sent — once taken, the master
  // would stay one cycle behind the drive without noticing.
  collect(hal::Clock::now() + *setup_.feedback_budget);
  // Whatever else is queued arrived late too: take it in (it is the latest news of each drive),
  // but it does not answer the coming SYNC. Bounded, so that a flood cannot hold back the SYNC;
  // what is left is taken in by collect(), which keeps the tick's deadline.
  for (std::size_t late = 0; late < kMaxLateFrames; ++late) {
    const Received rx = socket_->receive(hal::Clock::time_point{});
    if (rx.status == RxStatus::frame) dispatch(rx.frame);
    else if (rx.status == RxStatus::error_frame) bus_errors_ = merge(bus_errors_, rx.error);
    else break;
  }
  for (Drive& d : drives_) d.tpdo1_fresh = d.tpdo2_fresh = false;
  cycle_bus_error_.reset();
  sync_status_ = socket_->send(encode_sync());
}

bool Cia402Bus::all_answered() const noexcept {
  return std::all_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.tpdo1_fresh && d.tpdo2_fresh; });
}

bool Cia402Bus::collect(hal::Clock::time_point deadline) noexcept {
  while (true) {
    if (all_answered()) return true;
    const Received rx = socket_->receive(deadline);
    switch (rx.status) {
      case RxStatus::frame:
        dispatch(rx.frame);
        // receive() hands out what is queued whatever the time: a flood would keep it going.
        if (hal::Clock::now() >= deadline) return all_answered();
        break;
      case RxStatus::error_frame:
        bus_errors_ = merge(bus_errors_, rx.error);
        cycle_bus_error_ = worse(cycle_bus_error_, bus_fault_of(rx.error));
        break;
      case RxStatus::timeout: return false;
      case RxStatus::failed: cycle_bus_error_ = worse(cycle_bus_error_, FaultKind::controller_overflow); return false;
    }
  }
}

hal::IoStatus Cia402Bus::send_rpdo1(const JointArray<std::uint16_t>& controlwords,
                                    const JointArray<double>* torque_nm) noexcept {
  hal::IoStatus worst = hal::IoStatus::ok;
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const Drive& d = drives_[j];
    const std::int16_t t = torque_nm ? d.units.torque_permille((*torque_nm)[j], d.setup.torque_limit_nm) : 0;
    if (socket_->send(encode_rpdo1(d.setup.node, {controlwords[j], t})) != TxStatus::sent)
      worst = hal::IoStatus::send_failed;
  }
  return worst;
}

hal::IoStatus Cia402Bus::read(hal::Clock::time_point deadline, JointArray<hal::JointFeedback>& feedback) noexcept {
  begin_cycle();
  collect(deadline);
  const hal::Clock::time_point now = hal::Clock::now();
  const auto heartbeat_timeout = 2 * std::chrono::milliseconds(setup_.heartbeat_producer_ms);
  hal::IoStatus worst = hal::IoStatus::ok;
  auto note = [&](hal::IoStatus s, FaultKind kind, std::size_t joint) {
    if (s <= worst) return;
    worst = s;
    io_fault_ = {kind, static_cast<std::uint32_t>(joint)};
  };
  if (sync_status_ != TxStatus::sent) note(hal::IoStatus::send_failed, FaultKind::tx_queue_full, 0);
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    Drive& d = drives_[j];
    d.feedback.fresh = d.tpdo1_fresh && d.tpdo2_fresh;
    feedback[j] = d.feedback;
    if (!d.feedback.fresh) {
      ++d.status.feedback_late;
      note(hal::IoStatus::feedback_late, FaultKind::feedback_lost, j);
    }
    const PowerState s = d.status.power_state;
    if (s == PowerState::fault || s == PowerState::fault_reaction_active || d.status.last_emcy_code != 0)
      note(hal::IoStatus::drive_fault, FaultKind::drive_fault, j);
    else if (s != PowerState::operation_enabled)
      note(hal::IoStatus::drive_fault, FaultKind::drive_left_operation, j);
    else if (d.status.heartbeat && *d.status.heartbeat != NmtState::operational)
      note(hal::IoStatus::drive_fault, FaultKind::heartbeat_lost, j);
    else if (setup_.heartbeat_producer_ms > 0 && now - d.status.heartbeat_at > heartbeat_timeout)
      note(hal::IoStatus::drive_fault, FaultKind::heartbeat_lost, j);
  }
  if (cycle_bus_error_) note(hal::IoStatus::bus_error, *cycle_bus_error_, 0);
  return worst;
}

hal::IoStatus Cia402Bus::write(const JointArray<double>& torque_nm) noexcept {
  JointArray<std::uint16_t> controlwords(drives_.size());
  const std::uint16_t word = !halt_                             ? cw::kEnableOperation
                             : *halt_ == hal::DriveStop::quick_stop ? cw::kQuickStop
                                                                    : cw::kDisableVoltage;
  for (std::uint16_t& c : controlwords) c = word;
  const hal::IoStatus s = send_rpdo1(controlwords, halt_ ? nullptr : &torque_nm);
  if (s != hal::IoStatus::ok) io_fault_ = {FaultKind::tx_queue_full, 0};
  return s;
}

void Cia402Bus::halt(hal::DriveStop stop) noexcept {
  halt_ = stop;
  write(JointArray<double>(drives_.size()));
}

void Cia402Bus::send_nmt(NmtCommand command, NodeId node) {
  if (socket_->send(encode_nmt(command, node)) != TxStatus::sent)
    throw CanError("cannot send NMT to " + node_name(node) + " on " + socket_->name() +
                   ": transmit queue full (is the bus connected and terminated?)");
}

void Cia402Bus::send_nmt(NmtCommand command) {
  for (const Drive& d : drives_) send_nmt(command, d.setup.node);
}

std::string Cia402Bus::missing_boot_ups() const {
  std::string missing;
  for (const Drive& d : drives_)
    if (!d.booted) missing += (missing.empty() ? "" : ", ") + std::to_string(d.setup.node.value());
  return missing;
}

bool Cia402Bus::await_boot_up() {
  const auto deadline = hal::Clock::now() + setup_.boot_timeout;
  while (!missing_boot_ups().empty()) {
    const Received rx = socket_->receive(deadline);
    if (rx.status == RxStatus::frame) dispatch(rx.frame);
    if (rx.status == RxStatus::timeout || rx.status == RxStatus::failed) return false;
  }
  return true;
}

void Cia402Bus::set_up_drive(Drive& d) {
  SdoClient sdo(*socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch(f); }, setup_.sdo_retries);
  CommissioningSettings settings;
  settings.period = setup_.period;
  settings.mode_switch_timeout = setup_.mode_switch_timeout;
  settings.master_node = setup_.master_node;
  settings.consumer_time_ms = setup_.master_heartbeat.count() > 0 ? setup_.drive_consumer_time_ms : std::uint16_t{0};
  settings.heartbeat_producer_ms = setup_.heartbeat_producer_ms;
  settings.sync_counter_overflow = setup_.sync_counter_overflow;
  const CommissionedDrive c = commission_drive(sdo, d.setup, settings);
  d.units = c.units;
  setup_report_ += (setup_report_.empty() ? "" : "; ") + c.report;
}

void Cia402Bus::configure() {
  const bool adopted = socket_.has_value();
  if (!adopted) open_socket();
  // jointd's heartbeat runs before any drive is told to watch it (0x1016), and as long as the bus.
  if (setup_.master_heartbeat.count() > 0 && !heartbeat_) {
    CanSocket hb = adopted ? socket_->duplicate(socket_->name() + " (heartbeat)")
                           : CanSocket::open(setup_.interface, std::span<const std::uint16_t>{});
    heartbeat_.emplace(std::move(hb), setup_.master_node, setup_.master_heartbeat);
  }
  // A drive still enabled by a crashed run must not keep its torque: disable it before anything
  // else. One that refuses may hold its power state over a reset communication: reset the node.
  bool reset_node = false;
  {
    // No retries: a drive that does not answer here is expected (not booted, NMT stopped).
    SdoClient sdo(*socket_, setup_.sdo_timeout, [this](const Frame& f) { dispatch(f); });
    for (const Drive& d : drives_) reset_node |= safe_start(sdo, d.setup.node) == SafeStart::refused;
  }
  for (Drive& d : drives_) d.booted = false;
  send_nmt(reset_node ? NmtCommand::reset_node : NmtCommand::reset_communication);
  if (!await_boot_up()) {
    // A drive in a state that ignores reset communication: reset the node, once.
    for (const Drive& d : drives_)
      if (!d.booted) send_nmt(NmtCommand::reset_node, d.setup.node);
    if (!await_boot_up())
      throw CanError("no boot-up from node(s) " + missing_boot_ups() + " on " + socket_->name() + " within " +
                     seconds_text(setup_.boot_timeout) +
                     " after NMT reset communication and reset node: is the drive powered, on this bus, at that "
                     "node-ID, and at the same bitrate?");
  }
  setup_report_.clear();
  for (Drive& d : drives_) set_up_drive(d);
}

template <typename Step, typename Done>
void Cia402Bus::cycle_until(Step step, Done done, const std::string& goal) {
  std::vector<PowerState> last(drives_.size(), PowerState::unknown);
  std::vector<hal::Clock::time_point> since(drives_.size(), hal::Clock::now());
  JointArray<std::uint16_t> controlwords(drives_.size());
  auto next = hal::Clock::now();
  while (true) {
    begin_cycle();
    collect(std::max(next + setup_.period, hal::Clock::now() + *setup_.feedback_budget));
    const auto now = hal::Clock::now();
    bool all_done = true;
    for (std::size_t j = 0; j < drives_.size(); ++j) {
      Drive& d = drives_[j];
      if (d.status.power_state != last[j]) {
        last[j] = d.status.power_state;
        since[j] = now;
      }
      controlwords[j] = step(d, now - since[j]);
      if (done(d)) continue;
      all_done = false;
      if (now - since[j] > setup_.state_timeout) {
        const bool silent = !d.statusword_seen;
        throw CanError(node_name(d.setup.node) + " did not reach " + goal + ": " +
                       (silent ? std::string("it sends no TPDO1 (statusword) in answer to SYNC")
                               : "stuck in '" + std::string(cia402::to_string(d.status.power_state)) +
                                     "' (statusword " + hex(d.status.statusword, 4) + ") for " +
                                     seconds_text(setup_.state_timeout) + ", sending controlword " +
                                     hex(controlwords[j], 2)) +
                       (d.status.last_emcy_code ? "; last EMCY " + hex(d.status.last_emcy_code, 4) : ""));
      }
    }
    if (all_done) return;
    send_rpdo1(controlwords, nullptr);
    next += setup_.period;
    std::this_thread::sleep_until(std::chrono::steady_clock::now() + (next - hal::Clock::now()));
  }
}

void Cia402Bus::activate() {
  send_nmt(NmtCommand::start);
  started_ = true;
  halt_.reset();
  // A heartbeat from before the start says pre-operational; only one sent after it may count
  // (CiA 301 does not make a drive send one at once on the change). The consumer time runs from
  // the start.
  for (Drive& d : drives_) {
    d.status.heartbeat.reset();
    d.status.heartbeat_at = hal::Clock::now();
  }
  cycle_until(
      [this](const Drive& d, std::chrono::nanoseconds in_state) {
        // Fault reset acts on a rising edge of bit 7: 0x00 first, then 0x80, once per timeout.
        return enable_step(d.status.power_state, in_state > setup_.period * 2);
      },
      [](const Drive& d) { return d.tpdo1_fresh && d.status.power_state == PowerState::operation_enabled; },
      "'operation enabled'");
}

void Cia402Bus::deactivate() noexcept {
  if (!socket_ || !started_) return;
  started_ = false;
  const bool quick = halt_ == hal::DriveStop::quick_stop;
  std::string report;
  try {
    cycle_until([quick](const Drive&, std::chrono::nanoseconds) { return quick ? cw::kQuickStop : cw::kDisableVoltage; },
                [quick](const Drive& d) {
                  const PowerState s = d.status.power_state;
                  return s == PowerState::switch_on_disabled || s == PowerState::fault ||
                         (quick && s == PowerState::quick_stop_active);
                },
                quick ? "'quick stop active'" : "'switch on disabled'");
    for (const Drive& d : drives_)
      report += node_name(d.setup.node) + ": " + std::string(cia402::to_string(d.status.power_state)) + "; ";
    if (setup_.nmt_on_stop == NmtOnStop::pre_operational) send_nmt(NmtCommand::enter_pre_operational);
    if (setup_.nmt_on_stop == NmtOnStop::stop) send_nmt(NmtCommand::stop);
    report += "zero torque, " + std::string(quick ? "quick stop" : "disable voltage") + " confirmed";
  } catch (const std::exception& e) {
    report += std::string("stopping not confirmed: ") + e.what();
  }
  if (const std::string bad = bad_input_report(); !bad.empty()) report += "; " + bad;
  stop_report_ = report;
}

}  // namespace jointd::can
