#pragma once
// NMT (CiA 301 network management): the master's node-control commands on COB-ID 0x000 and the
// heartbeat / boot-up message a node sends on 0x700 + n. Encoders and decoders are noexcept and
// allocation-free (real-time safe); decoders validate COB-ID, DLC and every enumerated byte.

#include <cstdint>

#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"

namespace jointd::can {

/// NMT command specifier, byte 0 of an NMT frame.
enum class NmtCommand : std::uint8_t {
  start = 0x01,  ///< → operational
  stop = 0x02,   ///< → stopped
  enter_pre_operational = 0x80,
  reset_node = 0x81,
  reset_communication = 0x82,
};

/// The NMT command a master sends its nodes after stopping them: none, enter pre-operational
/// (the default: SDO still answered), or stop.
enum class NmtOnStop : std::uint8_t { none, pre_operational, stop };

/// A decoded NMT command: node_id 0 addresses all nodes.
struct NmtRequest {
  NmtCommand command = NmtCommand::start;
  std::uint8_t node_id = 0;  ///< 0 (all) or 1..127

  constexpr bool addresses(NodeId n) const noexcept { return node_id == 0 || node_id == n.value(); }
  friend bool operator==(const NmtRequest&, const NmtRequest&) = default;
};

/// NMT state as a heartbeat reports it; boot_up is the one-off message after (re)initialisation.
enum class NmtState : std::uint8_t {
  boot_up = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};

/// [cs, n] on 0x000.
Frame encode_nmt(NmtCommand command, NodeId node) noexcept;
/// [cs, 0] on 0x000: every node obeys.
Frame encode_nmt_all(NmtCommand command) noexcept;
Decoded<NmtRequest> decode_nmt(const Frame& frame) noexcept;

/// [state] on 0x700 + n.
Frame encode_heartbeat(NodeId node, NmtState state) noexcept;
/// Expects the heartbeat of `node` (wrong_cob_id for any other node's).
Decoded<NmtState> decode_heartbeat(NodeId node, const Frame& frame) noexcept;

}  // namespace jointd::can
