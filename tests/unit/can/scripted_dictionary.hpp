#pragma once
// Test helper: a drive made of an object dictionary and a few scripted behaviours (for the
// commissioning; the cyclic path's scripted drive is scripted_drive.hpp), answering
// expedited SDO and NMT like a drive as it ships, over a socketpair-adopted CanSocket. It logs
// every SDO request (the golden frames of a commissioning) and every heartbeat of the master.
//
// ScriptedDictionary is the dictionary and its rules (no I/O, no thread); DictionaryBus runs drives on
// the drive end of a socketpair in a thread, forwarding what no drive takes to an optional
// `pass_on` (the master test's simulated drive behind it).

#include <sys/socket.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "hal/can/can_socket.hpp"
#include "hal/can/nmt.hpp"
#include "hal/can/sdo.hpp"
#include "hal/can/sdo_client.hpp"

namespace jointd::can::test {

struct ScriptedDictionary {
  struct Object {
    SdoData value;
    bool writable = true;
  };
  static constexpr std::uint32_t key(ObjectAddress a) { return std::uint32_t{a.index} << 8 | a.sub_index; }

  NodeId node = *NodeId::from(1);
  std::map<std::uint32_t, Object> objects;
  std::map<std::uint32_t, SdoAbortCode> write_aborts;  ///< objects whose writes the drive aborts
  int reset_communications_ignored = 0;                ///< this many NMT reset communication get no boot-up
  int mode_lag_reads = 0;                              ///< reads of 0x6061 that show −1 after 0x6060 is written
  bool mode_never_follows = false;                     ///< 0x6061 shows −1 forever
  bool answers_sdo = true;                             ///< false: a node in NMT stopped, or not there
  /// Writes of 0x60C2:02 other than this are aborted with 0x06090030 (a drive that takes only −3).
  std::optional<std::int8_t> only_exponent;
  bool aborts_without_index = false;       ///< every abort names object 0x0000:00
  std::set<std::uint32_t> silent_objects;  ///< requests for these get no answer (a slow drive)
  /// Given: reads of 0x1008 are this string by segmented upload (a long device name).
  std::string segmented_device_name;
  /// Reads of these objects answer this value, whatever was written (a drive that acknowledges a
  /// write and keeps its own value).
  std::map<std::uint32_t, SdoData> read_overrides;

  // What happened (read under DictionaryBus::lock()).
  std::vector<Frame> sdo_requests;
  std::vector<NmtCommand> nmt_commands;

  void set(ObjectAddress a, SdoData v, bool writable = true) { objects[key(a)] = {v, writable}; }
  std::optional<SdoData> get(ObjectAddress a) const {
    const auto it = objects.find(key(a));
    return it == objects.end() ? std::nullopt : std::optional(it->second.value);
  }

  /// A drive as it ships: profile 402, CST supported, 1 rpm velocity unit, rated torque 2 N·m,
  /// four RPDOs and three TPDOs of its own mapping (event-driven, 255, timers 0), TPDO3 with
  /// "no RTR", EMCY inhibit 0, heartbeat off, in switch on disabled.
  static ScriptedDictionary as_shipped(NodeId n) {
    ScriptedDictionary d;
    d.node = n;
    const std::uint32_t id = n.value();
    d.set({0x1000, 0}, SdoData::of(std::uint32_t{0x00020192}), false);
    d.set({0x1008, 0}, SdoData::of_raw(0x32314241u, 4), false);  // "AB12"
    d.set({0x1018, 1}, SdoData::of(std::uint32_t{0x0000029C}), false);
    d.set({0x1018, 2}, SdoData::of(std::uint32_t{0x00001234}), false);
    d.set({0x1006, 0}, SdoData::of(std::uint32_t{0}));
    d.set({0x1016, 1}, SdoData::of(std::uint32_t{0}));
    d.set({0x1017, 0}, SdoData::of(std::uint16_t{0}));
    for (std::uint16_t k = 0; k < 4; ++k) {
      d.set({static_cast<std::uint16_t>(0x1400 + k), 1}, SdoData::of(std::uint32_t{0x200u + 0x100u * k + id}));
      d.set({static_cast<std::uint16_t>(0x1400 + k), 2}, SdoData::of(std::uint8_t{255}));
      d.set({static_cast<std::uint16_t>(0x1400 + k), 5}, SdoData::of(std::uint16_t{0}));
      d.set({static_cast<std::uint16_t>(0x1600 + k), 0}, SdoData::of(std::uint8_t{1}));
      for (std::uint8_t s = 1; s <= 8; ++s)
        d.set({static_cast<std::uint16_t>(0x1600 + k), s}, SdoData::of(std::uint32_t{0}));
    }
    for (std::uint16_t k = 0; k < 3; ++k) {
      const std::uint32_t no_rtr = k == 2 ? 1u << 30 : 0;
      d.set({static_cast<std::uint16_t>(0x1800 + k), 1},
            SdoData::of(std::uint32_t{(0x180u + 0x100u * k + id) | no_rtr}));
      d.set({static_cast<std::uint16_t>(0x1800 + k), 2}, SdoData::of(std::uint8_t{255}));
      d.set({static_cast<std::uint16_t>(0x1800 + k), 3}, SdoData::of(std::uint16_t{0}));
      d.set({static_cast<std::uint16_t>(0x1800 + k), 5}, SdoData::of(std::uint16_t{0}));
      d.set({static_cast<std::uint16_t>(0x1A00 + k), 0}, SdoData::of(std::uint8_t{1}));
      for (std::uint8_t s = 1; s <= 8; ++s)
        d.set({static_cast<std::uint16_t>(0x1A00 + k), s}, SdoData::of(std::uint32_t{0}));
    }
    d.set({0x1015, 0}, SdoData::of(std::uint16_t{0}));
    d.set({0x6007, 0}, SdoData::of(std::int16_t{1}));
    d.set({0x6041, 0}, SdoData::of(std::uint16_t{0x0250}), false);  // switch on disabled, remote
    d.set({0x6040, 0}, SdoData::of(std::uint16_t{0x0F}));           // still enabled by a crashed run
    d.set({0x605A, 0}, SdoData::of(std::int16_t{2}));
    d.set({0x6060, 0}, SdoData::of(std::int8_t{0}));
    d.set({0x6061, 0}, SdoData::of(std::int8_t{0}), false);
    d.set({0x6064, 0}, SdoData::of(std::int32_t{123456}), false);
    d.set({0x6071, 0}, SdoData::of(std::int16_t{300}));
    d.set({0x6072, 0}, SdoData::of(std::uint16_t{3000}));
    d.set({0x6076, 0}, SdoData::of(std::uint32_t{2000}));
    d.set({0x60A9, 0}, SdoData::of(std::uint32_t{0x00B44700}));
    d.set({0x60C2, 1}, SdoData::of(std::uint8_t{0}));
    d.set({0x60C2, 2}, SdoData::of(std::int8_t{0}));
    d.set({0x6502, 0}, SdoData::of(std::uint32_t{0x000003FF}));
    return d;
  }

  /// The answer to an SDO request (none when silent), following the rules above.
  std::optional<Frame> answer_sdo(const Frame& f) {
    sdo_requests.push_back(f);
    if (!answers_sdo || f.data[0] == 0x80) return std::nullopt;  // a client's abort has no answer
    if (const auto segment = decode_sdo_upload_segment_request(node, f)) return upload_segment(segment->toggle);
    const auto req = decode_sdo_request(node, f);
    const ObjectAddress a{static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8), f.data[3]};
    if (silent_objects.contains(key(a))) return std::nullopt;
    if (!req) return abort(a, SdoAbortCode::command_specifier_unknown);
    if (req->kind == SdoRequestKind::read && a == ObjectAddress{0x1008, 0} && !segmented_device_name.empty()) {
      upload_offset_ = 0;
      return encode_sdo_upload_initiate_segmented(node, a, static_cast<std::uint32_t>(segmented_device_name.size()));
    }
    const auto it = objects.find(key(a));
    if (it == objects.end()) return abort(a, SdoAbortCode::object_does_not_exist);
    if (req->kind == SdoRequestKind::read) {
      if (a == ObjectAddress{0x6061, 0}) return encode_sdo_read_response(node, a, mode_display());
      if (const auto kept = read_overrides.find(key(a)); kept != read_overrides.end())
        return encode_sdo_read_response(node, a, kept->second);
      return encode_sdo_read_response(node, a, it->second.value);
    }
    if (const auto refused = write_aborts.find(key(a)); refused != write_aborts.end()) return abort(a, refused->second);
    if (!it->second.writable) return abort(a, SdoAbortCode::write_of_read_only);
    if (req->data.size_bytes() != it->second.value.size_bytes()) return abort(a, SdoAbortCode::length_mismatch);
    if (a == ObjectAddress{0x60C2, 2} && only_exponent && req->data.as<std::int8_t>() != *only_exponent)
      return abort(a, SdoAbortCode::invalid_value);
    it->second.value = req->data;
    return encode_sdo_write_response(node, a);
  }

  /// The boot-up an NMT reset sends, if any.
  std::optional<Frame> answer_nmt(NmtCommand c) {
    nmt_commands.push_back(c);
    if (c == NmtCommand::reset_communication && reset_communications_ignored > 0) {
      --reset_communications_ignored;
      return std::nullopt;
    }
    if (c == NmtCommand::reset_communication || c == NmtCommand::reset_node) {
      answers_sdo = true;
      return encode_heartbeat(node, NmtState::boot_up);
    }
    return std::nullopt;
  }

 private:
  Frame abort(ObjectAddress a, SdoAbortCode code) const {
    return encode_sdo_abort(node, aborts_without_index ? ObjectAddress{0, 0} : a, code);
  }
  Frame upload_segment(bool toggle) {
    const std::size_t size = std::min<std::size_t>(7, segmented_device_name.size() - upload_offset_);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(segmented_device_name.data()) + upload_offset_;
    upload_offset_ += size;
    return encode_sdo_upload_segment(node, toggle, std::span(bytes, size),
                                     upload_offset_ == segmented_device_name.size());
  }
  std::size_t upload_offset_ = 0;

  SdoData mode_display() {
    const SdoData minus_one = SdoData::of(std::int8_t{-1});
    if (mode_never_follows) return minus_one;
    if (mode_lag_reads > 0) {
      --mode_lag_reads;
      return minus_one;
    }
    return *get({0x6060, 0});
  }
};

/// The drives on the drive end of a socketpair, in a thread; the master's end is master_fd().
class DictionaryBus {
 public:
  using Clock = std::chrono::steady_clock;

  /// `pass_on`, when given, gets every frame no drive answered (the master test's SimDrive).
  explicit DictionaryBus(std::vector<ScriptedDictionary> drives, std::function<void(const Frame&)> pass_on = {})
      : drives_(std::move(drives)), pass_on_(std::move(pass_on)) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) throw std::runtime_error("socketpair");
    socket_.emplace(CanSocket::adopt(fds[0], "drive-end"));
    tx_.emplace(socket_->duplicate("drive-end tx"));  // sends come from two threads
    master_fd_ = fds[1];
    thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
  }
  ~DictionaryBus() {
    thread_.request_stop();
    thread_.join();
  }

  /// The master's end, to adopt (once).
  int master_fd() const { return master_fd_; }
  /// Sends a frame to the master, as if from the bus (the thread that runs pass_on's source).
  void to_master(const Frame& f) {
    std::lock_guard g(send_mutex_);
    tx_->send(f);
  }
  std::unique_lock<std::mutex> lock() { return std::unique_lock(mutex_); }
  ScriptedDictionary& drive(std::size_t i) { return drives_[i]; }
  /// When each heartbeat of node `master` came (read under lock()).
  const std::vector<Clock::time_point>& heartbeats() const { return heartbeats_; }
  NodeId master = *NodeId::from(127);

 private:
  void run(std::stop_token stop) {
    while (!stop.stop_requested()) {
      const Received rx = socket_->receive(CanSocket::Clock::now() + std::chrono::milliseconds(5));
      if (rx.status == RxStatus::failed) return;  // the master's end closed
      if (rx.status != RxStatus::frame) continue;
      handle(rx.frame);
    }
  }
  void handle(const Frame& f) {
    std::optional<Frame> reply;
    bool taken = false;
    {
      std::lock_guard g(mutex_);
      if (f.cob_id == heartbeat_cob_id(master)) {
        heartbeats_.push_back(Clock::now());
        taken = !pass_on_;
      }
      for (ScriptedDictionary& d : drives_) {
        if (f.cob_id == sdo_request_cob_id(d.node)) {
          // With a drive behind, only the objects this one has are its; the rest go on.
          const ObjectAddress a{static_cast<std::uint16_t>(f.data[1] | f.data[2] << 8), f.data[3]};
          if (pass_on_ && !d.get(a)) break;
          reply = d.answer_sdo(f);
          taken = true;
        } else if (f.cob_id == kNmtCobId && f.dlc == 2 && (f.data[1] == 0 || f.data[1] == d.node.value()) &&
                   !pass_on_) {
          if (auto boot = d.answer_nmt(static_cast<NmtCommand>(f.data[0]))) to_master(*boot);
          taken = true;
        }
      }
    }
    if (reply) to_master(*reply);
    if (!taken && pass_on_) pass_on_(f);
  }

  std::vector<ScriptedDictionary> drives_;
  std::function<void(const Frame&)> pass_on_;
  std::optional<CanSocket> socket_, tx_;
  int master_fd_ = -1;
  std::mutex mutex_, send_mutex_;
  std::vector<Clock::time_point> heartbeats_;
  std::jthread thread_;
};

/// The master's SDO client on a DictionaryBus's master end, without a Cia402Bus (which adopts that
/// end itself: one or the other): 200 ms a request, frames other than answers ignored.
struct MasterSdo {
  explicit MasterSdo(const DictionaryBus& bus)
      : socket(CanSocket::adopt(bus.master_fd(), "master-end")),
        sdo(socket, std::chrono::milliseconds(200), [](const Frame&) {}) {}
  CanSocket socket;
  SdoClient sdo;
};

}  // namespace jointd::can::test
