#pragma once
// A scripted CiA 402 drive for the master's tests (and bench/sync_jitter.cpp): a thread on the
// drive end of a socketpair that answers SYNC with the TPDOs of any mapping (pdo_map.hpp), takes
// the RPDOs of any mapping, runs the power state machine on the controlword at once, and can be
// told to answer late, set or clear statusword bits 7 (warning) and 12 (follows the command),
// fall into fault, send EMCYs, and answer SDO reads of 0x1001 / 0x1003. It records when each
// SYNC came and each answer went, in its own order. Not real-time; test code.
//
// Samples: the position answered for the drive's n-th SYNC since NMT start is set_position_of's f(n), so a
// test can tell from the feedback which SYNC an answer was for.

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "hal/can/can_error.hpp"
#include "hal/can/can_socket.hpp"
#include "hal/can/cia402_state.hpp"
#include "hal/can/emcy.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/pdo_map.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sync.hpp"
#include "hal/joint_bus.hpp"

namespace jointd::can::test {

class ScriptedDrive {
 public:
  using Clock = std::chrono::steady_clock;
  struct Event {
    enum Kind : std::uint8_t { sync_received, answer_sent } kind;
    std::uint64_t sync = 0;  ///< the SYNC (count since NMT start) received, or answered
    Clock::time_point at;
    std::uint8_t sync_data_bytes = 0;  ///< SYNC only: its DLC
    std::uint8_t sync_counter = 0;     ///< SYNC only: the counter byte, if any
  };

  ScriptedDrive(NodeId node, PdoMapping mapping) : node_(node), mapping_(mapping) {}
  ~ScriptedDrive() { stop(); }

  /// Runs the drive on `fd` (the drive end of an AF_UNIX SOCK_SEQPACKET pair).
  void start(int fd) {
    socket_.emplace(CanSocket::adopt(fd, "scripted-drive"));
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  // --- script (any thread) -------------------------------------------------------------------
  /// The position sampled at the n-th SYNC (default 1000 n increments).
  void set_position_of(std::function<std::int32_t(std::uint64_t)> f) {
    std::lock_guard lock(mutex_);
    position_of_ = std::move(f);
  }
  /// The next `count` SYNCs' answers each go out once `syncs` more SYNCs have come (then before
  /// that SYNC's own answer: a drive answers in order).
  void hold_answers(int count, int syncs) {
    std::lock_guard lock(mutex_);
    for (int i = 0; i < count; ++i) script_.push_back({syncs, {}});
  }
  /// The next SYNC's answer goes out this long after it came (later ones queue behind it).
  void delay_next_answer(std::chrono::nanoseconds delay) {
    std::lock_guard lock(mutex_);
    script_.push_back({0, delay});
  }
  /// The next `count` SYNCs get no answer at all (busy firmware, a frame lost on the way).
  void skip_answers(int count) { skip_ += count; }
  /// The next `count` SYNCs' answers each go out twice (a frame that reaches the master twice).
  void duplicate_answers(int count) { duplicate_ += count; }
  /// Every synchronous TPDO goes out with this DLC (padded with zeros, or cut); 0: as mapped.
  void set_tpdo_dlc(std::uint8_t dlc) { tpdo_dlc_ = dlc; }
  /// While paused the drive reads nothing: its receive queue, the master's transmit side, fills.
  void pause(bool on) { paused_ = on; }
  /// Event-driven TPDOs go out with a SYNC's answer when what they carry changed, or when their
  /// event timer (default 10 ms, jointd's default 0x18xx:05) ran out since they last went; 0:
  /// only on a change.
  void set_event_timer(std::chrono::milliseconds timer) { event_timer_ms_ = timer.count(); }
  /// Event-driven TPDOs are not sent at all (an event TPDO that stopped coming).
  void silence_event_tpdos(bool on) { events_silent_ = on; }
  void set_follows(bool on) { follows_ = on; }
  /// Enable operation (0x0F) in switched on falls back to ready to switch on (an enable input
  /// that bounces): the power state keeps changing and never reaches operation enabled.
  void set_flapping(bool on) { flapping_ = on; }
  void set_warning(bool on) { warning_ = on; }
  /// Without 0x1003 (it is optional in CiA 301): reading the error history is aborted.
  void set_error_history(bool present) { has_error_history_ = present; }
  void send_emcy(std::uint16_t code, std::uint8_t error_register) {
    std::lock_guard lock(mutex_);
    emcys_.push_back({.error_code = code, .error_register = error_register});
  }
  /// Enters fault (from the next SYNC's sample on) with an EMCY and these 0x1001 / 0x1003.
  void fault(std::uint16_t code, std::uint8_t error_register, std::vector<std::uint32_t> history) {
    std::lock_guard lock(mutex_);
    error_register_ = error_register;
    history_ = std::move(history);
    emcys_.push_back({.error_code = code, .error_register = error_register});
    state_ = cia402::PowerState::fault;
  }

  // --- observations --------------------------------------------------------------------------
  std::uint64_t syncs() const { return syncs_; }
  std::vector<Event> events() const {
    std::lock_guard lock(mutex_);
    return events_;
  }
  std::int16_t target_torque_permille() const { return torque_; }
  std::uint16_t controlword() const { return controlword_; }
  std::uint64_t rpdos_received() const { return rpdos_; }
  /// Frames of RPDO k+1 (mapping.rpdos[k]) received.
  std::uint64_t rpdos_received(std::size_t k) const { return rpdo_frames_[k]; }
  /// The NMT commands and SDO requests for this node, in the order they came.
  std::vector<Frame> lifecycle_frames() const {
    std::lock_guard lock(mutex_);
    return lifecycle_frames_;
  }

 private:
  struct Scripted {
    int after_syncs = 0;
    std::chrono::nanoseconds delay{0};
  };
  struct Pending {
    std::uint64_t sync = 0;
    std::vector<Frame> frames;
    std::uint64_t after_sync = 0;  ///< send once this SYNC came (0: no condition)
    Clock::time_point at{};        ///< and not before this
  };

  std::uint16_t statusword() const {
    std::uint16_t sw = 0;
    switch (state_) {
      case cia402::PowerState::switch_on_disabled: sw = 0x0060; break;
      case cia402::PowerState::ready_to_switch_on: sw = 0x0021; break;
      case cia402::PowerState::switched_on: sw = 0x0023; break;
      case cia402::PowerState::operation_enabled: sw = follows_ ? 0x1027 : 0x0027; break;
      case cia402::PowerState::quick_stop_active: sw = 0x0007; break;
      case cia402::PowerState::fault: sw = 0x0008; break;
      default: sw = 0; break;
    }
    return warning_ ? static_cast<std::uint16_t>(sw | 0x0080) : sw;
  }

  void on_controlword(std::uint16_t cw) {
    using cia402::PowerState;
    const bool reset_edge = (cw & 0x80) && !(controlword_ & 0x80);
    controlword_ = cw;
    if (state_ == PowerState::fault) {
      if (reset_edge) state_ = PowerState::switch_on_disabled;
      return;
    }
    if ((cw & 0x02) == 0)
      state_ = PowerState::switch_on_disabled;  // disable voltage
    else if ((cw & 0x04) == 0)
      state_ = state_ == PowerState::operation_enabled ? PowerState::quick_stop_active : PowerState::switch_on_disabled;
    else if (cw == 0x06 && state_ != PowerState::quick_stop_active)
      state_ = PowerState::ready_to_switch_on;
    else if (cw == 0x07 && (state_ == PowerState::ready_to_switch_on || state_ == PowerState::operation_enabled))
      state_ = PowerState::switched_on;
    else if (cw == 0x0F && state_ == PowerState::switched_on)
      state_ = flapping_ ? PowerState::ready_to_switch_on : PowerState::operation_enabled;
  }

  void on_sync(const Frame& f) {
    const std::uint64_t n = ++syncs_;
    events_.push_back({Event::sync_received, n, Clock::now(), f.dlc, f.dlc ? f.data[0] : std::uint8_t{0}});
    if (!operational_) return;
    ProcessData data;
    data.statusword = statusword();
    data.position_actual_inc = position_of_(n);
    data.velocity_actual = 1000;
    data.torque_actual_permille = torque_;
    data.modes_of_operation_display = 10;
    Pending p;
    p.sync = n;
    if (skip_ > 0) {
      --skip_;
      return;
    }
    const int copies = duplicate_ > 0 ? (--duplicate_, 2) : 1;
    for (const PdoLayout& t : mapping_.tx()) {
      const bool sync = t.transmission_type >= 1 && t.transmission_type <= 240;
      if (sync && n % t.transmission_type == 0) {
        Frame tpdo = pack_pdo(t, data);
        if (const std::uint8_t dlc = tpdo_dlc_; dlc > 0) tpdo.dlc = dlc;  // the bytes beyond are zero
        for (int c = 0; c < copies; ++c) p.frames.push_back(tpdo);
      }
      if (!sync && !events_silent_) {  // event-driven: when what it carries changed, or its timer is due
        const Frame ev = pack_pdo(t, data);
        const auto last =
            std::find_if(last_event_.begin(), last_event_.end(), [&](const auto& e) { return e.cob_id == t.cob_id; });
        const std::chrono::milliseconds timer{event_timer_ms_.load()};
        const Clock::time_point now = Clock::now();
        if (last == last_event_.end())
          last_event_.push_back({t.cob_id, ev, now});
        else if (last->frame == ev && (timer.count() == 0 || now - last->at < timer))
          continue;
        else
          *last = {t.cob_id, ev, now};
        p.frames.push_back(ev);
      }
    }
    if (!script_.empty()) {
      const Scripted s = script_.front();
      script_.pop_front();
      p.after_sync = s.after_syncs > 0 ? n + static_cast<std::uint64_t>(s.after_syncs) : 0;
      p.at = Clock::now() + s.delay;
    }
    pending_.push_back(std::move(p));
  }

  void on_frame(const Frame& f) {
    if (f.cob_id == kSyncCobId) return on_sync(f);
    if (const auto nmt = decode_nmt(f); nmt && nmt->addresses(node_)) {
      lifecycle_frames_.push_back(f);
      if (nmt->command == NmtCommand::start) {
        operational_ = true;
        syncs_ = 0;
      } else if (nmt->command == NmtCommand::reset_communication) {
        operational_ = false;
        socket_->send(encode_heartbeat(node_, NmtState::boot_up));
      } else {
        operational_ = false;
      }
      return;
    }
    for (std::size_t k = 0; k < mapping_.rx().size(); ++k) {
      ProcessData cmd;
      if (const auto got = unpack_pdo(mapping_.rpdos[k], f, cmd)) {
        ++rpdos_;
        ++rpdo_frames_[k];
        if (has(*got, ProcessField::controlword)) on_controlword(cmd.controlword);
        if (has(*got, ProcessField::target_torque))
          torque_ = state_ == cia402::PowerState::operation_enabled ? cmd.target_torque_permille : std::int16_t{0};
        return;
      }
    }
    if (const auto req = decode_sdo_request(node_, f)) {
      lifecycle_frames_.push_back(f);
      const ObjectAddress o = req->object;
      if (req->kind == SdoRequestKind::write)
        socket_->send(encode_sdo_write_response(node_, o));
      else if (o.index == 0x1001 && o.sub_index == 0)
        socket_->send(encode_sdo_read_response(node_, o, SdoData::of<std::uint8_t>(error_register_)));
      else if (o.index == 0x1003 && !has_error_history_)
        socket_->send(encode_sdo_abort(node_, o, SdoAbortCode::object_does_not_exist));
      else if (o.index == 0x1003 && o.sub_index == 0)
        socket_->send(encode_sdo_read_response(node_, o, SdoData::of(static_cast<std::uint8_t>(history_.size()))));
      else if (o.index == 0x1003 && o.sub_index <= history_.size())
        socket_->send(encode_sdo_read_response(node_, o, SdoData::of(history_[o.sub_index - 1u])));
      else
        socket_->send(encode_sdo_abort(node_, o, SdoAbortCode::object_does_not_exist));
    }
  }

  void send_due() {
    for (const Emcy& e : emcys_) socket_->send(encode_emcy(node_, e));
    emcys_.clear();
    while (!pending_.empty()) {
      const Pending& p = pending_.front();
      if (p.after_sync > syncs_ || Clock::now() < p.at) return;  // in order: later ones wait
      for (const Frame& f : p.frames) socket_->send(f);
      events_.push_back({Event::answer_sent, p.sync, Clock::now()});
      pending_.pop_front();
    }
  }

  void run() {
    while (!stop_) {
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      const Received rx = socket_->receive(hal::Clock::now() + std::chrono::microseconds(200));
      if (rx.status == RxStatus::failed) return;
      std::lock_guard lock(mutex_);
      if (rx.status == RxStatus::frame) on_frame(rx.frame);
      send_due();
    }
  }

  const NodeId node_;
  const PdoMapping mapping_;
  std::optional<CanSocket> socket_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::deque<Scripted> script_;
  std::deque<Pending> pending_;
  std::vector<Event> events_;
  std::vector<Frame> lifecycle_frames_;
  std::vector<Emcy> emcys_;
  struct EventSent {
    std::uint16_t cob_id;
    Frame frame;
    Clock::time_point at;  ///< when it went out
  };
  std::vector<EventSent> last_event_;
  std::vector<std::uint32_t> history_;
  bool has_error_history_ = true;
  std::function<std::int32_t(std::uint64_t)> position_of_ = [](std::uint64_t n) {
    return static_cast<std::int32_t>(1000 * n);
  };
  std::uint8_t error_register_ = 0;
  cia402::PowerState state_ = cia402::PowerState::switch_on_disabled;
  bool operational_ = false;
  std::atomic<bool> follows_{true};
  std::atomic<bool> flapping_{false};
  std::atomic<bool> warning_{false};
  std::atomic<bool> paused_{false};
  std::atomic<std::chrono::milliseconds::rep> event_timer_ms_{10};
  std::atomic<bool> events_silent_{false};
  std::atomic<int> skip_{0};
  std::atomic<int> duplicate_{0};
  std::atomic<std::uint8_t> tpdo_dlc_{0};
  std::atomic<std::uint64_t> syncs_{0};
  std::atomic<std::int16_t> torque_{0};
  std::atomic<std::uint16_t> controlword_{0};
  std::atomic<std::uint64_t> rpdos_{0};
  std::array<std::atomic<std::uint64_t>, kMaxPdos> rpdo_frames_{};
};

}  // namespace jointd::can::test
