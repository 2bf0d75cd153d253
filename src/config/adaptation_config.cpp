#include "config/adaptation_config.hpp"

#include "config/joint_config.hpp"

namespace jointd {

AdaptationSettings read_adaptation(YamlMap map) {
  AdaptationSettings a;
  a.enabled = map.boolean_or("enabled", false);
  a.forgetting_factor = map.number_or("forgetting_factor", a.forgetting_factor, {0.9, 1.0});
  a.window_ticks =
      static_cast<int>(map.integer_or("window_ticks", a.window_ticks, 1, AdaptationSettings::kMaxWindowTicks));
  a.initial_covariance = map.number_or("initial_covariance", a.initial_covariance, {0.0, 1e6, true, false});
  a.max_covariance_trace = map.number_or("max_covariance_trace", a.max_covariance_trace, {0.0, 1e9, true, false});
  if (map.has("lower_bounds")) a.min_params = read_pendulum(map.map("lower_bounds"));
  if (map.has("upper_bounds")) a.max_params = read_pendulum(map.map("upper_bounds"));
  if (a.min_params.inertia_kgm2 > a.max_params.inertia_kgm2 || a.min_params.damping_nms > a.max_params.damping_nms ||
      a.min_params.gravity_torque_nm > a.max_params.gravity_torque_nm)
    map.fail("upper_bounds", "every upper bound must be at least its lower bound");
  a.max_prediction_error_nm = map.number_or("max_prediction_error_nm", a.max_prediction_error_nm, Range::positive());
  a.prediction_error_window_ticks =
      static_cast<int>(map.integer_or("prediction_error_window_ticks", a.prediction_error_window_ticks, 1, 1000000));
  map.finish();
  return a;
}

LearningSettings read_learning(YamlMap map, double control_period_s) {
  LearningSettings l;
  l.repetitions = static_cast<int>(map.integer("repetitions", 0, 1000));
  l.learning_gain = map.number_or("learning_gain", l.learning_gain, {0.0, 2.0, true, true});
  l.q_filter_cutoff_hz =
      map.number_or("q_filter_cutoff_hz", l.q_filter_cutoff_hz, {0.0, 0.5 / control_period_s, true, true});
  l.max_correction_nm = map.number_or("max_correction_nm", l.max_correction_nm, Range::positive());
  map.finish();
  return l;
}

bool within_bounds(const AdaptationSettings& s, const PendulumParams& m) {
  auto in = [](double v, double lo, double hi) { return lo <= v && v <= hi; };
  return in(m.inertia_kgm2, s.min_params.inertia_kgm2, s.max_params.inertia_kgm2) &&
         in(m.damping_nms, s.min_params.damping_nms, s.max_params.damping_nms) &&
         in(m.gravity_torque_nm, s.min_params.gravity_torque_nm, s.max_params.gravity_torque_nm);
}

void read_adaptation_and_learning(YamlMap& map, const std::vector<PendulumParams>& models, double control_period_s,
                                  AdaptationSettings& adaptation, LearningSettings& learning) {
  if (map.has("adaptation")) {
    adaptation = read_adaptation(map.map("adaptation"));
    for (std::size_t i = 0; i < models.size(); ++i)
      if (adaptation.enabled && !within_bounds(adaptation, models[i]))
        map.fail("adaptation", "joints[" + std::to_string(i) + "].model must lie within the adaptation's bounds");
  }
  if (map.has("learning")) learning = read_learning(map.map("learning"), control_period_s);
  if (adaptation.enabled && learning.enabled())
    map.fail("learning", "adaptation and learning are exclusive: enable one of them");
}

}  // namespace jointd
