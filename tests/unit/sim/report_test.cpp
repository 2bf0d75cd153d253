#include "sim/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "config/config_error.hpp"
#include "config/report_config.hpp"
#include "config/simulation_config.hpp"
#include "sim/run_output.hpp"
#include "support/temp_dir.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;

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
  EXPECT_THAT(a, HasSubstr("From `config/compensated.yaml`."));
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
  - {document: d, title: t, config: )" + repo_config("compensated") + R"(,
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
