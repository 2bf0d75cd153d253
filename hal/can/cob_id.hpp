#pragma once
// CANopen node-IDs and the predefined connection set (CiA 301): the COB-ID of every object a
// CiA 402 drive with node-ID n uses. All constexpr and real-time safe.

#include <cstdint>
#include <optional>

namespace jointd::can {

/// A CANopen node-ID, 1..127. Only NodeId::from makes one, so every NodeId is valid.
class NodeId {
 public:
  static constexpr int kMin = 1;
  static constexpr int kMax = 127;

  /// std::nullopt outside kMin..kMax (0 is NMT's "all nodes", not a node).
  static constexpr std::optional<NodeId> from(int id) noexcept {
    if (id < kMin || id > kMax) return std::nullopt;
    return NodeId(static_cast<std::uint8_t>(id));
  }

  constexpr std::uint8_t value() const noexcept { return value_; }
  friend constexpr bool operator==(NodeId, NodeId) = default;

 private:
  constexpr explicit NodeId(std::uint8_t id) noexcept : value_(id) {}
  std::uint8_t value_;
};

inline constexpr std::uint16_t kNmtCobId = 0x000;
inline constexpr std::uint16_t kSyncCobId = 0x080;

/// The predefined connection set: function code + node-ID.
constexpr std::uint16_t node_cob_id(std::uint16_t function_code, NodeId n) noexcept {
  return static_cast<std::uint16_t>(function_code + n.value());
}

constexpr std::uint16_t emcy_cob_id(NodeId n) noexcept { return node_cob_id(0x080, n); }
/// Drive → master process data.
constexpr std::uint16_t tpdo1_cob_id(NodeId n) noexcept { return node_cob_id(0x180, n); }
constexpr std::uint16_t tpdo2_cob_id(NodeId n) noexcept { return node_cob_id(0x280, n); }
/// Master → drive process data.
constexpr std::uint16_t rpdo1_cob_id(NodeId n) noexcept { return node_cob_id(0x200, n); }
/// SDO client → server (master → drive).
constexpr std::uint16_t sdo_request_cob_id(NodeId n) noexcept { return node_cob_id(0x600, n); }
/// SDO server → client (drive → master).
constexpr std::uint16_t sdo_response_cob_id(NodeId n) noexcept { return node_cob_id(0x580, n); }
constexpr std::uint16_t heartbeat_cob_id(NodeId n) noexcept { return node_cob_id(0x700, n); }

}  // namespace jointd::can
