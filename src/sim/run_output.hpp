#pragma once
// What jointsim prints and writes about its runs: the paper's tables (text), one JSON document,
// a CSV per run and a PNG figure per run (drawn by gnuplot from scripts/plot-run.gp).
// Not real-time; throws std::runtime_error on I/O failures.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "sim/simulator.hpp"

namespace jointd {

/// Tables in the paper's layout (Tables I–IV): one table per scenario, one row per controller.
void print_tables(std::ostream& out, const std::vector<SimRun>& runs, const std::vector<SimResult>& results);

/// {"runs": [...]}, one entry per run. Metrics at top level are the worst over the joints;
/// "joints" holds each joint's.
nlohmann::json runs_to_json(const std::vector<SimRun>& runs, const std::vector<SimResult>& results);

/// "<scenario>-<controller>", the file name stem of a run's CSV and PNG.
std::string run_file_stem(const SimRun& run);

/// time_s, joint, theta_d_rad, theta_rad, theta_dot_rad_s, error_rad, u_ff_nm, u_fb_nm, u_nm
/// (as sent, after the limits), u_command_nm (before them), and for an adaptive run the estimate
/// the feedforward used: inertia_hat_kgm2, damping_hat_nms, gravity_torque_hat_nm; one row per
/// joint per tick. The result must have been simulated with record_ticks.
void write_run_csv(const std::filesystem::path& path, const SimResult& result);

/// The gnuplot script plot_run_csv draws with: $JOINTD_DATA_DIR/plot-run.gp when set; else
/// <prefix>/share/jointd/plot-run.gp for an `executable` <prefix>/bin/jointsim (an installed or
/// unpacked tree, wherever it is); else the configured install prefix's, else the source tree's.
/// Throws std::runtime_error naming the places it looked when none has it.
std::filesystem::path find_plot_script(const std::filesystem::path& executable);

/// Joints in a run CSV: the rows of its first tick.
std::size_t csv_joint_count(const std::filesystem::path& csv);

/// Draws the paper-style figure (position desired vs actual, error, inputs) of a CSV, one curve
/// per joint.
void plot_run_csv(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title);

/// One signal of several run CSVs on one axis (one curve per joint of each), each curve {csv, legend}: signal is
/// error, abs_error (log scale), torque (as sent) or command (before the limits). Writes the
/// gnuplot script next to the PNG (same stem, .gp), so the figure can be redrawn by hand.
void plot_overlay_csvs(const std::vector<std::pair<std::filesystem::path, std::string>>& curves,
                       const std::string& signal, const std::filesystem::path& png, const std::string& title);

}  // namespace jointd
