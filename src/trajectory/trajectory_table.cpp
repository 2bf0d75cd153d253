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

TrajectoryTable::TrajectoryTable(const TrajectorySpec& spec, const PendulumParams& model, double period_s)
    : period_s_(period_s), max_excursion_rad_(spec.max_excursion_rad()) {
  const std::size_t ticks = trajectory_ticks(spec, period_s);
  samples_.reserve(ticks);
  const std::vector<InputEvent> events = input_events(spec);
  // Events closer to a tick than this are taken as on it (guards 0.25/0.001 ≠ 250 in floating point).
  const double snap_s = 1e-9 * period_s;

  SmoothingFilter filter(kTwoPi * spec.filter_cutoff_hz, spec.initial_position_rad);
  std::size_t next = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const double pos = filter.position_rad(), vel = filter.velocity_rad_s(), acc = filter.acceleration_rad_s2();
    samples_.push_back({pos, vel, acc, inverse_dynamics_nm(model, pos, vel, acc)});
    // Advance to the next tick, stopping at every input change inside the interval.
    const double t_next = static_cast<double>(k + 1) * period_s;
    double now = t;
    bool split = false;
    while (next < events.size() && events[next].time_s < t_next - snap_s) {
      filter.advance(std::max(0.0, events[next].time_s - now));
      now = std::max(now, events[next].time_s);
      filter.set_input_sinusoid(events[next].amplitude_rad_s2, events[next].omega_rad_s);
      ++next;
      split = true;
    }
    // The common case advances by exactly one period, so the filter reuses one transition matrix.
    filter.advance(split ? t_next - now : period_s);
  }
}

}  // namespace jointd
