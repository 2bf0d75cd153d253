#include "hal/can/pdo.hpp"

#include "hal/can/little_endian.hpp"

namespace jointd::can {
Frame encode_rpdo1(NodeId node, const Rpdo1& pdo) noexcept {
  Frame f{.cob_id = rpdo1_cob_id(node), .dlc = kRpdo1Dlc};
  store_le(f.data, 0, pdo.controlword);
  store_le(f.data, 2, pdo.target_torque_permille);
  return f;
}

Decoded<Rpdo1> decode_rpdo1(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, rpdo1_cob_id(node), kRpdo1Dlc);
      s != DecodeStatus::ok) {
    return s;
  }
  return Rpdo1{.controlword = load_le<std::uint16_t>(frame.data, 0),
               .target_torque_permille = load_le<std::int16_t>(frame.data, 2)};
}

Frame encode_tpdo1(NodeId node, const Tpdo1& pdo) noexcept {
  Frame f{.cob_id = tpdo1_cob_id(node), .dlc = kTpdo1Dlc};
  store_le(f.data, 0, pdo.statusword);
  store_le(f.data, 2, pdo.position_actual_inc);
  store_le(f.data, 6, pdo.torque_actual_permille);
  return f;
}

Decoded<Tpdo1> decode_tpdo1(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, tpdo1_cob_id(node), kTpdo1Dlc);
      s != DecodeStatus::ok) {
    return s;
  }
  return Tpdo1{.statusword = load_le<std::uint16_t>(frame.data, 0),
               .position_actual_inc = load_le<std::int32_t>(frame.data, 2),
               .torque_actual_permille = load_le<std::int16_t>(frame.data, 6)};
}

Frame encode_tpdo2(NodeId node, const Tpdo2& pdo) noexcept {
  Frame f{.cob_id = tpdo2_cob_id(node), .dlc = kTpdo2Dlc};
  store_le(f.data, 0, pdo.velocity_actual_inc_s);
  store_le(f.data, 4, pdo.modes_of_operation_display);
  return f;
}

Decoded<Tpdo2> decode_tpdo2(NodeId node, const Frame& frame) noexcept {
  if (const DecodeStatus s = check_frame(frame, tpdo2_cob_id(node), kTpdo2Dlc);
      s != DecodeStatus::ok) {
    return s;
  }
  return Tpdo2{.velocity_actual_inc_s = load_le<std::int32_t>(frame.data, 0),
               .modes_of_operation_display = load_le<std::int8_t>(frame.data, 4)};
}

}  // namespace jointd::can
