#include "report/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "config/config_error.hpp"
#include "config/daemon_config.hpp"
#include "config/report_config.hpp"
#include "config/simulation_config.hpp"
#include "sim/learning_run.hpp"
#include "sim/run_output.hpp"
#include "support/temp_dir.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A config of the repository as an absolute path: a section list in a temporary directory names
// its configs relative to itself, so these must not be relative.
std::string repo_config(const std::string& stem) {
  return std::filesystem::absolute("config/" + stem + ".yaml").string();
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = std::filesystem::temp_directory_path() / ("report-" + std::to_string(::getpid()));
    std::filesystem::remove_all(out_);
  }
  void TearDown() override { std::filesystem::remove_all(out_); }
  std::filesystem::path out_;
};

TEST_F(Report, EachSectionIsOneEntryThatBecomesATableAndItsFiguresInItsDocument) {
  const test::TempFile sections("sections.yaml", R"(sections:
  - document: doc-a
    title: "The compensated goal"
    config: )" + repo_config("compensated") + R"(
    text: "Why this section exists."
    overlays:
      - name: both-moves
        signal: abs_error
        curves:
          - {run: compensated-T1-combined, label: "T = 1 s"}
          - {run: compensated-T05-combined}
  - document: doc-b
    title: "Paper, 1 kHz"
    config: )" + repo_config("paper") + R"(
)");
  std::ostringstream progress;
  const auto docs = write_report(sections.path(), out_, progress);
  ASSERT_EQ(docs.size(), 2u);
  EXPECT_EQ(docs[0], out_ / "doc-a.md");
  const std::string a = read(docs[0]);
  EXPECT_THAT(a, HasSubstr("## The compensated goal\n\nWhy this section exists."));
  EXPECT_THAT(a, HasSubstr("From `" + repo_config("compensated") + "`."));
  // One row per run, with its measured E_max (the 1e-5 goal: 5.26e-07 rad at T = 1 s).
  EXPECT_THAT(a, HasSubstr("| combined | 1 | 1 | yes (1) | 5.261e-07 |"));
  EXPECT_THAT(a, HasSubstr("![both-moves](both-moves.png)"));
  EXPECT_TRUE(std::filesystem::file_size(out_ / "both-moves.png") > 0);
  EXPECT_THAT(read(out_ / "both-moves.gp"), HasSubstr("'T = 1 s'"));
  const std::string b = read(docs[1]);
  EXPECT_THAT(b, HasSubstr("| TABLE I. I = 1.0 kg·m², T = 1 s | feedback | 1 | 0 | no | 1.887e-01 |"));
  EXPECT_FALSE(std::filesystem::exists(out_ / "table-1-feedback.png"));  // run_figures is off
}

TEST_F(Report, AFigureOfARunTheConfigDoesNotHaveIsAnError) {
  const test::TempFile sections("sections.yaml", R"(sections:
  - {document: d, title: t, config: )" + repo_config("compensated") +
                                                     R"(,
     overlays: [{name: f, curves: [{run: compensated-T2-combined}]}]}
)");
  std::ostringstream progress;
  try {
    write_report(sections.path(), out_, progress);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no run 'compensated-T2-combined' in " + repo_config("compensated")));
  }
}

TEST_F(Report, AdaptiveAndLearningRunsGoThroughTheLearningPathAndShowTheirColumns) {
  // config/adaptive.yaml as in config/report.yaml: the learning run is its last repetition, as
  // `jointsim --config` reports it, not one plain run.
  const test::TempFile sections("sections.yaml", R"(sections:
  - document: doc
    title: "Adaptation and learning"
    config: )" + repo_config("adaptive") + R"(
)");
  std::ostringstream progress;
  const auto docs = write_report(sections.path(), out_, progress);
  ASSERT_EQ(docs.size(), 1u);
  const std::string md = read(docs[0]);
  EXPECT_THAT(md, HasSubstr("| feedforward | final estimate Î, b̂, mĝl_e | E_max per repetition (rad) |"));
  EXPECT_THAT(md, HasSubstr("| table | – | – |"));  // the baseline
  EXPECT_THAT(md, HasSubstr("| adaptive | 1.2"));
  EXPECT_THAT(md, HasSubstr("| learning, repetition 5 of 5 | – | 5.37e-02, "));
  EXPECT_THAT(md, HasSubstr(" | 3.651e-05 |"));  // learning's last repetition
}

TEST(ReportSections, TheCommittedListNamesConfigsAndRunsThatExist) {
  // config/report.yaml as committed, without running it: every config loads and every figure's
  // run is one of its runs.
  for (const ReportSection& s : load_report_config("config/report.yaml")) {
    std::set<std::string> stems;
    for (const SimRun& run : load_simulation_config(s.config)) stems.insert(run_file_stem(run));
    for (const OverlayFigure& f : s.overlays)
      for (const OverlayCurve& c : f.curves) EXPECT_TRUE(stems.count(c.run)) << s.config << ": " << c.run;
  }
}

TEST(ReportSections, ARelativeConfigIsRelativeToTheListsFileNotTheWorkingDirectory) {
  const test::TempDir dir("report-relative");
  std::ofstream(dir.path() / "sections.yaml") << "sections:\n  - {document: d, title: t, config: paper.yaml}\n"
                                                 "  - {document: d, title: u, config: /abs/x.yaml}\n";
  const std::vector<ReportSection> s = load_report_config((dir.path() / "sections.yaml").string());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].config, (dir.path() / "paper.yaml").string());
  EXPECT_EQ(s[1].config, "/abs/x.yaml");
}

TEST_F(Report, AnUnknownKeyInTheSectionListIsAConfigError) {
  const test::TempFile bad("sections.yaml", "sections:\n  - {document: d, title: t, config: c, colour: red}\n");
  std::ostringstream progress;
  EXPECT_THROW(write_report(bad.path(), out_, progress), ConfigError);
}

}  // namespace
}  // namespace jointd

namespace jointd {
namespace {

// A two-joint run (tests/data/daemon-short.yaml: shoulder and elbow, their
// own plants and moves) gets one table row per joint and one curve per joint in its figures.
SimRun two_joint_run() { return to_sim_run(load_daemon_config("tests/data/daemon-short.yaml")); }

TEST(MultiJointOutput, TheTextTableHasARowAndTheHeaderTheParametersOfEachJoint) {
  const SimRun run = two_joint_run();
  ASSERT_EQ(run.joints.size(), 2u);
  const SimResult result = simulate_run(run, false);
  std::ostringstream out;
  print_tables(out, {run}, {result});
  const std::string text = out.str();
  EXPECT_THAT(text, HasSubstr("joint 0: plant I = 1.2 kg·m², model I = 1 kg·m², T = 0.3 s"));
  EXPECT_THAT(text, HasSubstr("joint 1: plant I = 0.5 kg·m², model I = 0.5 kg·m², T = 0.2 s"));
  char row[160];
  for (std::size_t j = 0; j < 2; ++j) {
    std::snprintf(row, sizeof row, "Feedback and Feedforward, joint %zu", j);
    EXPECT_THAT(text, HasSubstr(row));
    std::snprintf(row, sizeof row, "%.3e", result.joints[j].metrics.e_max_rad());
    EXPECT_THAT(text, HasSubstr(row)) << "joint " << j << "'s own E_max";
  }
  EXPECT_NE(result.joints[0].metrics.e_max_rad(), result.joints[1].metrics.e_max_rad());
}

class MultiJointFigure : public ::testing::Test {
 protected:
  test::TempDir dir_{"multi-joint-figure"};
};

// What gnuplot draws for `script`, as a table: one "# Curve title" block per curve and a type
// per point, 'i' (in range) or 'u' (undefined: a 1/0 that breaks the line).
std::string gnuplot_table(const std::string& vars, const std::filesystem::path& script,
                          const std::filesystem::path& table) {
  const std::string command =
      "gnuplot -e \"" + vars + "; set table '" + table.string() + "'\" '" + script.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return read(table);
}

TEST_F(MultiJointFigure, TheRunFigureHasACurvePerJointWithEveryPointDefined) {
  const SimRun run = two_joint_run();
  const SimResult result = simulate_run(run, true);
  const std::filesystem::path csv = dir_.path() / "run.csv";
  write_run_csv(csv, result);
  EXPECT_EQ(csv_joint_count(csv), 2u);
  const std::string table = gnuplot_table(
      "csv='" + csv.string() + "'; png='" + (dir_.path() / "run.png").string() + "'; plot_title='t'; joints=2",
      find_plot_script(""), dir_.path() / "table.txt");
  // 3 panels: θ_d and θ_a, error, u_ff u_fb u: 6 signals × 2 joints.
  EXPECT_THAT(table, HasSubstr("Curve title: \"desired θ_d, joint 1\""));
  std::size_t curves = 0, undefined = 0;
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# Curve title", 0) == 0) ++curves;
    if (line.size() > 2 && line.compare(line.size() - 2, 2, " u") == 0) ++undefined;
  }
  EXPECT_EQ(curves, 12u);
  EXPECT_EQ(undefined, 0u) << "a curve with undefined points is drawn as nothing between them";
  const std::size_t ticks = result.ticks.size();
  EXPECT_THAT(table, HasSubstr(std::to_string(ticks) + " points"));
  // And the PNG itself is drawn.
  plot_run_csv(csv, dir_.path() / "run.png", "two joints");
  EXPECT_GT(std::filesystem::file_size(dir_.path() / "run.png"), 0u);
}

TEST_F(MultiJointFigure, AnOverlayDrawsEveryJointOfEachCsv) {
  const SimResult result = simulate_run(two_joint_run(), true);
  const std::filesystem::path csv = dir_.path() / "run.csv";
  write_run_csv(csv, result);
  plot_overlay_csvs({{csv, "short"}}, "error", dir_.path() / "overlay.png", "overlay");
  const std::string gp = read(dir_.path() / "overlay.gp");
  EXPECT_THAT(gp, HasSubstr("every 2::0 using 1:6"));
  EXPECT_THAT(gp, HasSubstr("every 2::1 using 1:6"));
  EXPECT_THAT(gp, HasSubstr("'short, joint 1'"));
  EXPECT_THAT(gp, Not(HasSubstr("1/0)")));
}

// An installed jointsim finds the script in its own tree, not at a path baked
// in at build time.
TEST(PlotScript, IsFoundInTheShareDirectoryBesideTheExecutablesBin) {
  const test::TempDir prefix("plot-prefix");
  std::filesystem::create_directories(prefix.path() / "bin");
  std::filesystem::create_directories(prefix.path() / "share/jointd");
  std::ofstream(prefix.path() / "share/jointd/plot-run.gp") << "# test\n";
  ::unsetenv("JOINTD_DATA_DIR");
  EXPECT_EQ(find_plot_script(prefix.path() / "bin/jointsim"), prefix.path() / "share/jointd/plot-run.gp");
  ::setenv("JOINTD_DATA_DIR", "/elsewhere", 1);  // the override still wins
  EXPECT_EQ(find_plot_script(prefix.path() / "bin/jointsim"), std::filesystem::path("/elsewhere/plot-run.gp"));
  ::unsetenv("JOINTD_DATA_DIR");
  // Not installed there: the build's own places (the source tree's scripts/ here).
  EXPECT_TRUE(std::filesystem::is_regular_file(find_plot_script("/nonexistent/bin/jointsim")));
}

}  // namespace
}  // namespace jointd
