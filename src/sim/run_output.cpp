#include "sim/run_output.hpp"

#include "io/tracking_csv.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

namespace jointd {

namespace {

std::string paper_label(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::feedback: return "Feedback";
    case ControllerMode::feedforward: return "Feedforward";
    case ControllerMode::combined: return "Feedback and Feedforward";
  }
  return "?";
}

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

struct Worst {
  double e_max_rad = 0.0, rmse_rad = 0.0, percent_error = 0.0, saturated_fraction = 0.0;
};

// What a run adds to the paper's controller: adaptation, or learning and the repetition shown.
std::string augmentation_label(const SimRun& run) {
  if (run.adaptation.enabled) return ", adaptive";
  if (run.learning.enabled())
    return ", ILC rep. " + std::to_string(run.learning.repetitions) + "/" + std::to_string(run.learning.repetitions);
  return "";
}

nlohmann::json params_json(const PendulumParams& p) {
  return {{"inertia_kgm2", p.inertia_kgm2}, {"damping_nms", p.damping_nms}, {"gravity_torque_nm", p.gravity_torque_nm}};
}

Worst worst_of(const SimResult& r) {
  Worst w;
  for (const JointResult& j : r.joints) {
    w.e_max_rad = std::max(w.e_max_rad, j.metrics.e_max_rad());
    w.rmse_rad = std::max(w.rmse_rad, j.metrics.rmse_rad());
    w.percent_error = std::max(w.percent_error, j.metrics.percent_error(j.theta_max_rad));
    w.saturated_fraction = std::max(w.saturated_fraction, j.saturated_fraction());
  }
  return w;
}

bool torque_limited(const SimRun& run) {
  return std::any_of(run.joints.begin(), run.joints.end(),
                     [](const SimJoint& j) { return std::isfinite(j.limits.max_torque_nm); });
}

std::string verdict_name(TorqueVerdict v) {
  switch (v) {
    case TorqueVerdict::fits: return "fits";
    case TorqueVerdict::scaled: return "time-scaled";
    case TorqueVerdict::saturates: return "runs saturated";
    case TorqueVerdict::too_fast: return "too fast";
    case TorqueVerdict::unreachable: return "unreachable";
  }
  return "?";
}

// "1" for one move, "0.8, 1.2" for several: every move's duration, not the first one's.
std::string move_durations_text(const TrajectorySpec& t) {
  std::string text;
  for (const MoveSpec& m : t.moves) text += (text.empty() ? "" : ", ") + format("%.3g", m.duration_s);
  return text.empty() ? "-" : text;
}

// The paper's T: the first move's duration; a waypoint path's whole duration.
double trajectory_period_s(const TrajectorySpec& t) {
  return t.moves.empty() ? t.total_duration_s() : t.moves.front().duration_s;
}

nlohmann::json move_durations_json(const TrajectorySpec& t) {
  nlohmann::json list = nlohmann::json::array();
  for (const MoveSpec& m : t.moves) list.push_back(m.duration_s);
  return list;
}

// JSON has no infinity: an absent limit is null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::filesystem::path plot_script() {
  std::error_code ec;
  return find_plot_script(std::filesystem::read_symlink("/proc/self/exe", ec));
}

std::string beside_text(const std::filesystem::path& executable) {
  return executable.empty() ? std::string("share/jointd beside the executable")
                            : (executable.parent_path().parent_path() / "share" / "jointd").string();
}

// gnuplot string literal in single quotes: a quote is doubled.
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::filesystem::path find_plot_script(const std::filesystem::path& executable) {
  constexpr const char* kScript = "plot-run.gp";
  if (const char* dir = std::getenv("JOINTD_DATA_DIR"); dir && *dir) return std::filesystem::path(dir) / kScript;
  std::error_code ec;
  // <prefix>/bin/jointsim → <prefix>/share/jointd/plot-run.gp: the installed tree, wherever it is.
  if (!executable.empty()) {
    const std::filesystem::path beside = executable.parent_path().parent_path() / "share" / "jointd" / kScript;
    if (std::filesystem::is_regular_file(beside, ec)) return beside;
  }
  const std::filesystem::path installed = std::filesystem::path(JOINTD_INSTALL_DATA_DIR) / kScript;
  if (std::filesystem::is_regular_file(installed, ec)) return installed;
  const std::filesystem::path source = std::filesystem::path(JOINTD_SOURCE_DATA_DIR) / kScript;
  if (std::filesystem::is_regular_file(source, ec)) return source;
  throw std::runtime_error(std::string("cannot find ") + kScript + " (looked in " + beside_text(executable) + ", " +
                           installed.parent_path().string() + " and " + source.parent_path().string() +
                           "); set JOINTD_DATA_DIR to the folder that holds it");
}

void print_tables(std::ostream& out, const std::vector<SimRun>& runs, const std::vector<SimResult>& results) {
  std::string current;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SimRun& run = runs[i];
    const bool several = run.joints.size() > 1;
    if (run.scenario != current) {
      current = run.scenario;
      out << "\n" << run.title << "\n";
      // Each joint's plant, model and moves (a multi-joint run's joints differ).
      for (std::size_t jj = 0; jj < run.joints.size(); ++jj) {
        const SimJoint& j = run.joints[jj];
        out << "  " << (several ? "joint " + std::to_string(jj) + ": " : "")
            << "plant I = " << format("%.3g", j.plant.inertia_kgm2)
            << " kg·m², model I = " << format("%.3g", j.model.inertia_kgm2)
            << " kg·m², T = " << move_durations_text(j.trajectory) << " s" << (several ? "\n" : "");
      }
      out << (several ? "  " : ", ") << "control period " << format("%.3g", run.control_period_s * 1e3) << " ms, delay "
          << run.delay_ticks << " tick(s), " << format("%.3f", results[i].duration_s) << " s simulated\n";
      if (results[i].fault) out << "  ended by " << describe(LoopOutcome{results[i].fault}, {}) << "\n";
      if (run.compensation.enabled)
        out << "  compensating the hold and a delay of " << run.compensation.delay_ticks << " tick(s)\n";
      for (std::size_t jj = 0; jj < run.joints.size(); ++jj) {
        const SimJoint& lj = run.joints[jj];
        if (!std::isfinite(lj.limits.max_torque_nm)) continue;
        out << "  joint " << jj << ": max torque " << format("%.4g", lj.limits.max_torque_nm) << " N·m, the move needs "
            << format("%.4g", lj.feasibility.needed_nm)
            << " N·m (peak |u_ff|): " << verdict_name(lj.feasibility.verdict);
        if (lj.feasibility.verdict == TorqueVerdict::scaled)
          out << " to T = " << move_durations_text(lj.trajectory) << " s (needs "
              << format("%.4g", lj.feasibility.scaled_needed_nm) << " N·m)";
        out << "\n";
      }
      char head[160];
      std::snprintf(head, sizeof head, "  %-40s %-13s %-13s %-14s%s\n", "Control approach", "E_max (rad)", "RMSE (rad)",
                    "Percent error", torque_limited(run) ? "Saturated ticks" : "");
      out << head;
    }
    // One row per joint: a worst-of-all row would mix one joint's E_max with another's RMSE.
    for (std::size_t jj = 0; jj < results[i].joints.size(); ++jj) {
      const JointResult& r = results[i].joints[jj];
      const std::string label =
          paper_label(run.controller) + augmentation_label(run) + (several ? ", joint " + std::to_string(jj) : "");
      char row[160];
      std::snprintf(row, sizeof row, "  %-40s %-13.3e %-13.3e %-14.2f", label.c_str(), r.metrics.e_max_rad(),
                    r.metrics.rmse_rad(), r.metrics.percent_error(r.theta_max_rad));
      out << row;
      if (torque_limited(run)) out << format("%.1f %%", 100.0 * r.saturated_fraction());
      out << "\n";
    }
  }
}

nlohmann::json runs_to_json(const std::vector<SimRun>& runs, const std::vector<SimResult>& results) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SimRun& run = runs[i];
    const SimResult& res = results[i];
    const Worst w = worst_of(res);
    nlohmann::json joints = nlohmann::json::array();
    for (std::size_t j = 0; j < res.joints.size(); ++j) {
      const JointResult& jr = res.joints[j];
      joints.push_back({{"plant_inertia_kgm2", run.joints[j].plant.inertia_kgm2},
                        {"model_inertia_kgm2", run.joints[j].model.inertia_kgm2},
                        {"e_max_rad", jr.metrics.e_max_rad()},
                        {"rmse_rad", jr.metrics.rmse_rad()},
                        {"percent_error", jr.metrics.percent_error(jr.theta_max_rad)},
                        {"theta_max_rad", jr.theta_max_rad},
                        {"max_torque_nm", finite_or_null(run.joints[j].limits.max_torque_nm)},
                        {"peak_feedforward_nm", jr.peak_feedforward_nm},
                        {"saturated_fraction", jr.saturated_fraction()},
                        {"torque_verdict", verdict_name(run.joints[j].feasibility.verdict)},
                        {"needed_torque_nm", run.joints[j].feasibility.needed_nm},
                        {"trajectory_period_s", trajectory_period_s(run.joints[j].trajectory)},
                        {"move_durations_s", move_durations_json(run.joints[j].trajectory)}});
      if (res.adaptive)
        joints.back()["adaptation"] = {
            {"final_estimate", params_json(jr.final_estimate)},
            {"fell_back", jr.fell_back},
            {"fallback_time_s", jr.fell_back ? nlohmann::json(jr.fallback_time_s) : nlohmann::json()}};
      if (run.learning.enabled()) joints.back()["e_max_rad_per_repetition"] = jr.repetition_e_max_rad;
    }
    const SimJoint& first = run.joints.front();
    list.push_back({{"scenario", run.scenario},
                    {"title", run.title},
                    {"controller", std::string(to_string(run.controller))},
                    {"plant_inertia_kgm2", first.plant.inertia_kgm2},
                    {"model_inertia_kgm2", first.model.inertia_kgm2},
                    {"trajectory_period_s", trajectory_period_s(first.trajectory)},
                    {"duration_s", res.duration_s},
                    {"control_period_s", run.control_period_s},
                    {"delay_ticks", run.delay_ticks},
                    {"compensation_delay_ticks",
                     run.compensation.enabled ? nlohmann::json(run.compensation.delay_ticks) : nlohmann::json(nullptr)},
                    {"samples", res.joints.front().metrics.count()},
                    {"e_max_rad", w.e_max_rad},
                    {"rmse_rad", w.rmse_rad},
                    {"percent_error", w.percent_error},
                    {"saturated_fraction", w.saturated_fraction},
                    {"joints", joints}});
    if (res.fault) list.back()["fault"] = describe(LoopOutcome{res.fault}, {});
    if (run.adaptation.enabled) list.back()["adaptation"] = "rls";
    // A learning run's metrics are its last repetition's.
    if (run.learning.enabled())
      list.back()["learning"] = {{"repetitions", run.learning.repetitions},
                                 {"reported_repetition", run.learning.repetitions}};
  }
  return {{"runs", list}};
}

std::string run_file_stem(const SimRun& run) { return run.scenario + "-" + std::string(to_string(run.controller)); }

void write_run_csv(const std::filesystem::path& path, const SimResult& result) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path.string());
  std::fprintf(f, "%s,u_command_nm%s\n", kTrackingCsvColumns,
               result.adaptive ? ",inertia_hat_kgm2,damping_hat_nms,gravity_torque_hat_nm" : "");
  for (const TickRecord& t : result.ticks)
    for (std::size_t j = 0; j < t.joints.size(); ++j) {
      const StepOutput& s = t.joints[j];
      write_tracking_csv_columns(f, t.time_s, j, s.desired_rad, s.position_rad, s.velocity_rad_s, s.feedforward_nm,
                                 s.feedback_nm, s.torque_nm);
      std::fprintf(f, ",%.12g", s.command_nm);
      if (result.adaptive)
        std::fprintf(f, ",%.9g,%.9g,%.9g", s.estimate.inertia_kgm2, s.estimate.damping_nms,
                     s.estimate.gravity_torque_nm);
      std::fputc('\n', f);
    }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path.string());
}

namespace {

// Runs `gnuplot [-e vars] script`; throws with `what` in the message when it fails.
void run_gnuplot(const std::string& vars, const std::string& script, const std::string& what) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start gnuplot: fork failed");
  if (pid == 0) {
    if (vars.empty())
      execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    else
      execlp("gnuplot", "gnuplot", "-e", vars.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed on " + script + " for " + what +
                             (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (is gnuplot installed?)" : ""));
}

}  // namespace

std::size_t csv_joint_count(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) throw std::runtime_error("cannot read " + csv.string());
  // The first tick's rows: joints 0, 1, ... with one time; the next time ends them.
  std::string first_time;
  std::size_t joints = 0;
  while (std::getline(in, line)) {
    const std::string time = line.substr(0, line.find(','));
    if (joints == 0)
      first_time = time;
    else if (time != first_time)
      break;
    ++joints;
  }
  return std::max<std::size_t>(joints, 1);
}

void plot_run_csv(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title) {
  const std::string vars = "csv=" + gp_quote(csv.string()) + "; png=" + gp_quote(png.string()) +
                           "; plot_title=" + gp_quote(title) + "; joints=" + std::to_string(csv_joint_count(csv));
  run_gnuplot(vars, plot_script().string(), csv.string());
}

void plot_overlay_csvs(const std::vector<std::pair<std::filesystem::path, std::string>>& curves,
                       const std::string& signal, const std::filesystem::path& png, const std::string& title) {
  // Columns of write_run_csv: 6 error_rad, 9 u_nm (sent), 10 u_command_nm.
  std::string ylabel = "tracking error θ_a − θ_d (rad)", value = "6", extra;
  if (signal == "abs_error") {
    ylabel = "|θ_a − θ_d| (rad)";
    value = "(abs(column(6)) > 0 ? abs(column(6)) : 1/0)";  // log scale: an exact 0 is no point
    extra = "set logscale y\nset format y '10^{%L}'\n";
  } else if (signal == "torque") {
    ylabel = "torque sent u (N·m)";
    value = "9";
  } else if (signal == "command") {
    ylabel = "torque commanded, before the limits (N·m)";
    value = "10";
  }
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream gp(script);
  gp << "# Written by jointsim report; drawn with: gnuplot " << script.filename().string() << "\n"
     << "set terminal pngcairo size 900,500 font 'DejaVu Sans,10'\n"
     << "set output " << gp_quote(png.string()) << "\n"
     << "set datafile separator ','\nset grid\nset key below\n"
     << "set title " << gp_quote(title) << "\nset xlabel 'time (s)'\nset ylabel " << gp_quote(ylabel) << "\n"
     << extra << "plot ";
  // Joint j of a CSV is every joints-th row from row j (a 1/0 for the other joints' rows would
  // break every line into points: a blank figure).
  bool first = true;
  for (const auto& [csv, legend] : curves) {
    const std::size_t joints = csv_joint_count(csv);
    for (std::size_t j = 0; j < joints; ++j) {
      gp << (first ? "" : ", \\\n     ") << gp_quote(csv.string()) << " skip 1 every " << joints << "::" << j
         << " using 1:" << value << " with lines lw 1.5 title "
         << gp_quote(joints > 1 ? legend + ", joint " + std::to_string(j) : legend);
      first = false;
    }
  }
  gp << "\n";
  gp.close();
  if (!gp) throw std::runtime_error("cannot write " + script.string());
  run_gnuplot("", script.string(), png.string());
}

}  // namespace jointd
