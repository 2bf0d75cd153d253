// The loop's feedback budget on CAN from the drive latency measured while enabling.
#include "daemon/feedback_budget.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace jointd {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

BudgetRule at_1khz() {
  BudgetRule r;
  r.period = 1ms;
  return r;
}

TEST(FeedbackBudget, DerivedIsOneAndAHalfTimesTheLargestMeasuredLatencyPlusAFixedPart) {
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 200us}, {"bus can0, node 2", 300us}};
  const FeedbackBudget b = fix_feedback_budget(at_1khz(), m);
  EXPECT_EQ(b.budget, 550us);  // 1.5 × 300 µs + 100 µs
  EXPECT_THAT(b.how, HasSubstr("node 2 up to 0.300 ms"));
  EXPECT_FALSE(b.warning);
}

TEST(FeedbackBudget, DerivedIsBoundedByThreeQuartersOfThePeriod) {
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 600us}};
  const FeedbackBudget b = fix_feedback_budget(at_1khz(), m);
  EXPECT_EQ(b.budget, 750us);  // not 1.0 ms
  EXPECT_THAT(b.how, HasSubstr("bounded"));
}

TEST(FeedbackBudget, ConfiguredIsUsedWhateverWasMeasured) {
  BudgetRule r = at_1khz();
  r.configured = 400us;
  r.configured_by = "can.feedback_budget_s";
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 500us}};
  const FeedbackBudget b = fix_feedback_budget(r, m);
  EXPECT_EQ(b.budget, 400us);
  EXPECT_EQ(b.how, "from can.feedback_budget_s");
}

TEST(FeedbackBudget, ADerivedBudgetIsNeverBelowTheAssumedLatencysOne) {
  BudgetRule r = at_1khz();
  r.floor = 440us;
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 100us}};
  const FeedbackBudget b = fix_feedback_budget(r, m);
  EXPECT_EQ(b.budget, 440us);  // not 250 µs
  EXPECT_THAT(b.how, HasSubstr("raised"));
}

TEST(FeedbackBudget, ALatencyThatCannotFitThePeriodRefusesStartUpNamingTheDriveAndTheFigure) {
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 100us}, {"bus can1, node 4", 800us}};
  try {
    fix_feedback_budget(at_1khz(), m);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bus can1, node 4 answers SYNC in up to 0.800 ms"));
    EXPECT_THAT(e.what(), HasSubstr("0.750 ms"));
    EXPECT_THAT(e.what(), HasSubstr("allowed: a longer control_period_s"));
  }
  // A configured budget is the user's: the latency report names the slow drive.
  BudgetRule r = at_1khz();
  r.configured = 200ms;
  EXPECT_EQ(fix_feedback_budget(r, m).budget, 200ms);
}

TEST(FeedbackBudget, OnVirtualBusesALatencyThatCannotFitIsAWarning) {
  BudgetRule r = at_1khz();
  r.virtual_buses = true;
  const std::vector<MeasuredLatency> m{{"bus vcan0, node 1", 900us}};
  const FeedbackBudget b = fix_feedback_budget(r, m);
  EXPECT_EQ(b.budget, 750us);
  ASSERT_TRUE(b.warning);
  EXPECT_THAT(*b.warning, HasSubstr("0.900 ms"));
  EXPECT_THAT(*b.warning, HasSubstr("not enforced"));
}

TEST(FeedbackBudget, NothingMeasuredIsThreeQuartersOfThePeriod) {
  const std::vector<MeasuredLatency> m{{"bus can0, node 1", 0ns}};
  EXPECT_EQ(fix_feedback_budget(at_1khz(), m).budget, 750us);
}

}  // namespace
}  // namespace jointd
