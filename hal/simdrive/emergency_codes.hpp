#pragma once
// The emergency error codes (CiA 301 / CiA 402) the simulated drive sends in EMCY frames, and the
// error register 0x1001 bits that go with them. Real-time safe.

#include <cstdint>

namespace jointd::simdrive {

namespace emcy_code {
/// "Error reset or no error": sent when an error has gone (fault reset, SYNC back).
inline constexpr std::uint16_t kErrorReset = 0x0000;
/// CiA 301 "Communication" (generic): no SYNC for sync_timeout_s while operation was enabled.
/// CiA 301 defines no dedicated SYNC-loss code; 0x8100 is what e.g. CANopenNode sends for it.
inline constexpr std::uint16_t kSyncLost = 0x8100;
/// CiA 301 "Life guard error or heartbeat error": a 0x1016 producer's heartbeat timed out.
inline constexpr std::uint16_t kHeartbeatLost = 0x8130;
/// CiA 402 "Continuous over current (device internal)": the default of an injected drive fault.
inline constexpr std::uint16_t kDefaultDriveFault = 0x2310;
/// CiA 402 "Drive temperature" (device): the default of an injected warning.
inline constexpr std::uint16_t kDefaultWarning = 0x4310;
}  // namespace emcy_code

namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;  ///< set whenever any error is present
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kManufacturer = 0x80;

/// The 0x1001 bits an active error with this EMCY code sets, by CiA 301's error code classes:
/// 0x2xxx current, 0x3xxx voltage, 0x4xxx temperature, 0x81xx/0x82xx communication/protocol,
/// 0xFFxx device specific (manufacturer bit); any other class only the generic bit.
/// 0 for kErrorReset.
constexpr std::uint8_t bits_for(std::uint16_t code) noexcept {
  if (code == emcy_code::kErrorReset) return 0;
  const auto with_generic = [](std::uint8_t bit) { return static_cast<std::uint8_t>(kGeneric | bit); };
  switch (code >> 12) {
    case 0x2: return with_generic(kCurrent);
    case 0x3: return with_generic(kVoltage);
    case 0x4: return with_generic(kTemperature);
    default: break;
  }
  if ((code >> 8) == 0x81 || (code >> 8) == 0x82) return with_generic(kCommunication);
  if ((code >> 8) == 0xFF) return with_generic(kManufacturer);
  return kGeneric;
}
}  // namespace error_register

}  // namespace jointd::simdrive
