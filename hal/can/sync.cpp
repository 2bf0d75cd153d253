#include "hal/can/sync.hpp"

#include "hal/can/cob_id.hpp"

namespace jointd::can {

Frame encode_sync() noexcept { return Frame{.cob_id = kSyncCobId, .dlc = 0}; }

DecodeStatus decode_sync(const Frame& frame) noexcept { return check_frame(frame, kSyncCobId, 0); }

}  // namespace jointd::can
