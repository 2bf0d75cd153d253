#pragma once
// One "bus" of simulated drives (hal/simdrive, node-IDs 1..count, lock-step at 1 ms, no
// heartbeat) on a socketpair that carries struct can_frame records, for the master's and the
// arm's tests: the drives' own loop in a thread; between master and drives, the commissioning
// objects the simulated drive does not have (PDO parameters, 0x1006, 0x60C2, 0x6072, 0x1016,
// 0x6007) answered by a scripted dictionary, everything else passed through both ways; frames
// can be injected as if from another device. Not real-time; test code.

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "hal/can/can_error.hpp"
#include "hal/can/cia402_master.hpp"
#include "hal/simdrive/drive_bus.hpp"
#include "scripted_dictionary.hpp"

namespace jointd::can::test {

class SimulatedBus {
 public:
  /// `faults` for the drive with node-ID `faulty_node`, or for every drive when it is nullopt.
  /// With `mapping`, the master's set-up maps each drive so, and the simulated drives take every
  /// commissioning object themselves (nothing is answered in between). `sync_timeout_s`: the
  /// drives' SYNC watchdog, by default long for a shared machine that can hold the master's
  /// thread for a tenth of a second (the watchdog is not what these tests are about).
  SimulatedBus(int count, const simdrive::FaultPlan& faults = {}, std::optional<int> faulty_node = std::nullopt,
               PdoMapping (*mapping)(NodeId) = nullptr, double sync_timeout_s = 2.0) {
    using namespace std::chrono_literals;
    simdrive::DriveTiming timing;
    timing.heartbeat_ms = 0;
    timing.sync_timeout_s = sync_timeout_s;
    std::vector<ScriptedDictionary> commissioning_objects;
    for (int id = 1; id <= count; ++id) {
      const bool faulty = !faulty_node || *faulty_node == id;
      drives_.emplace_back(simdrive::DriveSettings{.node_id = *NodeId::from(id)}, timing,
                           faulty ? faults : simdrive::FaultPlan{});
      DriveSetup d;
      d.node = *NodeId::from(id);
      d.mapping = mapping ? mapping(d.node) : default_mapping(d.node);
      d.torque_limit_nm = 10.0;
      setup.drives.push_back(d);
      ScriptedDictionary none;
      none.node = d.node;
      commissioning_objects.push_back(mapping ? none : objects_the_simulated_drive_lacks(d.node));
    }
    setup.interface = "pair";
    setup.boot_timeout = 500ms;
    setup.state_timeout = 300ms;
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) throw std::runtime_error("socketpair");
    injector_fd = ::dup(fds[0]);  // frames sent here reach the master as if from the bus
    drive_socket_.emplace(CanSocket::adopt(fds[0], "drive-end"));
    sim_side_.emplace(CanSocket::adopt(fds[1], "sim-side"));
    sim_side_tx_.emplace(sim_side_->duplicate("sim-side tx"));
    proxy_.emplace(commissioning_objects, [this](const Frame& f) { sim_side_tx_->send(f); });
    relay_ = std::jthread([this](std::stop_token relay_stop) {
      while (!relay_stop.stop_requested()) {
        const Received rx = sim_side_->receive(CanSocket::Clock::now() + 5ms);
        if (rx.status == RxStatus::failed) return;
        if (rx.status == RxStatus::frame) proxy_->to_master(rx.frame);
      }
    });
    loop_ = std::jthread([this] {
      try {
        simdrive::run_drives(*drive_socket_, drives_, stop);
      } catch (const CanError&) {
        // The master's end closed when its bus was destroyed: the drives' bus is gone.
      }
    });
  }
  ~SimulatedBus() {
    stop = true;
    if (loop_.joinable()) loop_.join();
    if (injector_fd >= 0) ::close(injector_fd);
  }
  SimulatedBus(const SimulatedBus&) = delete;
  SimulatedBus& operator=(const SimulatedBus&) = delete;

  /// The master's end of the bus (once), named `name` in messages.
  CanSocket master_socket(std::string name) { return CanSocket::adopt(proxy_->master_fd(), std::move(name)); }
  /// A frame from "another device on the bus", queued for the master before what the drives send
  /// next. Unlike a Frame from the codec it may have any DLC and any bytes.
  void inject(std::uint16_t cob_id, std::initializer_list<std::uint8_t> data) {
    Frame f{.cob_id = cob_id, .dlc = static_cast<std::uint8_t>(std::min(data.size(), kMaxDataBytes))};
    std::copy_n(data.begin(), f.dlc, f.data.begin());
    proxy_->to_master(f);
  }
  /// From now on the requests for `object` of drive i (node-ID i + 1), one of the commissioning
  /// objects answered in between, get no answer: a slow SDO phase.
  void silence_object(std::size_t i, ObjectAddress object) {
    const auto lock = proxy_->lock();
    proxy_->drive(i).silent_objects.insert(ScriptedDictionary::key(object));
  }
  /// A drive, once the drives' thread has ended: its state is read without a race (ThreadSanitizer).
  const simdrive::SimDrive& stopped_drive(std::size_t i) {
    stop = true;
    if (loop_.joinable()) loop_.join();
    return drives_[i];
  }
  /// The drives' end of the socketpair, read once the drives' thread has ended (stopped_drive).
  const CanSocket& drive_socket() const { return *drive_socket_; }

  Cia402BusSetup setup;  ///< the drives with the default mapping; a master's set-up to start from
  int injector_fd = -1;
  std::atomic<bool> stop{false};  ///< silences the drives

 private:
  static ScriptedDictionary objects_the_simulated_drive_lacks(NodeId n) {
    ScriptedDictionary all = ScriptedDictionary::as_shipped(n), some;
    some.node = n;
    for (const auto& [key, object] : all.objects) {
      const auto index = static_cast<std::uint16_t>(key >> 8);
      if (index == 0x1006 || index == 0x1016 || (index >= 0x1400 && index < 0x1C00) || index == 0x6007 ||
          index == 0x6072 || index == 0x60C2)
        some.objects[key] = object;
    }
    return some;
  }

  std::vector<simdrive::SimDrive> drives_;
  std::optional<CanSocket> drive_socket_;
  std::optional<CanSocket> sim_side_, sim_side_tx_;
  std::optional<DictionaryBus> proxy_;
  std::jthread relay_;
  std::jthread loop_;
};

}  // namespace jointd::can::test
