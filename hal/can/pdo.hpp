#pragma once
// Retired: the master packs and unpacks by the configured layouts of pdo_map.hpp; this fixed codec
// stays only until jointd-simdrive does the same (pdo_test.cpp checks that both give the same
// frames). New code uses pdo_map.hpp.
//
// The default process-data mapping (transmission type 1: every SYNC), little-endian, packed:
//
//   RPDO1 0x200 + n, 4 bytes   controlword 0x6040 u16, target torque 0x6071 i16
//   TPDO1 0x180 + n, 8 bytes   statusword 0x6041 u16, position actual 0x6064 i32,
//                              torque actual 0x6077 i16
//   TPDO2 0x280 + n, 5 bytes   velocity actual 0x606C i32, modes of operation display 0x6061 i8
//
// Other COB-IDs or layouts are not covered. Encoders and decoders run every tick: noexcept,
// allocation-free (real-time safe).

#include <cstdint>

#include "hal/can/cob_id.hpp"
#include "hal/can/decode_status.hpp"
#include "hal/can/frame.hpp"

namespace jointd::can {

/// Master → drive, applied by the drive at the SYNC after the one it follows.
struct Rpdo1 {
  std::uint16_t controlword = 0;
  std::int16_t target_torque_permille = 0;  ///< ‰ of motor rated torque (0x6076)
  friend bool operator==(const Rpdo1&, const Rpdo1&) = default;
};

/// Drive → master, sampled at SYNC.
struct Tpdo1 {
  std::uint16_t statusword = 0;
  std::int32_t position_actual_inc = 0;     ///< encoder increments
  std::int16_t torque_actual_permille = 0;  ///< ‰ of motor rated torque (0x6076)
  friend bool operator==(const Tpdo1&, const Tpdo1&) = default;
};

/// Drive → master, sampled at SYNC.
struct Tpdo2 {
  std::int32_t velocity_actual_inc_s = 0;  ///< encoder increments per second
  std::int8_t modes_of_operation_display = 0;
  friend bool operator==(const Tpdo2&, const Tpdo2&) = default;
};

inline constexpr std::uint8_t kRpdo1Dlc = 4;
inline constexpr std::uint8_t kTpdo1Dlc = 8;
inline constexpr std::uint8_t kTpdo2Dlc = 5;

Frame encode_rpdo1(NodeId node, const Rpdo1& pdo) noexcept;
Decoded<Rpdo1> decode_rpdo1(NodeId node, const Frame& frame) noexcept;

Frame encode_tpdo1(NodeId node, const Tpdo1& pdo) noexcept;
Decoded<Tpdo1> decode_tpdo1(NodeId node, const Frame& frame) noexcept;

Frame encode_tpdo2(NodeId node, const Tpdo2& pdo) noexcept;
Decoded<Tpdo2> decode_tpdo2(NodeId node, const Frame& frame) noexcept;

}  // namespace jointd::can
