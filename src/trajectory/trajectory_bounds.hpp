#pragma once
// The bounds every reader of a trajectory applies (the config files, the service protocol's move
// requests, jointctl), in one place. Constants only.

#include <cstddef>

namespace jointd {

/// Positions are angles of one joint: several turns either way is already far outside any arm.
/// Every target, initial position and soft limit is within ±this.
inline constexpr double kMaxAngleRad = 100.0;

/// The longest duration, start delay, dwell or hold of a move (about 11.6 days): past any real
/// move, yet short enough that the tick arithmetic stays exact. kMaxRunSamples bounds the run.
inline constexpr double kMaxDurationS = 1e6;

/// The most ticks × joints a run may have. Every joint's trajectory table is precomputed at
/// start-up (sizeof(TrajectorySample), 32 bytes, per tick): 2²⁵ samples are 1 GiB, 9.3 hours of
/// one joint at 1 kHz. The config loaders reject longer runs, so that a mistyped duration is a
/// config error rather than std::bad_alloc (or the OOM killer, with the memory locked) at start-up.
inline constexpr std::size_t kMaxRunSamples = std::size_t{1} << 25;

}  // namespace jointd
