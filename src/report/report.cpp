#include "report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "config/report_config.hpp"
#include "config/simulation_config.hpp"
#include "sim/learning_run.hpp"
#include "sim/run_output.hpp"
#include "sim/simulator.hpp"

namespace jointd {

namespace {

std::string num(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string verdict_text(const SimJoint& j) {
  switch (j.feasibility.verdict) {
    case TorqueVerdict::fits: return "fits";
    case TorqueVerdict::scaled: return "time-scaled from " + num("%.4g", j.feasibility.needed_nm) + " N·m";
    case TorqueVerdict::saturates: return "saturates";
    case TorqueVerdict::too_fast:
    case TorqueVerdict::unreachable: return "refused";
  }
  return "?";
}

// A table cell: a '|' would end it.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// The adaptation/learning columns of a run: its feedforward, the adaptive estimate, E_max per repetition.
std::string feedforward_cells(const SimRun& run, const SimResult& result, const JointResult& r) {
  std::string kind = "table", estimate = "–", repetitions = "–";
  if (result.adaptive) {
    kind = r.fell_back ? "adaptive, fell back at " + num("%.3f", r.fallback_time_s) + " s" : "adaptive";
    estimate = num("%.4g", r.final_estimate.inertia_kgm2) + ", " + num("%.4g", r.final_estimate.damping_nms) + ", " +
               num("%.4g", r.final_estimate.gravity_torque_nm);
  }
  if (run.learning.enabled()) {
    kind = "learning, repetition " + std::to_string(run.learning.repetitions) + " of " +
           std::to_string(run.learning.repetitions);
    repetitions.clear();
    for (double e : r.repetition_e_max_rad) repetitions += (repetitions.empty() ? "" : ", ") + num("%.2e", e);
  }
  return kind + " | " + estimate + " | " + repetitions;
}

// One markdown table for a section: one row per run and joint.
std::string section_table(const std::vector<SimRun>& runs, const std::vector<SimResult>& results) {
  const bool limited = std::any_of(runs.begin(), runs.end(), [](const SimRun& r) {
    return std::any_of(r.joints.begin(), r.joints.end(),
                       [](const SimJoint& j) { return std::isfinite(j.limits.max_torque_nm); });
  });
  const bool augmented = std::any_of(runs.begin(), runs.end(),
                                     [](const SimRun& r) { return r.adaptation.enabled || r.learning.enabled(); });
  std::string t = "| scenario | controller | T (s) | delay (ticks) | compensated |";
  std::string rule = "|---|---|---|---|---|";
  if (limited) {
    t += " max torque (N·m) | peak \\|u_ff\\| (N·m) | torque check | saturated ticks |";
    rule += "---|---|---|---|";
  }
  if (augmented) {
    t += " feedforward | final estimate Î, b̂, mĝl_e | E_max per repetition (rad) |";
    rule += "---|---|---|";
  }
  t += " E_max (rad) | RMSE (rad) | percent error |\n";
  rule += "---|---|---|\n";
  t += rule;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (std::size_t jj = 0; jj < runs[i].joints.size(); ++jj) {
      const SimRun& run = runs[i];
      const SimJoint& j = run.joints[jj];
      const JointResult& r = results[i].joints[jj];
      std::string durations;  // every move's T, not only the first's
      for (const MoveSpec& m : j.trajectory.moves)
        durations += (durations.empty() ? "" : ", ") + num("%.4g", m.duration_s);
      const std::string title = run.joints.size() > 1 ? run.title + ", joint " + std::to_string(jj) : run.title;
      t += "| " + cell(title) + " | " + std::string(to_string(run.controller)) + " | " + durations + " | " +
           std::to_string(run.delay_ticks) + " | " +
           (run.compensation.enabled ? "yes (" + std::to_string(run.compensation.delay_ticks) + ")" : "no") + " |";
      if (limited)
        t += " " + (std::isfinite(j.limits.max_torque_nm) ? num("%.4g", j.limits.max_torque_nm) : std::string("none")) +
             " | " + num("%.4g", r.peak_feedforward_nm) + " | " + verdict_text(j) + " | " +
             num("%.1f %%", 100.0 * r.saturated_fraction()) + " |";
      if (augmented) t += " " + feedforward_cells(run, results[i], r) + " |";
      t += " " + num("%.3e", r.metrics.e_max_rad()) + " | " + num("%.3e", r.metrics.rmse_rad()) + " | " +
           num("%.3g", r.metrics.percent_error(r.theta_max_rad)) + " |\n";
    }
  return t;
}

}  // namespace

std::vector<std::filesystem::path> write_report(const std::string& sections_path, const std::filesystem::path& out_dir,
                                                std::ostream& progress) {
  const std::vector<ReportSection> sections = load_report_config(sections_path);
  std::filesystem::create_directories(out_dir);
  std::map<std::string, std::string> documents;  // document → markdown
  std::vector<std::string> order;
  for (const ReportSection& section : sections) {
    progress << "jointsim report: " << section.title << " (" << section.config << ")\n";
    const std::vector<SimRun> runs = load_simulation_config(section.config);
    std::set<std::string> wanted;  // runs whose ticks a figure needs
    for (const OverlayFigure& f : section.overlays)
      for (const OverlayCurve& c : f.curves) wanted.insert(c.run);
    std::set<std::string> stems;
    for (const SimRun& run : runs) stems.insert(run_file_stem(run));
    for (const std::string& w : wanted)
      if (!stems.count(w))
        throw std::runtime_error(sections_path + ": section '" + section.title + "': no run '" + w + "' in " +
                                 section.config);

    std::string md = "\n## " + section.title + "\n\n";
    if (!section.text.empty()) md += section.text + "\n\n";
    md += "From `" + section.config + "`.\n\n";
    std::vector<SimResult> results;
    std::string run_figures;
    for (const SimRun& run : runs) {
      const std::string stem = run_file_stem(run);
      const bool record = section.run_figures || wanted.count(stem);
      results.push_back(simulate_run(run, record));
      if (!record) continue;
      const std::filesystem::path csv = out_dir / (stem + ".csv");
      write_run_csv(csv, results.back());
      results.back().ticks.clear();
      if (section.run_figures) {
        const std::string title = run.title + " — " + std::string(to_string(run.controller));
        plot_run_csv(csv, out_dir / (stem + ".png"), title);
        run_figures += "![" + title + "](" + stem + ".png)\n";
      }
    }
    md += section_table(runs, results);
    for (const OverlayFigure& f : section.overlays) {
      std::vector<std::pair<std::filesystem::path, std::string>> curves;
      for (const OverlayCurve& c : f.curves) curves.emplace_back(out_dir / (c.run + ".csv"), c.label);
      plot_overlay_csvs(curves, f.signal, out_dir / (f.name + ".png"), f.title);
      md += "\n![" + f.title + "](" + f.name + ".png)\n";
    }
    if (!run_figures.empty()) md += "\n" + run_figures;
    if (!documents.count(section.document)) order.push_back(section.document);
    documents[section.document] += md;
  }
  std::vector<std::filesystem::path> written;
  for (const std::string& doc : order) {
    const std::filesystem::path path = out_dir / (doc + ".md");
    std::ofstream out(path);
    out << "# " << doc << ": tables and figures\n\nGenerated by `jointsim report --sections " << sections_path
        << "`; every number below is a run of the offline lock-step simulator on the config named in its section.\n"
        << documents[doc];
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path.string());
    written.push_back(path);
  }
  return written;
}

}  // namespace jointd
