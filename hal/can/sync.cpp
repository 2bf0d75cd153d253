#include "hal/can/sync.hpp"

#include "hal/can/cob_id.hpp"

namespace jointd::can {

Frame encode_sync() noexcept { return Frame{.cob_id = kSyncCobId, .dlc = 0}; }

Frame encode_sync(std::uint8_t counter) noexcept {
  Frame f{.cob_id = kSyncCobId, .dlc = 1};
  f.data[0] = counter;
  return f;
}

DecodeStatus decode_sync(const Frame& frame) noexcept { return check_frame(frame, kSyncCobId, 0); }

}  // namespace jointd::can
