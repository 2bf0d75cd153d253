#pragma once
// The simulated drives on a CAN socket: powers them on, then receives with a deadline that is
// the earliest of their next_deadline()s, hands every frame to every drive (each takes what is
// addressed to it), calls on_time(), and sends what they answer, until `stop` is set.
// Not real-time (it logs state changes through DriveLog); it runs the drives' real-time safe
// calls on the socket's thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/can/can_socket.hpp"
#include "hal/simdrive/sim_drive.hpp"

namespace jointd::simdrive {

/// How often the loop looks at `stop` at the latest while nothing else is due.
inline constexpr std::chrono::milliseconds kStopPollPeriod{50};

/// The COB-IDs the drives listen to: NMT, SYNC, each node's SDO requests and its RPDO1..4 on the
/// predefined COB-IDs and on the stored ones, and the heartbeats of every other node (0x1016).
/// A master that moves an RPDO to yet another COB-ID at run time is not heard on a real socket
/// (the kernel's filter is fixed when it opens): at most 512 exact IDs fit in CAN_RAW_FILTER.
std::vector<std::uint16_t> drive_cob_ids(std::span<const SimDrive> drives);

/// Runs until `stop` becomes true. Throws can::CanError when the socket fails (receive or send
/// reports RxStatus/TxStatus::failed), naming the interface and errno. A full transmit queue only
/// drops the frame (the socket counts it).
void run_drives(can::CanSocket& socket, std::span<SimDrive> drives, const std::atomic<bool>& stop);

}  // namespace jointd::simdrive
