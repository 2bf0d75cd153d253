#pragma once
// The longest command delay, in ticks, anything in jointd models or compensates: the simulated
// plant's delay line, the controller's state predictor and the identification's search size
// their fixed rings by it, and the config readers bound delay_ticks with it. A CiA 402 loop has 1.

namespace jointd {

inline constexpr int kMaxDelayTicks = 15;

}  // namespace jointd
