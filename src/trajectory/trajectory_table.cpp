#include "trajectory/trajectory_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "trajectory/sine_pulse.hpp"
#include "trajectory/smoothing_filter.hpp"

namespace jointd {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kSettledRad = 1e-9;  // a table ends where the filter stays this close to the target

// A change of the raw acceleration: a pulse begins (omega > 0) or ends (omega == 0).
struct InputEvent {
  double time_s;
  double amplitude_rad_s2;
  double omega_rad_s;
};

std::vector<InputEvent> input_events(const TrajectorySpec& spec) {
  std::vector<InputEvent> events;
  double t = 0.0;
  double from = spec.initial_position_rad;
  for (const MoveSpec& m : spec.moves) {
    const SinePulse pulse{t + m.start_delay_s, m.duration_s, from, m.target_rad - from};
    events.push_back({pulse.start_time_s, pulse.amplitude_rad_s2(), kTwoPi / m.duration_s});
    events.push_back({pulse.start_time_s + m.duration_s, 0.0, 0.0});
    t += m.start_delay_s + m.duration_s + m.dwell_s;
    from = m.target_rad;
  }
  return events;
}

// Where the trajectory comes to rest: the raw position after its last move.
double final_position_rad(const TrajectorySpec& spec) noexcept {
  if (!spec.knots.empty()) return spec.knots.back().motion.position_rad;
  return spec.moves.empty() ? spec.initial_position_rad : spec.moves.back().target_rad;
}

// A waypoint path's samples: its last knot's t_s, and ticks 0 … the first at or after it.
std::size_t knot_ticks(const TrajectorySpec& spec, double period_s) {
  return static_cast<std::size_t>(std::ceil(spec.knots.back().t_s / period_s - 1e-9)) + 1;
}

}  // namespace

TrajectorySpec hold_at(double position_rad) {
  return TrajectorySpec{position_rad, 30.0, {MoveSpec{position_rad, 0.1, 0.0, 0.0}}};
}

TrajectorySpec resume_from(const TrajectorySpec& spec, double elapsed_s, double position_rad) {
  if (!spec.knots.empty()) {
    TrajectorySpec resumed;
    resumed.initial_position_rad = position_rad;
    resumed.filter_cutoff_hz = spec.filter_cutoff_hz;
    resumed.moves.push_back({final_position_rad(spec), spec.total_duration_s(), 0.0, 0.0});
    return resumed;
  }
  TrajectorySpec resumed = spec;
  resumed.initial_position_rad = position_rad;
  resumed.moves.clear();
  double end_s = 0.0;
  for (const MoveSpec& m : spec.moves) {
    end_s += m.start_delay_s + m.duration_s + m.dwell_s;
    if (end_s > elapsed_s) resumed.moves.push_back(m);
  }
  if (resumed.moves.empty()) resumed.moves.push_back(spec.moves.back());
  return resumed;
}

double TrajectorySpec::total_duration_s() const noexcept {
  if (!knots.empty()) return knots.back().t_s;
  double t = 0.0;
  for (const MoveSpec& m : moves) t += m.start_delay_s + m.duration_s + m.dwell_s;
  return t;
}

double TrajectorySpec::max_excursion_rad() const noexcept {
  double e = 0.0;
  for (const Knot& k : knots) e = std::max(e, std::abs(k.motion.position_rad - initial_position_rad));
  for (const MoveSpec& m : moves) e = std::max(e, std::abs(m.target_rad - initial_position_rad));
  return e;
}

std::size_t trajectory_ticks(const TrajectorySpec& spec, double period_s) {
  if (!spec.knots.empty()) return knot_ticks(spec, period_s);
  std::size_t last = static_cast<std::size_t>(std::llround(spec.total_duration_s() / period_s));
  // The moves end when their raw accelerations do; the filter then still lags (by 2/ω_f, some
  // 1e-5 rad after a 1 rad move at 30 Hz). Run it on, input zero, to the first tick from which
  // it stays within kSettledRad of the target: what the loop holds after the table is at rest.
  // Exact transitions over whole input intervals: a few matrix exponentials, then one per tick
  // of the tail (none when the last dwell has already settled it).
  SmoothingFilter filter(kTwoPi * spec.filter_cutoff_hz, spec.initial_position_rad);
  double now = 0.0;
  for (const InputEvent& e : input_events(spec)) {
    filter.advance(e.time_s - now);
    now = std::max(now, e.time_s);
    filter.set_input_sinusoid(e.amplitude_rad_s2, e.omega_rad_s);
  }
  const double snap_s = 1e-9 * period_s;
  while (static_cast<double>(last) * period_s < now - snap_s) ++last;  // a last pulse ending after a tick
  filter.advance(static_cast<double>(last) * period_s - now);
  const double target = final_position_rad(spec);
  if (filter.settled_at(target, kSettledRad)) return last + 1;
  // The first tick that has settled, found in O(log n) transitions: the exact transition takes
  // any step, and once settled the filter stays so. Sixty time constants bound the search (t·e^{−t}
  // is 5e-25 there): a position that rounding keeps further off than kSettledRad ends there.
  const double cap_ticks = std::ceil(60.0 / (kTwoPi * spec.filter_cutoff_hz * period_s));
  auto settled_after = [&](std::size_t ticks) {
    SmoothingFilter f = filter;
    f.advance(static_cast<double>(ticks) * period_s);
    return f.settled_at(target, kSettledRad);
  };
  std::size_t hi = 1;
  while (static_cast<double>(hi) < cap_ticks && !settled_after(hi)) hi *= 2;
  if (static_cast<double>(hi) >= cap_ticks) hi = static_cast<std::size_t>(cap_ticks);
  std::size_t lo = hi / 2;  // not settled after lo ticks (or lo = 0, checked above)
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (settled_after(mid) ? hi : lo) = mid;
  }
  return last + hi + 1;
}

namespace {

// The samples at the start of each of `intervals` ticks, eq. 24 at that instant, with the
// interval means: the smoothed sine-pulse moves, through the exact filter.
std::vector<TrajectorySample> filtered_states(const TrajectorySpec& spec, const PendulumParams& model, double period_s,
                                              std::size_t intervals) {
  std::vector<TrajectorySample> states;
  states.reserve(intervals);
  const std::vector<InputEvent> events = input_events(spec);
  // Events closer to a tick than this are taken as on it (guards 0.25/0.001 ≠ 250 in floating point).
  const double snap_s = 1e-9 * period_s;

  SmoothingFilter filter(kTwoPi * spec.filter_cutoff_hz, spec.initial_position_rad);
  auto feedforward_nm = [&] {
    return inverse_dynamics_nm(model, filter.position_rad(), filter.velocity_rad_s(), filter.acceleration_rad_s2());
  };
  // The filter integrates θ̈ and θ̇ exactly, so over an interval only ∫sin θ dt needs quadrature:
  // Simpson's rule per piece (one sinusoid of input each), error ~h⁵·max|d⁴ sin θ/dt⁴|/2880,
  // below 1e-13 N·m at 1 ms on the paper's moves.
  double sin_integral_s = 0.0;
  auto advance = [&](double h_s) {
    if (h_s <= 0.0) return;
    const double s0 = std::sin(filter.position_rad());
    filter.advance(h_s / 2.0);
    const double sm = std::sin(filter.position_rad());
    filter.advance(h_s / 2.0);
    sin_integral_s += h_s / 6.0 * (s0 + 4.0 * sm + std::sin(filter.position_rad()));
  };
  std::size_t next = 0;
  for (std::size_t k = 0; k < intervals; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const double pos = filter.position_rad(), vel = filter.velocity_rad_s(), acc = filter.acceleration_rad_s2();
    states.push_back({pos, vel, acc, feedforward_nm(), pos, vel});
    // Advance to the next tick, stopping at every input change inside the interval.
    const double t_next = static_cast<double>(k + 1) * period_s;
    double now = t;
    bool split = false;
    sin_integral_s = 0.0;
    while (next < events.size() && events[next].time_s < t_next - snap_s) {
      advance(std::max(0.0, events[next].time_s - now));
      now = std::max(now, events[next].time_s);
      filter.set_input_sinusoid(events[next].amplitude_rad_s2, events[next].omega_rad_s);
      ++next;
      split = true;
    }
    // The common case advances by exactly one period, so the filter reuses one transition matrix.
    advance(split ? t_next - now : period_s);
    states.back().interval = {(filter.velocity_rad_s() - vel) / period_s, (filter.position_rad() - pos) / period_s,
                              sin_integral_s / period_s};
  }
  return states;
}

// The same for a waypoint path: the quintic spline, exact at every instant; ⟨sin θ⟩ by
// Simpson's rule, as the filter's.
std::vector<TrajectorySample> spline_states(const TrajectorySpec& spec, const PendulumParams& model, double period_s,
                                            std::size_t intervals) {
  std::vector<TrajectorySample> states;
  states.reserve(intervals);
  std::size_t segment = 0;
  JointMotion now = spline_at(spec.knots, 0.0, segment);
  for (std::size_t k = 0; k < intervals; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const JointMotion mid = spline_at(spec.knots, t + period_s / 2.0, segment);
    const JointMotion next = spline_at(spec.knots, static_cast<double>(k + 1) * period_s, segment);
    states.push_back(
        {now.position_rad, now.velocity_rad_s, now.acceleration_rad_s2,
         inverse_dynamics_nm(model, now.position_rad, now.velocity_rad_s, now.acceleration_rad_s2), now.position_rad,
         now.velocity_rad_s,
         IntervalMean{
             (next.velocity_rad_s - now.velocity_rad_s) / period_s, (next.position_rad - now.position_rad) / period_s,
             (std::sin(now.position_rad) + 4.0 * std::sin(mid.position_rad) + std::sin(next.position_rad)) / 6.0}});
    now = next;
  }
  return states;
}

}  // namespace

TrajectoryTable::TrajectoryTable(const TrajectorySpec& spec, const PendulumParams& model, double period_s,
                                 HoldCompensation compensation)
    : period_s_(period_s), max_excursion_rad_(spec.max_excursion_rad()) {
  const std::size_t ticks = trajectory_ticks(spec, period_s);
  const std::size_t delay = compensation.enabled ? static_cast<std::size_t>(compensation.delay_ticks) : 0;
  // With compensation the last samples look d ticks ahead, past the end (where the move holds).
  const std::size_t intervals = ticks + delay;
  std::vector<TrajectorySample> states = spec.knots.empty() ? filtered_states(spec, model, period_s, intervals)
                                                            : spline_states(spec, model, period_s, intervals);

  if (!compensation.enabled) {
    samples_ = std::move(states);
  } else {
    samples_.reserve(ticks);
    for (std::size_t k = 0; k < ticks; ++k) {
      TrajectorySample s = states[k];
      s.feedforward_nm = mean_feedforward_nm(model, states[k + delay].interval);
      s.reference_position_rad = states[k + delay].position_rad;
      s.reference_velocity_rad_s = states[k + delay].velocity_rad_s;
      samples_.push_back(s);
    }
  }
  // The sample held after the end (at()): the target at rest, within kSettledRad of the filter's
  // last one, and the model's static torque there — a hold has no inertia or damping term.
  const double target = final_position_rad(spec);
  samples_.back() = {target,
                     0.0,
                     0.0,
                     inverse_dynamics_nm(model, target, 0.0, 0.0),
                     target,
                     0.0,
                     IntervalMean{0.0, 0.0, std::sin(target)}};
}

double TrajectoryTable::peak_feedforward_nm() const noexcept {
  double peak = 0.0;
  for (const TrajectorySample& s : samples_) peak = std::max(peak, std::abs(s.feedforward_nm));
  return peak;
}

}  // namespace jointd
