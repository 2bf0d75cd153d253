// The bad-config corpus (tests/data/bad-configs/): one small file per kind of mistake, each of
// which the programs named in its header reject before anything starts, with exit code 2 and one
// message: "FILE:LINE:COL: KEY: what is wrong; allowed: ...". Each file's first lines say what:
//
//   # expect: the message after "FILE:LINE:COL: " (key path, problem, allowed values)
//   # at: LINE:COL
//   # tools: jointd jointsim jointd-simdrive (those that load such a file)
//
// jointd is run with --check-config and with --config (the daemon's own start-up path), jointsim
// with --config, jointd-simdrive with --config and an interface it never gets to open.
//
// Not here yet: `limits:` with min ≥ max (config/joint_config.cpp read_limits is not yet read by
// any loader) and a torque limit below what the trajectory needs (another branch).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "support/temp_file.hpp"

namespace jointd {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Entry {
  std::string path;  // relative to the source tree, as messages show it
  std::string expect, at;
  std::vector<std::string> tools;
};

// gtest shows an entry by its file.
void PrintTo(const Entry& e, std::ostream* os) { *os << e.path; }

std::string header_value(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line) && line.starts_with("#");)
    if (line.starts_with("# " + key + ": ")) return line.substr(key.size() + 4);
  return "";
}

std::vector<Entry> corpus() {
  std::vector<Entry> entries;
  for (const auto& file : std::filesystem::directory_iterator(JOINTD_BAD_CONFIGS_DIR)) {
    if (file.path().extension() != ".yaml") continue;
    std::ifstream in(file.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Entry e{std::filesystem::relative(file.path(), JOINTD_SOURCE_DIR).string(),
            header_value(text, "expect"),
            header_value(text, "at"),
            {}};
    std::istringstream tools(header_value(text, "tools"));
    for (std::string t; tools >> t;) e.tools.push_back(t);
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.path < b.path; });
  return entries;
}

std::vector<std::string> non_empty_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

// One run of one program on a bad file: exit 2, nothing on stdout, exactly one line on stderr,
// and that line carries `message` after `prefix`. No crash, no sanitizer report, no terminate.
void expect_rejected(const std::string& exe, const std::vector<std::string>& args, const std::string& prefix,
                     const std::string& message) {
  test::ChildProcess p(exe, args);
  const int code = p.wait();
  const std::string err = p.err();
  SCOPED_TRACE(exe + " " + args.front() + " " + args.at(1) + "\nstderr:\n" + err);
  EXPECT_EQ(code, 2);  // 128 + signal when it crashed
  EXPECT_EQ(p.out(), "");
  const std::vector<std::string> lines = non_empty_lines(err);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_THAT(lines[0], HasSubstr(prefix + message));
  EXPECT_THAT(err, Not(HasSubstr("terminate called")));
  EXPECT_THAT(err, Not(HasSubstr("Sanitizer")));
  EXPECT_THAT(err, Not(HasSubstr("runtime error")));
}

void expect_rejected_by_all(const std::vector<std::string>& tools, const std::string& path,
                            const std::string& message) {
  for (const std::string& tool : tools) {
    if (tool == "jointd") {
      expect_rejected(JOINTD_EXE, {"--check-config", path}, "config error: ", message);
      expect_rejected(JOINTD_EXE, {"--config", path}, "config error: ", message);
    } else if (tool == "jointsim") {
      expect_rejected(JOINTSIM_EXE, {"--config", path}, "jointsim: config error: ", message);
    } else if (tool == "jointd-simdrive") {
      expect_rejected(JOINTD_SIMDRIVE_EXE, {"--config", path, "--interface", "nonexistent0"},
                      "config error: ", message);
    } else {
      ADD_FAILURE() << "unknown tool '" << tool << "' in " << path;
    }
  }
}

class BadConfig : public ::testing::TestWithParam<Entry> {};

TEST_P(BadConfig, IsRejectedWithOneMessageNamingFileLineKeyAndWhatIsAllowed) {
  const Entry& e = GetParam();
  ASSERT_FALSE(e.expect.empty()) << e.path << ": no '# expect: ' line";
  ASSERT_FALSE(e.at.empty()) << e.path << ": no '# at: ' line";
  ASSERT_FALSE(e.tools.empty()) << e.path << ": no '# tools: ' line";
  expect_rejected_by_all(e.tools, e.path, e.path + ":" + e.at + ": " + e.expect);
}

std::string entry_name(const ::testing::TestParamInfo<Entry>& entry) {
  std::string name = std::filesystem::path(entry.param.path).stem().string();
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadConfig, ::testing::ValuesIn(corpus()), entry_name);

// What cannot be a committed file with a header: an empty one, a directory, a missing file, one
// that cannot be read. (jointd-simdrive's command line checks that --config names an existing
// file itself, with CLI11's exit code 105: not a config error.)
TEST(BadConfigFile, AnEmptyFileIsRejectedAtItsStart) {
  test::TempFile file("empty.yaml", "");
  expect_rejected_by_all({"jointd", "jointsim", "jointd-simdrive"}, file.path(),
                         file.path() + ":1:1: (top level): the file has no settings; expected a mapping of keys");
}

TEST(BadConfigFile, ADirectoryIsNoConfig) {
  const std::string dir =
      std::filesystem::temp_directory_path() / ("jointd-dir-" + std::to_string(::getpid()) + ".yaml");
  std::filesystem::create_directory(dir);
  expect_rejected_by_all({"jointd", "jointsim"}, dir, dir + ": is a directory, not a config file");
  std::filesystem::remove(dir);
}

TEST(BadConfigFile, AMissingFileIsNamed) {
  expect_rejected_by_all({"jointd", "jointsim"}, "/nonexistent/jointd.yaml",
                         "/nonexistent/jointd.yaml: cannot open the file");
}

TEST(BadConfigFile, AnUnreadableFileIsNamed) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  test::TempFile file("unreadable.yaml", "controller: combined\n");
  ASSERT_EQ(::chmod(file.path().c_str(), 0), 0);
  expect_rejected_by_all({"jointd", "jointsim"}, file.path(), file.path() + ": cannot open the file");
}

}  // namespace
}  // namespace jointd
