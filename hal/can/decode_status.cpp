#include "hal/can/decode_status.hpp"

namespace jointd::can {

std::string_view to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::wrong_cob_id: return "wrong COB-ID";
    case DecodeStatus::wrong_dlc: return "wrong data length";
    case DecodeStatus::unknown_command: return "unknown command specifier";
    case DecodeStatus::unknown_state: return "unknown NMT state";
    case DecodeStatus::invalid_node_id: return "invalid node-ID";
  }
  return "invalid DecodeStatus";
}

}  // namespace jointd::can
