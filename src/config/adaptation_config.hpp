#pragma once
// Reading the `adaptation` and `learning` blocks of a scenario (docs/config.md). Start-up only;
// throws ConfigError.

#include "config/yaml_reader.hpp"
#include "control/adaptive_feedforward.hpp"
#include "control/iterative_learning.hpp"

namespace jointd {

/// {enabled, forgetting_factor, window_ticks, initial_covariance, max_covariance_trace,
///  lower_bounds, upper_bounds (pendulum maps), max_prediction_error_nm, prediction_error_window_ticks}
AdaptationSettings read_adaptation(YamlMap map);
/// {repetitions, learning_gain, q_filter_cutoff_hz, max_correction_nm}; control_period_s bounds the cut-off.
LearningSettings read_learning(YamlMap map, double control_period_s);
/// Whether the model lies within the adaptation's bounds (it is the estimator's start).
bool within_bounds(const AdaptationSettings& settings, const PendulumParams& model);

}  // namespace jointd
