// The CiA 402 master's frame acceptance (Cia402Bus::dispatch, the SDO client, the boot-up wait)
// on fuzzed frames from "the drives", over a socketpair its CanSocket adopted. Byte 0 chooses:
//
//   even  start-up: the frames are queued, the drives' side stops sending (end of stream), then
//         configure() runs over them: it may succeed or throw CanError, nothing else;
//   odd   the cycle: before each read() the steps up to one whose aux byte is odd are sent, then
//         read() and write() of fixed torques. Every RPDO1 the master sends must carry exactly
//         those torques (enable operation, the torque in ‰ of the rated torque) whatever came in:
//         bad input never changes the command.
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "frame_script.hpp"
#include "hal/can/can_error.hpp"
#include "hal/can/cia402_master.hpp"

namespace {

using namespace jointd;
using namespace jointd::can;

void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "property violated: %s\n", what);
    std::abort();
  }
}

void send_raw(int fd, const Frame& f) {
  can_frame cf{};
  cf.can_id = f.cob_id;
  cf.len = f.dlc;
  std::memcpy(cf.data, f.data.data(), f.dlc);
  (void)::send(fd, &cf, sizeof cf, MSG_DONTWAIT);  // a full queue drops it, as a bus would
}

// What the master sent since the last call: checks every RPDO1 against the command.
void check_sent(int fd, const JointArray<double>& torque_nm) {
  can_frame cf;
  while (::recv(fd, &cf, sizeof cf, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof cf)) {
    for (std::size_t j = 0; j < torque_nm.size(); ++j) {
      if (cf.can_id != rpdo1_cob_id(*NodeId::from(static_cast<int>(j) + 1))) continue;
      const std::int16_t expected = DriveUnits{1048576.0, 1.0}.torque_permille(torque_nm[j], 10.0);
      Frame f{.cob_id = static_cast<std::uint16_t>(cf.can_id), .dlc = cf.len};
      std::memcpy(f.data.data(), cf.data, cf.len);
      ProcessData rpdo;
      require(unpack_pdo(default_rpdo1(*NodeId::from(static_cast<int>(j) + 1)), f, rpdo) &&
                  rpdo.controlword == cia402::controlword::kEnableOperation && rpdo.target_torque_permille == expected,
              "the RPDO1 carries the commanded torque");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) std::abort();
  const int drives_end = fds[1];
  Cia402BusSetup setup;
  setup.interface = "fuzz";
  for (const auto& [id, increments] : {std::pair{1, 1048576.0}, std::pair{2, 4096.0}}) {
    DriveSetup d;
    d.node = *NodeId::from(id);
    d.mapping = default_mapping(d.node);
    d.increments_per_revolution = increments;
    d.torque_limit_nm = 10.0;
    d.follows_command_bit = false;  // the fuzzed statuswords are judged by the state bits alone
    setup.drives.push_back(d);
  }
  setup.master_heartbeat = std::chrono::milliseconds(0);  // no thread per input
  setup.feedback_budget = std::chrono::nanoseconds(0);    // never wait: the input is all there is
  setup.boot_timeout = setup.sdo_timeout = std::chrono::milliseconds(1);
  {
    Cia402Bus bus(setup, CanSocket::adopt(fds[0], "fuzz"));
    fuzz::FrameScript script(data + 1, size - 1);
    if ((data[0] & 1) == 0) {
      while (const auto step = script.next()) send_raw(drives_end, step->frame);
      ::shutdown(drives_end, SHUT_WR);
      try {
        bus.configure();
      } catch (const CanError&) {
        // expected: the drives' frames did not make a valid start-up
      }
    } else {
      // The master starts with rated torque 1 N·m (configure() did not run): 1.5 N·m is 1500 ‰.
      JointArray<double> torque_nm(2);
      torque_nm[0] = 1.5;
      torque_nm[1] = -2.5;
      JointArray<hal::JointFeedback> feedback(2);
      bool more = true;
      while (more) {
        while (true) {
          const auto step = script.next();
          if (!step) {
            more = false;
            break;
          }
          send_raw(drives_end, step->frame);
          if (step->aux & 1) break;
        }
        (void)bus.read(hal::Clock::now(), feedback);
        for (const hal::JointFeedback& fb : feedback)
          require(std::isfinite(fb.state.position_rad) && std::isfinite(fb.state.velocity_rad_s) &&
                      std::isfinite(fb.torque_nm),
                  "finite feedback");
        (void)bus.write(torque_nm);
        check_sent(drives_end, torque_nm);
      }
    }
  }
  ::close(drives_end);
  return 0;
}
