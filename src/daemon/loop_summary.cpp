#include "daemon/loop_summary.hpp"

#include <algorithm>
#include <cstdio>

#include "service/drive_text.hpp"

namespace jointd {

namespace {

nlohmann::json distribution_us(const LatencyStats& s) {
  auto us = [](std::chrono::nanoseconds d) { return 1e-3 * static_cast<double>(d.count()); };
  return {{"p50", us(s.percentile(0.50))}, {"p99", us(s.percentile(0.99))}, {"max", us(s.max())}, {"count", s.count()}};
}

constexpr const char* kNoExcursion =
    "no trajectory excursion theta_max to divide by: the run's own trajectory holds (service mode: each move has its "
    "own)";

}  // namespace

nlohmann::json summary_to_json(const LoopSummary& summary, const std::optional<BusSummary>& bus_counts) {
  const LoopStats& st = *summary.stats;
  nlohmann::json joints = nlohmann::json::array();
  double e_max = 0.0, rmse = 0.0;
  nlohmann::json percent = nullptr;
  for (std::size_t j = 0; j < st.tracking.size(); ++j) {
    const TrackingMetrics& m = st.tracking[j];
    e_max = std::max(e_max, m.e_max_rad());
    rmse = std::max(rmse, m.rmse_rad());
    nlohmann::json joint{{"name", summary.joint_names.at(j)},
                         {"e_max_rad", m.e_max_rad()},
                         {"rmse_rad", m.rmse_rad()},
                         {"percent_error", nullptr},
                         {"samples", m.count()}};
    // 100·E_max/θ_max needs the trajectory's excursion; a run that only holds (service mode,
    // whose moves each have their own) has none: no figure rather than a wrong 0.
    if (st.theta_max_rad[j] > 0.0) {
      const double p = m.percent_error(st.theta_max_rad[j]);
      joint["percent_error"] = p;
      percent = percent.is_null() ? p : std::max(percent.get<double>(), p);
    } else {
      joint["percent_error_null_because"] = kNoExcursion;
    }
    joints.push_back(joint);
  }
  nlohmann::json fault = nullptr;
  if (const auto& f = summary.outcome.fault)
    fault = {{"kind", std::string(to_string(f->kind))},
             {"joint", summary.joint_names.at(f->joint)},
             {"tick", f->tick},
             {"reaction", std::string(to_string(f->reaction))}};
  nlohmann::json bus = nullptr;
  if (const auto& b = bus_counts)
    bus = {{"missed_syncs", b->missed_syncs},       {"late_answers", b->late_answers},
           {"duplicate_tpdos", b->duplicate_tpdos}, {"pdo_length_exceeded", b->pdo_length_exceeded},
           {"short_tpdos", b->short_tpdos},         {"rx_dropped", b->rx_dropped},
           {"rx_drop_ticks", b->rx_drop_ticks}};
  return {{"end", describe(summary.outcome, summary.joint_names)},
          {"fault", fault},
          {"controller", std::string(to_string(summary.controller))},
          {"cycles", st.cycles},
          {"overruns", st.overruns},
          {"missed_periods", st.missed_periods},
          {"telemetry_dropped", st.telemetry_dropped},
          {"events_dropped", st.events_dropped},
          {"io_problem_ticks", st.io_problem_ticks},
          {"saturated_ticks", st.saturated_ticks},
          {"e_max_rad", e_max},
          {"rmse_rad", rmse},
          {"percent_error", percent},
          {"percent_error_null_because", percent.is_null() ? nlohmann::json(kNoExcursion) : nlohmann::json(nullptr)},
          {"wake_latency_us", distribution_us(st.wake_latency)},
          {"compute_us", distribution_us(st.compute)},
          {"minor_faults_in_loop", st.minor_faults_in_loop},
          {"sched_policy", summary.sched_policy},
          {"bus", bus},
          {"joints", joints}};
}

void print_summary(std::ostream& out, const LoopSummary& summary, const std::optional<BusSummary>& bus,
                   const nlohmann::json& drives) {
  const nlohmann::json j = summary_to_json(summary, bus);
  char line[200];
  out << "\nTracking (" << to_string(summary.controller) << " controller), run "
      << describe(summary.outcome, summary.joint_names) << "\n";
  std::snprintf(line, sizeof line, "  %-16s %-13s %-13s %-13s %s\n", "Joint", "E_max (rad)", "RMSE (rad)",
                "Percent error", "Samples");
  out << line;
  for (const auto& joint : j["joints"]) {
    char percent[32] = "n/a";  // no θ_max (summary_to_json says why)
    if (joint["percent_error"].is_number())
      std::snprintf(percent, sizeof percent, "%.2f", joint["percent_error"].get<double>());
    std::snprintf(line, sizeof line, "  %-16s %-13.3e %-13.3e %-13s %llu\n", joint["name"].get<std::string>().c_str(),
                  joint["e_max_rad"].get<double>(), joint["rmse_rad"].get<double>(), percent,
                  joint["samples"].get<unsigned long long>());
    out << line;
  }
  const auto& w = j["wake_latency_us"];
  const auto& c = j["compute_us"];
  std::snprintf(line, sizeof line,
                "Loop: %llu cycles, %llu overruns (%llu periods missed), %llu telemetry samples dropped, "
                "%ld minor faults in the loop, %s\n",
                j["cycles"].get<unsigned long long>(), j["overruns"].get<unsigned long long>(),
                j["missed_periods"].get<unsigned long long>(), j["telemetry_dropped"].get<unsigned long long>(),
                j["minor_faults_in_loop"].get<long>(), summary.sched_policy.c_str());
  out << line;
  if (const auto& b = bus) {
    std::snprintf(line, sizeof line,
                  "CAN: %llu missed SYNC answer(s), %llu late, %llu duplicate, %llu padded, %llu short TPDO(s), "
                  "%llu frame(s) dropped by the kernel in %llu tick(s)\n",
                  static_cast<unsigned long long>(b->missed_syncs), static_cast<unsigned long long>(b->late_answers),
                  static_cast<unsigned long long>(b->duplicate_tpdos),
                  static_cast<unsigned long long>(b->pdo_length_exceeded),
                  static_cast<unsigned long long>(b->short_tpdos), static_cast<unsigned long long>(b->rx_dropped),
                  static_cast<unsigned long long>(b->rx_drop_ticks));
    out << line;
  }
  std::snprintf(line, sizeof line, "  wake-up latency  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n",
                w["p50"].get<double>(), w["p99"].get<double>(), w["max"].get<double>());
  out << line;
  std::snprintf(line, sizeof line, "  tick compute     p50 %8.1f us  p99 %8.1f us  max %8.1f us\n",
                c["p50"].get<double>(), c["p99"].get<double>(), c["max"].get<double>());
  out << line;
  for (const auto& d : drives) {
    char word[8], reg[8];
    std::snprintf(word, sizeof word, "%04X", d.value("statusword", 0U));
    std::snprintf(reg, sizeof reg, "%02X", d.value("error_register", 0U));
    std::snprintf(line, sizeof line, "Drive %-16s %s node %d: ", d.value("joint", "?").c_str(),
                  d.value("bus", "?").c_str(), d.value("node", 0));
    out << line << d.value("power_state", "?") << " (statusword 0x" << word << ", mode " << d.value("mode_display", 0)
        << ", error register 0x" << reg << "), last EMCY " << service::drive_emcy_text(d) << "; "
        << service::drive_counters_text(d) << "\n";
  }
}

}  // namespace jointd
