#include "hal/can/sdo_abort.hpp"

namespace jointd::can {

std::string_view sdo_abort_message(SdoAbortCode code) noexcept {
  using enum SdoAbortCode;
  switch (code) {
    case toggle_bit_not_alternated: return "toggle bit not alternated";
    case protocol_timed_out: return "SDO protocol timed out";
    case command_specifier_unknown: return "client/server command specifier not valid or unknown";
    case out_of_memory: return "out of memory";
    case unsupported_access: return "unsupported access to an object";
    case read_of_write_only: return "attempt to read a write only object";
    case write_of_read_only: return "attempt to write a read only object";
    case object_does_not_exist: return "object does not exist in the object dictionary";
    case object_not_mappable: return "object cannot be mapped to the PDO";
    case pdo_length_exceeded: return "the number and length of the objects to be mapped would exceed the PDO length";
    case parameter_incompatibility: return "general parameter incompatibility";
    case internal_incompatibility: return "general internal incompatibility in the device";
    case hardware_error: return "access failed due to a hardware error";
    case length_mismatch: return "data type does not match, length of service parameter does not match";
    case length_too_high: return "data type does not match, length of service parameter too high";
    case length_too_low: return "data type does not match, length of service parameter too low";
    case sub_index_does_not_exist: return "sub-index does not exist";
    case invalid_value: return "invalid value for parameter (download only)";
    case value_too_high: return "value of parameter written too high (download only)";
    case value_too_low: return "value of parameter written too low (download only)";
    case max_less_than_min: return "maximum value is less than minimum value";
    case general_error: return "general error";
    case cannot_store: return "data cannot be transferred or stored to the application";
    case cannot_store_local_control:
      return "data cannot be transferred or stored to the application because of local control";
    case cannot_store_device_state:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case no_object_dictionary: return "object dictionary dynamic generation fails or no object dictionary is present";
    case no_data_available: return "no data available";
  }
  return "unknown SDO abort code";
}

}  // namespace jointd::can
