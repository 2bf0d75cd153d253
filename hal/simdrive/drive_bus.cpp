#include "hal/simdrive/drive_bus.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "hal/can/can_error.hpp"
#include "hal/can/cob_id.hpp"
#include "hal/simdrive/drive_log.hpp"

namespace jointd::simdrive {
namespace {

using Clock = can::CanSocket::Clock;

[[noreturn]] void socket_failed(const can::CanSocket& socket, std::string_view what) {
  const int err = socket.last_errno();
  throw can::CanError("CAN interface '" + socket.name() + "': " + std::string(what) +
                      " failed: " + (err == 0 ? std::string("the peer closed the connection") : std::strerror(err)));
}

void send_all(can::CanSocket& socket, std::span<const can::Frame> frames) {
  for (const can::Frame& f : frames) {
    if (socket.send(f) == can::TxStatus::failed) socket_failed(socket, "sending");
  }
}

void log_error_frame(const can::ErrorFrame& e) {
  spdlog::warn("CAN error frame:{}{}{}{}{}", e.bus_off ? " bus-off" : "", e.error_passive() ? " error-passive" : "",
               e.tx_timeout ? " tx-timeout" : "", e.rx_overflow || e.tx_overflow ? " controller-overflow" : "",
               e.restarted ? " restarted" : "");
}

}  // namespace

std::vector<std::uint16_t> drive_cob_ids(std::span<const SimDrive> drives) {
  std::vector<std::uint16_t> ids{can::kNmtCobId, can::kSyncCobId};
  const auto add = [&](std::uint16_t id) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  };
  for (const SimDrive& d : drives) {
    add(can::sdo_request_cob_id(d.node_id()));
    for (std::size_t k = 0; k < can::kMaxPdos; ++k) {
      const auto function = static_cast<std::uint16_t>(0x200 + 0x100 * k);
      add(can::node_cob_id(function, d.node_id()));  // predefined connection set
      add(d.pdo_parameters().rpdos()[k].cob_id());   // the stored one, if another
    }
  }
  // Any node's heartbeat: the master's is the one 0x1016 is written to watch, at run time.
  for (int id = can::NodeId::kMin; id <= can::NodeId::kMax; ++id) {
    const auto node = *can::NodeId::from(id);
    const bool own = std::any_of(drives.begin(), drives.end(), [&](const SimDrive& d) { return d.node_id() == node; });
    if (!own) add(can::heartbeat_cob_id(node));
  }
  return ids;
}

void run_drives(can::CanSocket& socket, std::span<SimDrive> drives, const std::atomic<bool>& stop) {
  DriveLog log(drives);
  for (SimDrive& d : drives) send_all(socket, d.power_on(Clock::now()));
  log.update();

  while (!stop.load(std::memory_order_relaxed)) {
    Clock::time_point deadline = Clock::now() + kStopPollPeriod;
    for (const SimDrive& d : drives) deadline = std::min(deadline, d.next_deadline());

    const can::Received received = socket.receive(deadline);
    const Clock::time_point now = Clock::now();
    switch (received.status) {
      case can::RxStatus::frame:
        for (SimDrive& d : drives) send_all(socket, d.on_frame(received.frame, now));
        break;
      case can::RxStatus::error_frame: log_error_frame(received.error); break;
      case can::RxStatus::timeout: break;
      case can::RxStatus::failed: socket_failed(socket, "receiving");
    }
    for (SimDrive& d : drives) send_all(socket, d.on_time(now));
    log.update();
  }
  log.summary(socket.stats());
}

}  // namespace jointd::simdrive
