#include "config/adaptation_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/simulation_config.hpp"
#include "support/config_error_of.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

std::string scenario(const std::string& controllers, const std::string& extra) {
  return "scenarios:\n  - name: s\n    controllers: " + controllers + "\n    delay_ticks: 1\n" + extra +
         "    joints: [{plant: {inertia_kgm2: 1.2, damping_nms: 1, gravity_torque_nm: 1},"
         " model: {inertia_kgm2: 1.0, damping_nms: 1, gravity_torque_nm: 1},"
         " gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}, trajectory: {moves: [{target_rad: 1, duration_s: 0.5}]}}]\n";
}

std::string load_error(const std::string& yaml) {
  const test::TempFile file("adaptation.yaml", yaml);
  return test::config_error_of([&] { load_simulation_config(file.path()); });
}

TEST(AdaptationConfig, OffByDefaultAndReadWhenGiven) {
  const test::TempFile plain("plain.yaml", scenario("[combined]", ""));
  const SimRun off = load_simulation_config(plain.path()).at(0);
  EXPECT_FALSE(off.adaptation.enabled);
  EXPECT_FALSE(off.learning.enabled());

  const test::TempFile on("on.yaml",
                          scenario("[combined]",
                                   "    adaptation: {enabled: true, forgetting_factor: 0.99, window_ticks: 5,"
                                   " upper_bounds: {inertia_kgm2: 2, damping_nms: 2, gravity_torque_nm: 2}}\n"));
  const SimRun a = load_simulation_config(on.path()).at(0);
  EXPECT_TRUE(a.adaptation.enabled);
  EXPECT_DOUBLE_EQ(a.adaptation.forgetting_factor, 0.99);
  EXPECT_EQ(a.adaptation.window_ticks, 5);
  EXPECT_DOUBLE_EQ(a.adaptation.max_params.inertia_kgm2, 2.0);

  const test::TempFile learn("learn.yaml",
                             scenario("[combined]", "    learning: {repetitions: 3, learning_gain: 0.5}\n"));
  const SimRun l = load_simulation_config(learn.path()).at(0);
  EXPECT_EQ(l.learning.repetitions, 3);
  EXPECT_DOUBLE_EQ(l.learning.learning_gain, 0.5);
}

TEST(AdaptationConfig, InconsistentSettingsAreRejectedWithTheirKey) {
  EXPECT_THAT(load_error(scenario("[combined]",
                                  "    adaptation: {enabled: true, upper_bounds: "
                                  "{inertia_kgm2: 0.9, damping_nms: 2, gravity_torque_nm: 2}}\n")),
              ::testing::HasSubstr("joints[0].model must lie within the adaptation's bounds"));
  EXPECT_THAT(load_error(scenario("[combined]", "    adaptation: {enabled: true}\n    learning: {repetitions: 3}\n")),
              ::testing::HasSubstr("adaptation and learning are exclusive"));
  EXPECT_THAT(load_error(scenario("[feedback, combined]", "    learning: {repetitions: 3}\n")),
              ::testing::HasSubstr("feedback alone has none"));
  EXPECT_THAT(load_error(scenario("[combined]", "    learning: {repetitions: 3, learning_gain: 2.5}\n")),
              ::testing::HasSubstr("learning.learning_gain"));
  EXPECT_THAT(load_error(scenario("[combined]", "    adaptation: {enabled: true, window_tick: 5}\n")),
              ::testing::HasSubstr("unknown key 'window_tick'"));
}

}  // namespace
}  // namespace jointd
