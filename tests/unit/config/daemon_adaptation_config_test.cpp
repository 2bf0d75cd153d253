// jointd's `adaptation:` and `learning:`: the same keys, reader and checks as
// jointsim's scenarios, into DaemonConfig and on to the offline run of the same file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/daemon_config.hpp"
#include "config/simulation_config.hpp"
#include "support/daemon_config_text.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

std::string daemon(const std::string& controller, const std::string& extra, bool service = false) {
  return "controller: " + controller + "\ncontrol_period_s: 0.001\nbackend: sim\nsim: {delay_ticks: 1}\n" +
         (service ? "mode: service\n" : "") + extra +
         "joints:\n"
         "  - plant: {inertia_kgm2: 1.2, damping_nms: 1, gravity_torque_nm: 1}\n"
         "    model: {inertia_kgm2: 1.0, damping_nms: 1, gravity_torque_nm: 1}\n"
         "    gains: {kp_nm_per_rad: 10, kd_nms_per_rad: 10}\n" +
         (service ? "" : "    trajectory: {moves: [{target_rad: 1, duration_s: 0.5}]}\n");
}

DaemonConfig load(const std::string& text) { return test::load_daemon_text(text, "adaptive.yaml"); }
std::string error_of(const std::string& text) { return test::daemon_config_error_of(text, "adaptive.yaml"); }

TEST(DaemonAdaptationConfig, OffByDefault) {
  const DaemonConfig c = load(daemon("combined", ""));
  EXPECT_FALSE(c.adaptation.enabled);
  EXPECT_FALSE(c.learning.enabled());
}

TEST(DaemonAdaptationConfig, ReadAndPassedToTheOfflineRun) {
  const DaemonConfig c = load(daemon("combined",
                                     "adaptation: {enabled: true, forgetting_factor: 0.99, window_ticks: 5,"
                                     " upper_bounds: {inertia_kgm2: 2, damping_nms: 2, gravity_torque_nm: 2}}\n"));
  EXPECT_TRUE(c.adaptation.enabled);
  EXPECT_DOUBLE_EQ(c.adaptation.forgetting_factor, 0.99);
  EXPECT_EQ(c.adaptation.window_ticks, 5);
  EXPECT_DOUBLE_EQ(c.adaptation.max_params.inertia_kgm2, 2.0);
  const SimRun run = to_sim_run(c);
  EXPECT_TRUE(run.adaptation.enabled);
  EXPECT_EQ(run.adaptation.window_ticks, 5);
  // The delay the adaptation looks through is the backend's command delay, in jointd and jointsim.
  EXPECT_EQ(c.command_delay_ticks(), 1);  // sim.delay_ticks
  EXPECT_EQ(run.delay_ticks, c.command_delay_ticks());
  EXPECT_EQ(run_ticks(run), c.total_ticks());

  // Learning: service mode's (docs/operating.md).
  const DaemonConfig l = load(daemon("feedforward", "learning: {repetitions: 3, learning_gain: 0.5}\n", true));
  EXPECT_EQ(l.learning.repetitions, 3);
  EXPECT_DOUBLE_EQ(l.learning.learning_gain, 0.5);
}

TEST(DaemonAdaptationConfig, LearningInAOneshotRunIsAConfigErrorAtItsKey) {
  // A oneshot run moves once: it cannot bring the arm back to rest at the move's start for the
  // next repetition, so --check-config refuses it, not jointd after start-up.
  EXPECT_THAT(error_of(daemon("feedforward", "learning: {repetitions: 3}\n")),
              HasSubstr("adaptive.yaml:5:1: learning: only for mode: service, where every run of a named "
                        "trajectory of service.trajectories is a repetition (docs/operating.md); a oneshot run"));
}

TEST(DaemonAdaptationConfig, TheChecksAreJointsimsWithTheirKeys) {
  EXPECT_THAT(error_of(daemon("combined",
                              "adaptation: {enabled: true, upper_bounds: "
                              "{inertia_kgm2: 0.9, damping_nms: 2, gravity_torque_nm: 2}}\n")),
              HasSubstr("adaptive.yaml:5:1: adaptation: joints[0].model must lie within the adaptation's bounds"));
  EXPECT_THAT(error_of(daemon("combined", "adaptation: {enabled: true}\nlearning: {repetitions: 3}\n")),
              HasSubstr("adaptive.yaml:6:1: learning: adaptation and learning are exclusive: enable one of them"));
  EXPECT_THAT(error_of(daemon("feedback", "learning: {repetitions: 3}\n")),
              HasSubstr("adaptive.yaml:5:1: learning: with controller feedback: adaptation and learning act on the "
                        "feedforward: feedback alone has none"));
  EXPECT_THAT(error_of(daemon("feedback", "adaptation: {enabled: true}\n")),
              HasSubstr("adaptive.yaml:5:1: adaptation: with controller feedback:"));
  EXPECT_THAT(error_of(daemon("combined", "adaptation: {enabled: true, window_tick: 5}\n")),
              HasSubstr("adaptation.window_tick: unknown key 'window_tick'"));
  EXPECT_THAT(error_of(daemon("combined", "learning: {repetitions: 3, learning_gain: 2.5}\n")),
              HasSubstr("learning.learning_gain: value '2.5' is out of range"));
}

TEST(DaemonAdaptationConfig, AnAdaptationSwitchedOffMayStayInTheFileWithFeedback) {
  EXPECT_FALSE(load(daemon("feedback", "adaptation: {enabled: false}\n")).adaptation.enabled);
}

}  // namespace
}  // namespace jointd
