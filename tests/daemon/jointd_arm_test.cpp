// jointd with an arm model (`arm:`): the two-link arm on the in-process coupled plant gives the
// numbers jointsim gives for it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

TEST(JointdArm, TwoLinkOnTheCoupledPlantMatchesJointsimsCombinedRunPerJoint) {
  const std::string summary = "/tmp/jointd-two-link-" + std::to_string(::getpid()) + ".json";
  test::ChildProcess jointd(JOINTD_EXE, {"--config", "config/two-link-sim.yaml", "--summary-json", summary});
  ASSERT_EQ(jointd.wait(), 0) << jointd.err();

  test::ChildProcess jointsim(JOINTSIM_EXE, {"--config", "config/two-link.yaml", "--format", "json"});
  ASSERT_EQ(jointsim.wait(), 0) << jointsim.err();
  const nlohmann::json offline = nlohmann::json::parse(jointsim.out());
  nlohmann::json combined;
  for (const nlohmann::json& r : offline["runs"])
    if (r["scenario"] == "two-link" && r["controller"] == "combined") combined = r;
  ASSERT_FALSE(combined.is_null()) << jointsim.out();

  std::ifstream f(summary);
  const nlohmann::json s = nlohmann::json::parse(f);
  EXPECT_EQ(s["cycles"].get<std::size_t>(), 3001u);
  EXPECT_EQ(combined["samples"].get<std::size_t>(), 3001u);
  ASSERT_EQ(s["joints"].size(), 2u);
  ASSERT_EQ(combined["joints"].size(), 2u);
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_NEAR(s["joints"][j]["e_max_rad"].get<double>(), combined["joints"][j]["e_max_rad"].get<double>(), 1e-12)
        << s["joints"][j]["name"];
  std::remove(summary.c_str());
}

}  // namespace
}  // namespace jointd
