#pragma once
// SDO abort codes (CiA 301 §7.2.4.3.17): the u32 a server (or client) sends in an abort frame,
// and the text a person can act on. Real-time safe.

#include <cstdint>
#include <string_view>

namespace jointd::can {

/// Any u32 is a valid value (vendors add their own); the named ones have a message.
enum class SdoAbortCode : std::uint32_t {
  toggle_bit_not_alternated = 0x05030000,
  protocol_timed_out = 0x05040000,
  command_specifier_unknown = 0x05040001,
  out_of_memory = 0x05040005,
  unsupported_access = 0x06010000,
  read_of_write_only = 0x06010001,
  write_of_read_only = 0x06010002,
  object_does_not_exist = 0x06020000,
  object_not_mappable = 0x06040041,
  pdo_length_exceeded = 0x06040042,
  parameter_incompatibility = 0x06040043,
  internal_incompatibility = 0x06040047,
  hardware_error = 0x06060000,
  length_mismatch = 0x06070010,
  length_too_high = 0x06070012,
  length_too_low = 0x06070013,
  sub_index_does_not_exist = 0x06090011,
  invalid_value = 0x06090030,
  value_too_high = 0x06090031,
  value_too_low = 0x06090032,
  max_less_than_min = 0x06090036,
  general_error = 0x08000000,
  cannot_store = 0x08000020,
  cannot_store_local_control = 0x08000021,
  cannot_store_device_state = 0x08000022,
  no_object_dictionary = 0x08000023,
  no_data_available = 0x08000024,
};

/// CiA 301's description of the code, or "unknown SDO abort code" for one not listed above.
std::string_view sdo_abort_message(SdoAbortCode code) noexcept;

}  // namespace jointd::can
