#include "trajectory/trajectory_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "trajectory/sine_pulse.hpp"
#include "trajectory/smoothing_filter.hpp"

namespace jointd {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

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

}  // namespace

TrajectorySpec resume_from(const TrajectorySpec& spec, double elapsed_s, double position_rad) {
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
  double t = 0.0;
  for (const MoveSpec& m : moves) t += m.start_delay_s + m.duration_s + m.dwell_s;
  return t;
}

double TrajectorySpec::max_excursion_rad() const noexcept {
  double e = 0.0;
  for (const MoveSpec& m : moves) e = std::max(e, std::abs(m.target_rad - initial_position_rad));
  return e;
}

std::size_t trajectory_ticks(const TrajectorySpec& spec, double period_s) noexcept {
  return static_cast<std::size_t>(std::llround(spec.total_duration_s() / period_s)) + 1;
}

TrajectoryTable::TrajectoryTable(const TrajectorySpec& spec, const PendulumParams& model, double period_s,
                                 HoldCompensation compensation)
    : period_s_(period_s), max_excursion_rad_(spec.max_excursion_rad()) {
  const std::size_t ticks = trajectory_ticks(spec, period_s);
  const std::size_t delay = compensation.enabled ? static_cast<std::size_t>(compensation.delay_ticks) : 0;
  // With compensation the last samples look d ticks ahead, past the end (where the move holds).
  const std::size_t intervals = ticks + delay;
  std::vector<TrajectorySample> states;  // at the start of each interval, eq. 24 at that instant
  std::vector<double> average_nm;        // eq. 24 averaged over each interval (compensation only)
  states.reserve(intervals);
  if (compensation.enabled) average_nm.reserve(intervals);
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
    if (!compensation.enabled) return filter.advance(h_s);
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
    if (compensation.enabled)
      average_nm.push_back(mean_inverse_dynamics_nm(model, filter.position_rad() - pos, filter.velocity_rad_s() - vel,
                                                    sin_integral_s / period_s, period_s));
  }

  if (!compensation.enabled) {
    samples_ = std::move(states);
    return;
  }
  samples_.reserve(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    TrajectorySample s = states[k];
    s.feedforward_nm = average_nm[k + delay];
    s.reference_position_rad = states[k + delay].position_rad;
    s.reference_velocity_rad_s = states[k + delay].velocity_rad_s;
    samples_.push_back(s);
  }
}

double TrajectoryTable::peak_feedforward_nm() const noexcept {
  double peak = 0.0;
  for (const TrajectorySample& s : samples_) peak = std::max(peak, std::abs(s.feedforward_nm));
  return peak;
}

}  // namespace jointd
