#pragma once
// Reading the `adaptation` and `learning` blocks of a jointsim scenario or of jointd's config
// (docs/config.md). Start-up only; throws ConfigError.

#include <vector>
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

/// `map`'s `adaptation:` and `learning:` blocks (a scenario, or jointd's top level), each optional,
/// with the checks they share: every joint's model (`models`, in joint order) within the
/// adaptation's bounds, and not both enabled.
void read_adaptation_and_learning(YamlMap& map, const std::vector<PendulumParams>& models, double control_period_s,
                                  AdaptationSettings& adaptation, LearningSettings& learning);

/// The refusal of adaptation or learning with controller feedback, which has no feedforward.
inline constexpr const char* kAdaptationNeedsFeedforward =
    "adaptation and learning act on the feedforward: feedback alone has none";

}  // namespace jointd
