// can_socket_smoke IFACE DOWN_IFACE: CanSocket on a real (virtual) CAN interface, run through
// with-vcan by can_socket_smoke.sh. One socket sends SYNC, a heartbeat and an SDO request; a
// second socket filtered on SYNC and the SDO request COB-ID must receive exactly those two, in
// order, then time out within its budget. DOWN_IFACE must exist and be down. Exit 0 if all holds.

#include <chrono>
#include <cstdint>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include "hal/can/can_error.hpp"
#include "hal/can/can_socket.hpp"
#include "hal/can/cia402_codec.hpp"

namespace {

using namespace std::chrono_literals;
using namespace jointd::can;

int failures = 0;

void check(bool ok, std::string_view what) {
  std::cout << (ok ? "ok     " : "FAILED ") << what << '\n';
  if (!ok) ++failures;
}

std::string open_error(const std::string& interface) {
  try {
    CanSocket::open(interface, {});
  } catch (const CanError& e) {
    return e.what();
  }
  return "(no error)";
}

void run(const std::string& interface, const std::string& down_interface) {
  const NodeId node = *NodeId::from(1);
  const std::uint16_t listened[] = {kSyncCobId, sdo_request_cob_id(node)};
  CanSocket receiver = CanSocket::open(interface, listened);
  CanSocket sender = CanSocket::open(interface, {});

  const Frame sync = encode_sync();
  const Frame unlisted = encode_heartbeat(node, NmtState::operational);  // 0x701
  const Frame sdo =
      encode_sdo_write_request(node, cia402::kModesOfOperation, SdoData::of(cia402::kModeCyclicSynchronousTorque));
  check(sender.send(sync) == TxStatus::sent, "send SYNC");
  check(sender.send(unlisted) == TxStatus::sent, "send heartbeat 0x701 (not in the filter)");
  check(sender.send(sdo) == TxStatus::sent, "send SDO write 0x6060 = 10 on 0x601");

  const Received first = receiver.receive(CanSocket::Clock::now() + 1s);
  check(first.status == RxStatus::frame && first.frame == sync, "receive SYNC first");
  // The heartbeat went out between the two: receiving the SDO next shows the filter dropped it.
  const Received second = receiver.receive(CanSocket::Clock::now() + 1s);
  check(second.status == RxStatus::frame && second.frame == sdo,
        "receive the SDO request next: " + to_candump(second.frame));

  const auto start = CanSocket::Clock::now();
  const Received none = receiver.receive(start + 100ms);
  const auto waited = CanSocket::Clock::now() - start;
  check(none.status == RxStatus::timeout, "nothing else arrives");
  // The guest's timers jitter by milliseconds: only the lower bound is exact.
  check(waited >= 100ms && waited < 2s,
        "budgeted receive waits 100 ms: " +
            std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(waited).count()) + " us");

  check(sender.receive(CanSocket::Clock::now()).status == RxStatus::timeout,
        "a socket with an empty filter receives nothing (nor its own frames)");
  check(receiver.stats().rx_frames == 2 && sender.stats().tx_frames == 3, "counters");

  check(open_error(down_interface).find("is down; bring it up") != std::string::npos,
        "opening down " + down_interface + ": " + open_error(down_interface));
  check(open_error("vcan-missing").find("does not exist") != std::string::npos,
        "opening a missing interface: " + open_error("vcan-missing"));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: can_socket_smoke IFACE DOWN_IFACE\n";
    return 2;
  }
  try {
    run(argv[1], argv[2]);
  } catch (const std::exception& e) {
    std::cout << "FAILED " << e.what() << '\n';
    return 1;
  }
  std::cout << (failures == 0 ? "all checks passed\n" : "some checks FAILED\n");
  return failures == 0 ? 0 : 1;
}
