#include "control/torque_feasibility.hpp"

namespace jointd {

namespace {

// Doubling a move's duration this many times (×1024) without fitting means no duration fits:
// the peak is then within a millionth of its limit, the gravity torque of the path.
constexpr int kMaxDoublings = 10;
constexpr double kRelativeTolerance = 1e-6;

}  // namespace

TorqueFeasibility check_torque_feasibility(const TrajectorySpec& spec, const PendulumParams& model,
                                           const JointLimits& limits, double period_s, HoldCompensation compensation) {
  auto peak_nm = [&](const TrajectorySpec& s) {
    return TrajectoryTable(s, model, period_s, compensation).peak_feedforward_nm();
  };
  TorqueFeasibility r;
  r.allowed_nm = limits.max_torque_nm - spec.feedback_reserve_nm;
  r.needed_nm = peak_nm(spec);
  r.spec = spec;
  r.scaled_needed_nm = r.needed_nm;
  if (r.needed_nm <= r.allowed_nm) return r;
  if (spec.torque_limit_policy != TorqueLimitPolicy::time_scale) {
    r.verdict =
        spec.torque_limit_policy == TorqueLimitPolicy::saturate ? TorqueVerdict::saturates : TorqueVerdict::too_fast;
    return r;
  }

  // Move by move: the prefix of the trajectory up to move i, earlier moves already scaled, so
  // each bisection sees only its own move's duration change.
  TrajectorySpec scaled = spec;
  scaled.moves.clear();
  for (const MoveSpec& move : spec.moves) {
    scaled.moves.push_back(move);
    auto fits = [&](double duration_s) {
      scaled.moves.back().duration_s = duration_s;
      return peak_nm(scaled) <= r.allowed_nm;
    };
    if (fits(move.duration_s)) continue;
    double too_short_s = move.duration_s, long_enough_s = move.duration_s;
    int doublings = 0;
    do {
      too_short_s = long_enough_s;
      long_enough_s *= 2.0;
    } while (!fits(long_enough_s) && ++doublings < kMaxDoublings);
    if (doublings == kMaxDoublings) {
      r.verdict = TorqueVerdict::unreachable;
      return r;
    }
    while (long_enough_s - too_short_s > kRelativeTolerance * long_enough_s) {
      const double mid_s = 0.5 * (too_short_s + long_enough_s);
      (fits(mid_s) ? long_enough_s : too_short_s) = mid_s;
    }
    scaled.moves.back().duration_s = long_enough_s;
  }
  r.verdict = TorqueVerdict::scaled;
  r.scaled_needed_nm = peak_nm(scaled);
  r.spec = std::move(scaled);
  return r;
}

}  // namespace jointd
