#include "hal/can/nmt.hpp"

namespace jointd::can {
namespace {

Frame nmt_frame(NmtCommand command, std::uint8_t node_id) noexcept {
  Frame f{.cob_id = kNmtCobId, .dlc = 2};
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node_id;
  return f;
}

bool is_nmt_command(std::uint8_t cs) noexcept {
  switch (static_cast<NmtCommand>(cs)) {
    case NmtCommand::start:
    case NmtCommand::stop:
    case NmtCommand::enter_pre_operational:
    case NmtCommand::reset_node:
    case NmtCommand::reset_communication: return true;
  }
  return false;
}

bool is_nmt_state(std::uint8_t state) noexcept {
  switch (static_cast<NmtState>(state)) {
    case NmtState::boot_up:
    case NmtState::stopped:
    case NmtState::operational:
    case NmtState::pre_operational: return true;
  }
  return false;
}

}  // namespace

Frame encode_nmt(NmtCommand command, NodeId node) noexcept { return nmt_frame(command, node.value()); }

Frame encode_nmt_all(NmtCommand command) noexcept { return nmt_frame(command, 0); }

Decoded<NmtRequest> decode_nmt(const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, kNmtCobId, 2); s != DecodeStatus::ok) {
    return s;
  }
  if (!is_nmt_command(frame.data[0])) return DecodeStatus::unknown_command;
  if (frame.data[1] > NodeId::kMax) return DecodeStatus::invalid_node_id;
  return NmtRequest{static_cast<NmtCommand>(frame.data[0]), frame.data[1]};
}

Frame encode_heartbeat(NodeId node, NmtState state) noexcept {
  Frame f{.cob_id = heartbeat_cob_id(node), .dlc = 1};
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

Decoded<NmtState> decode_heartbeat(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, heartbeat_cob_id(node), 1); s != DecodeStatus::ok) {
    return s;
  }
  if (!is_nmt_state(frame.data[0])) return DecodeStatus::unknown_state;
  return static_cast<NmtState>(frame.data[0]);
}

}  // namespace jointd::can
