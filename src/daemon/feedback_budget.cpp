#include "daemon/feedback_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace jointd {

namespace {

std::string ms(std::chrono::nanoseconds d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", std::chrono::duration<double, std::milli>(d).count());
  return buf;
}

}  // namespace

FeedbackBudget fix_feedback_budget(const BudgetRule& rule, std::span<const MeasuredLatency> measured) {
  const auto cap = std::chrono::nanoseconds(std::llround(kMaxShareOfPeriod * static_cast<double>(rule.period.count())));
  const auto worst = std::max_element(measured.begin(), measured.end(),
                                      [](const MeasuredLatency& a, const MeasuredLatency& b) { return a.max < b.max; });
  FeedbackBudget b;
  if (rule.configured) {
    b.budget = *rule.configured;
    b.how = "from " + rule.configured_by;
    return b;
  }
  if (worst != measured.end() && worst->max > cap) {
    const std::string problem = worst->drive + " answers SYNC in up to " + ms(worst->max) +
                                " (measured while enabling), more than a tick can wait for it: 3/4 of the period " +
                                ms(rule.period) + " = " + ms(cap);
    if (!rule.virtual_buses)
      throw std::runtime_error(problem +
                               "; allowed: a longer control_period_s, a shorter mapping "
                               "(drive.mapping: compact) or a drive that answers sooner");
    b.warning = problem + " (virtual buses: not enforced; a real bus refuses this)";
  }
  if (worst == measured.end() || worst->max.count() <= 0) {
    b.budget = std::max(cap, rule.floor);
    b.how = "no drive latency measured while enabling: 3/4 of the period";
    return b;
  }
  const auto derived =
      std::chrono::nanoseconds(std::llround(kLatencyMargin * static_cast<double>(worst->max.count()))) +
      kLatencyFixedPart;
  b.budget = std::max(std::min(derived, cap), rule.floor);
  b.how = "derived from the drive latency measured while enabling: " + worst->drive + " up to " + ms(worst->max) +
          ", x 1.5 + 0.1 ms" +
          (b.budget == rule.floor && derived < rule.floor ? ", raised to the mapping's bus time + 0.2 ms"
           : derived > cap                                ? ", bounded by 3/4 of the period"
                                                          : "");
  return b;
}

}  // namespace jointd
