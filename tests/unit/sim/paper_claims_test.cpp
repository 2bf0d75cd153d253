// The paper's claims, checked on our simulator with config/paper.yaml as committed.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "config/simulation_config.hpp"
#include "sim/simulator.hpp"

namespace jointd {
namespace {

class PaperClaims : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const SimRun& run : load_simulation_config("config/paper.yaml"))
      e_max_[run.scenario][run.controller] = simulate(run, false).joints[0].metrics.e_max_rad();
  }
  static double e_max(const std::string& scenario, ControllerMode mode) { return e_max_.at(scenario).at(mode); }
  static inline std::map<std::string, std::map<ControllerMode, double>> e_max_;
};

const char* kTables[] = {"table-1", "table-2", "table-3", "table-4"};

TEST_F(PaperClaims, FeedbackAloneIsWorstAndCombinedIsBest) {
  for (const char* t : kTables) {
    EXPECT_GT(e_max(t, ControllerMode::feedback), e_max(t, ControllerMode::feedforward)) << t;
    EXPECT_GT(e_max(t, ControllerMode::feedforward), e_max(t, ControllerMode::combined)) << t;
  }
}

TEST_F(PaperClaims, FeedbackGetsWorseWhenFasterOrPerturbed) {
  EXPECT_GT(e_max("table-3", ControllerMode::feedback), e_max("table-1", ControllerMode::feedback));
  EXPECT_GT(e_max("table-4", ControllerMode::feedback), e_max("table-2", ControllerMode::feedback));
  EXPECT_GT(e_max("table-2", ControllerMode::feedback), e_max("table-1", ControllerMode::feedback));
  EXPECT_GT(e_max("table-4", ControllerMode::feedback), e_max("table-3", ControllerMode::feedback));
}

TEST_F(PaperClaims, FeedbackRowsMatchThePapersEmaxToThreeFigures) {
  // Tables I–IV, feedback row. Ours at 1 kHz sits 0.2–0.5 % above (see docs/paper-reproduction.md).
  const std::map<std::string, double> paper{
      {"table-1", 0.188}, {"table-2", 0.213}, {"table-3", 0.320}, {"table-4", 0.358}};
  for (const auto& [t, value] : paper) EXPECT_NEAR(e_max(t, ControllerMode::feedback), value, 0.005 * value) << t;
}

TEST_F(PaperClaims, FeedforwardUnderTrueInertiaErrorIsFarWorseThanThePaperReports) {
  // The paper's Table II/IV feedforward rows (2.0e-3, 1.9e-3 rad) are what a matched model gives;
  // with the plant's I = 1.2 against the model's 1.0 the feedforward alone is ~60× worse.
  EXPECT_GT(e_max("table-2", ControllerMode::feedforward), 50 * 2.0e-3);
  EXPECT_GT(e_max("table-4", ControllerMode::feedforward), 50 * 1.9e-3);
  EXPECT_LT(e_max("table-2-model-follows", ControllerMode::feedforward), 2.0e-3);
  EXPECT_LT(e_max("table-4-model-follows", ControllerMode::feedforward), 2.1e-3);
}

}  // namespace
}  // namespace jointd
