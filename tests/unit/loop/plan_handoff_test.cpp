// The plan hand-off between the service handler and the RT loop (loop/plan_handoff.hpp), driven
// step by step on one thread: every interleaving of the offerer's two steps (reclaim, publish)
// with the taker's take() is a sequence of calls, so no timing is involved. Each plan counts its
// live instances: a leak or a double free shows in the count.
#include "loop/plan_handoff.hpp"

#include <gtest/gtest.h>

namespace jointd {
namespace {

struct Counted {
  explicit Counted(int i) : id(i) { ++live; }
  ~Counted() { --live; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;
  int id;
  static inline int live = 0;
};

std::unique_ptr<Counted> plan(int id) { return std::make_unique<Counted>(id); }

class PlanHandoffTest : public ::testing::Test {
 protected:
  void SetUp() override { Counted::live = 0; }
  void TearDown() override { EXPECT_EQ(Counted::live, 0) << "a plan outlived the hand-off"; }
};

TEST_F(PlanHandoffTest, RefusesASecondOfferUntilTheFirstIsTaken) {
  PlanHandoff<Counted> h;
  std::unique_ptr<Counted> a = plan(1), b = plan(2);
  EXPECT_TRUE(h.offer(a));
  EXPECT_FALSE(a);
  EXPECT_FALSE(h.offer(b));
  ASSERT_TRUE(b);  // still the caller's
  EXPECT_TRUE(h.take());
  EXPECT_EQ(h.active()->id, 1);
  EXPECT_TRUE(h.offer(b));
  EXPECT_FALSE(h.take() && h.take());  // one plan offered, one taken
  EXPECT_EQ(h.active()->id, 2);
}

// The interleaving that leaked with the old single retired_ slot: an offer
// made while another is pending, with the taker taking between the offer's two steps, then
// taking the new plan too — the slot held the first retired plan and was overwritten.
TEST_F(PlanHandoffTest, AnOfferWhileAnotherIsPendingWithATakeBetweenItsStepsLeaksNothing) {
  PlanHandoff<Counted> h;
  std::unique_ptr<Counted> x = plan(0), a = plan(1), b = plan(2);
  ASSERT_TRUE(h.offer(x));
  ASSERT_TRUE(h.take());       // x active
  ASSERT_TRUE(h.offer(a));     // a pending
  EXPECT_EQ(h.reclaim(), 0u);  // offer(b), step 1: nothing retired yet
  ASSERT_TRUE(h.take());       // a active, x retired
  ASSERT_TRUE(h.publish(b));   // offer(b), step 2: the slot is empty now
  ASSERT_TRUE(h.take());       // b active, a retired: x must still be there
  EXPECT_EQ(Counted::live, 3);
  EXPECT_EQ(h.reclaim(), 2u);  // the next offer frees both
  EXPECT_EQ(Counted::live, 1);
  EXPECT_EQ(h.active()->id, 2);
}

TEST_F(PlanHandoffTest, AFullRetiredRingMakesTheTakeWaitInsteadOfOverwriting) {
  PlanHandoff<Counted> h(1, 1);  // a retired ring smaller than the offerer's reclaims keep free
  std::unique_ptr<Counted> p0 = plan(0), p1 = plan(1), p2 = plan(2);
  ASSERT_TRUE(h.offer(p0));
  ASSERT_TRUE(h.take());
  ASSERT_TRUE(h.publish(p1));
  ASSERT_TRUE(h.take());       // p0 retired: the ring is full
  ASSERT_TRUE(h.publish(p2));  // offered without a reclaim
  EXPECT_FALSE(h.take());      // nowhere to retire p1: p2 waits, nothing is lost
  EXPECT_EQ(h.active()->id, 1);
  EXPECT_EQ(Counted::live, 3);
  EXPECT_EQ(h.reclaim(), 1u);
  EXPECT_TRUE(h.take());
  EXPECT_EQ(h.active()->id, 2);
}

TEST_F(PlanHandoffTest, OfferedPlansQueueAndAreTakenOldestFirst) {
  PlanHandoff<Counted> h(3);
  std::unique_ptr<Counted> p1 = plan(1), p2 = plan(2), p3 = plan(3), p4 = plan(4);
  ASSERT_TRUE(h.offer(p1));
  ASSERT_TRUE(h.offer(p2));
  ASSERT_TRUE(h.offer(p3));
  EXPECT_FALSE(h.offer(p4));  // three queued: full
  ASSERT_TRUE(p4);
  for (int id = 1; id <= 3; ++id) {
    ASSERT_TRUE(h.take());
    EXPECT_EQ(h.active()->id, id);
  }
  EXPECT_FALSE(h.take());
  EXPECT_TRUE(h.offer(p4));
}

TEST_F(PlanHandoffTest, DroppingRetiresTheQueuedPlansWhileThePredicateHolds) {
  PlanHandoff<Counted> h(4);
  std::unique_ptr<Counted> p1 = plan(1), p2 = plan(2), p3 = plan(3), p5 = plan(5);
  ASSERT_TRUE(h.offer(p1));
  ASSERT_TRUE(h.take());
  ASSERT_TRUE(h.offer(p2));
  ASSERT_TRUE(h.offer(p3));
  ASSERT_TRUE(h.offer(p5));
  h.drop_offered_while([](const Counted& c) { return c.id < 4; });  // a stop with id 4
  EXPECT_EQ(h.active()->id, 1);                                     // the active plan is the taker's to replace
  EXPECT_EQ(Counted::live, 4);                                      // retired, not freed: that is the offerer's
  EXPECT_EQ(h.reclaim(), 2u);
  ASSERT_TRUE(h.take());
  EXPECT_EQ(h.active()->id, 5);
  EXPECT_FALSE(h.take());
}

// The bound of plan_handoff.hpp: with queue_capacity + 3 retired slots, whatever the taker does
// between and after the offerer's two steps (reclaim, publish), take() never finds the retired
// ring full and drop_offered_while() never leaves a plan behind. Every pattern of taker actions
// over five offers is tried: 0 nothing, 1 take, 2 take twice, 3 drop every queued plan.
TEST_F(PlanHandoffTest, TheDefaultRetiredRingNeverFillsWhateverTheTakerDoesBetweenOffers) {
  constexpr std::size_t kQueue = 2;
  constexpr int kSteps = 5, kActions = 4;
  int patterns = 1;
  for (int i = 0; i < 2 * kSteps; ++i) patterns *= kActions;
  for (int pattern = 0; pattern < patterns; ++pattern) {
    PlanHandoff<Counted> h(kQueue);
    std::size_t queued = 0, retired = 0;
    bool active = false;
    auto act = [&](int action) {
      if (action == 3) {
        h.drop_offered_while([](const Counted&) { return true; });
        retired += queued;
        queued = 0;
      }
      for (int t = 0; t < std::min(action, 2) && queued > 0; ++t) {
        ASSERT_TRUE(h.take()) << "pattern " << pattern << ": the retired ring is full";
        retired += active;
        active = true;
        --queued;
      }
    };
    int p = pattern;
    for (int step = 0; step < kSteps; ++step) {
      ASSERT_EQ(h.reclaim(), retired) << "pattern " << pattern << ": a plan was left behind";
      retired = 0;
      act(p % kActions);
      p /= kActions;
      std::unique_ptr<Counted> c = plan(step);
      if (h.publish(c)) ++queued;
      act(p % kActions);
      p /= kActions;
    }
    h.reset();
    ASSERT_EQ(Counted::live, 0);
  }
}

TEST_F(PlanHandoffTest, ResetFreesTheOfferedTheActiveAndTheRetired) {
  PlanHandoff<Counted> h;
  std::unique_ptr<Counted> p0 = plan(0), p1 = plan(1), p2 = plan(2);
  ASSERT_TRUE(h.offer(p0));
  ASSERT_TRUE(h.take());
  ASSERT_TRUE(h.offer(p1));
  ASSERT_TRUE(h.take());
  ASSERT_TRUE(h.publish(p2));
  EXPECT_EQ(Counted::live, 3);
  h.reset();
  EXPECT_EQ(Counted::live, 0);
  EXPECT_EQ(h.active(), nullptr);
  EXPECT_FALSE(h.take());
}

}  // namespace
}  // namespace jointd
