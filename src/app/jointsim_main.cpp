// jointsim: runs every scenario × controller of a simulation config offline (no wall clock)
// and prints the paper's tables, or one JSON document; optionally a CSV and a PNG per run.
// `jointsim identify CSV` fits the pendulum model to recorded tracking data instead.
// `jointsim report --out DIR` regenerates the tables and figures of the docs from the configs
// listed in config/report.yaml.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/command_line.hpp"
#include "config/config_error.hpp"
#include "config/simulation_config.hpp"
#include "identification/pendulum_identification.hpp"
#include "report/report.hpp"
#include "sim/learning_run.hpp"
#include "sim/run_output.hpp"
#include "sim/simulator.hpp"

namespace {

int identify(const std::string& csv, const std::string& model_out, const jointd::IdentificationOptions& options) {
  const std::vector<jointd::JointIdentification> joints =
      jointd::identify_joints(jointd::read_tracking_csv(csv), options);
  std::cout << jointd::identification_report(joints);
  if (!model_out.empty()) {
    std::ofstream out(model_out);
    out << jointd::model_yaml(joints, csv);
    if (!out.flush()) throw std::runtime_error("cannot write " + model_out);
    std::cout << "model written to " << model_out << "\n";
  }
  return 0;
}

void run_config(const std::string& config_path, const std::string& format, const std::string& out_dir) {
  const std::vector<jointd::SimRun> runs = jointd::load_simulation_config(config_path);
  const bool record = !out_dir.empty();
  if (record) std::filesystem::create_directories(out_dir);
  std::vector<jointd::SimResult> results;
  for (const jointd::SimRun& run : runs) {
    results.push_back(jointd::simulate_run(run, record));
    if (record) {
      const std::filesystem::path stem = std::filesystem::path(out_dir) / jointd::run_file_stem(run);
      jointd::write_run_csv(stem.string() + ".csv", results.back());
      jointd::plot_run_csv(stem.string() + ".csv", stem.string() + ".png",
                           run.title + " — " + std::string(jointd::to_string(run.controller)));
      results.back().ticks.clear();
    }
  }
  if (format == "json")
    std::cout << jointd::runs_to_json(runs, results).dump(2) << "\n";
  else
    jointd::print_tables(std::cout, runs, results);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jointsim: the paper's experiments on the offline lock-step simulator", "jointsim"};
  std::string config_path, format = "text", out_dir;
  app.add_option("--config", config_path, "simulation config (YAML), e.g. config/paper.yaml");
  app.add_option("--format", format, "output on stdout")->check(CLI::IsMember({"text", "json"}));
  app.add_option("--out", out_dir, "folder for a CSV and a PNG figure per run");

  CLI::App* ident =
      app.add_subcommand("identify", "estimate I, b, mgl_e from a tracking CSV (jointsim run or jointd telemetry)");
  std::string csv_path, model_out;
  jointd::IdentificationOptions options;
  int delay = -1;
  ident->add_option("csv", csv_path, "the CSV: time_s, joint, theta_d_rad, theta_rad, theta_dot_rad_s, ... u_nm")
      ->required();
  ident->add_option("--out", model_out, "write the identified model (YAML) here");
  ident->add_option("--window-ticks", options.window_ticks, "periods each regression row integrates over")
      ->check(CLI::Range(1, 1000));
  ident->add_option("--delay-ticks", delay, "command delay of the record (default: found from the data)")
      ->check(CLI::Range(0, 15));
  app.require_subcommand(0, 1);

  CLI::App* report = app.add_subcommand("report", "regenerate the docs' tables and figures into one folder");
  std::string report_out, sections = "config/report.yaml";
  report->add_option("--out", report_out, "folder for the markdown documents and figures")->required();
  report->add_option("--sections", sections, "the list of report sections (YAML)");
  jointd::add_version_flag(app, "jointsim");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return jointd::command_line_exit(app, e, "jointsim", std::cout, std::cerr);
  }
  if (!*report && !*ident && config_path.empty()) {
    std::cerr << "jointsim: --config FILE is required (or: jointsim report --out DIR, jointsim identify CSV; "
                 "see jointsim --help)\n";
    return jointd::kExitUsage;
  }

  try {
    if (*ident) {
      if (delay >= 0) options.delay_ticks = delay;
      return identify(csv_path, model_out, options);
    }
    if (*report) {
      for (const std::filesystem::path& doc : jointd::write_report(sections, report_out, std::cerr))
        std::cout << doc.string() << "\n";
    } else {
      run_config(config_path, format, out_dir);
    }
  } catch (const jointd::ConfigError& e) {
    std::cerr << "jointsim: config error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jointsim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
