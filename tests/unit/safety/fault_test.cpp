#include "safety/fault.hpp"
#include "safety/exit_code.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace jointd {
namespace {

TEST(Fault, EveryKindHasAUniqueNameThatParsesBack) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    EXPECT_TRUE(names.insert(to_string(kind)).second) << to_string(kind);
    EXPECT_EQ(fault_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_FALSE(fault_kind_from_string("following-error"));
  for (FaultReaction r : {FaultReaction::quick_stop, FaultReaction::disable, FaultReaction::controlled_stop})
    EXPECT_EQ(fault_reaction_from_string(to_string(r)), r);
  EXPECT_FALSE(fault_reaction_from_string("brake"));
}

TEST(Fault, ExitCodesGroupTheFaults) {
  EXPECT_EQ(exit_code(FaultKind::stop_requested), kExitOk);
  EXPECT_EQ(exit_code(FaultKind::overrun), kExitOverrunFault);
  for (FaultKind k : {FaultKind::drive_fault, FaultKind::drive_left_operation, FaultKind::drive_not_following,
                      FaultKind::drive_rebooted})
    EXPECT_EQ(exit_code(k), kExitDriveFault);
  for (FaultKind k :
       {FaultKind::feedback_lost, FaultKind::feedback_stale, FaultKind::heartbeat_lost, FaultKind::bus_off,
        FaultKind::bus_error_passive, FaultKind::tx_queue_full, FaultKind::controller_overflow})
    EXPECT_EQ(exit_code(k), kExitBusFault);
  for (FaultKind k : {FaultKind::position_limit, FaultKind::velocity_limit, FaultKind::following_error,
                      FaultKind::command_not_finite})
    EXPECT_EQ(exit_code(k), kExitLimitFault);
}

TEST(Fault, ControlledStopOnlyWhereFeedbackAndCommandsStillWork) {
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    const ExitCode e = exit_code(kind);
    EXPECT_EQ(allows_controlled_stop(kind), e != kExitBusFault && e != kExitDriveFault) << to_string(kind);
    // The defaults never ask for what is impossible.
    if (!allows_controlled_stop(kind)) {
      EXPECT_NE(default_reaction(kind), FaultReaction::controlled_stop);
    }
  }
}

// One row of docs/faults.md's fault table, as the doc states it.
struct DocRow {
  std::string reaction;
  int exit = -1;
  int line = 0;
};

std::string trimmed(std::string s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// A markdown table row's cells (escaped pipes, \|, stay inside their cell).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {  // past the leading '|'
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      out.push_back(trimmed(cell));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

// `name` -> name; anything else (a row that is not a fault of the code, such as a crash) -> "".
std::string code_name(const std::string& cell) {
  if (cell.size() < 3 || cell.front() != '`' || cell.back() != '`') return "";
  const std::string name = cell.substr(1, cell.size() - 2);
  return name.find('`') == std::string::npos ? name : "";
}

// The table under "## The table" in docs/faults.md (the spec of the defaults), by fault name.
// Found by its header's column names, so that columns may be added or moved.
std::map<std::string, DocRow> documented_fault_table() {
  const char* const path = "docs/faults.md";  // the tests run in the source tree
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::map<std::string, DocRow> rows;
  std::string line;
  int number = 0;
  bool in_section = false;
  std::size_t fault_col = 0, reaction_col = 0, exit_col = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("## ", 0) == 0) {
      if (in_section) break;  // the next section
      in_section = line == "## The table";
      continue;
    }
    if (!in_section || line.rfind("|", 0) != 0) {
      if (header_seen && in_section && !rows.empty()) break;  // the table ended
      continue;
    }
    const std::vector<std::string> c = cells(line);
    if (!header_seen) {
      const auto column = [&c](const char* title) {
        return static_cast<std::size_t>(std::find(c.begin(), c.end(), title) - c.begin());
      };
      fault_col = column("fault");
      reaction_col = column("default reaction");
      exit_col = column("exit");
      header_seen = std::max({fault_col, reaction_col, exit_col}) < c.size();
      continue;
    }
    if (c.size() <= std::max({fault_col, reaction_col, exit_col}) || c[fault_col].starts_with("---")) continue;
    const std::string name = code_name(c[fault_col]);
    if (name.empty()) continue;  // e.g. "jointd crashes or is killed": no row of the code
    DocRow row{code_name(c[reaction_col]), -1, number};
    std::istringstream exit_text(c[exit_col]);
    exit_text >> row.exit;
    EXPECT_TRUE(rows.emplace(name, row).second) << path << ":" << number << ": " << name << " listed twice";
  }
  EXPECT_TRUE(header_seen) << path
                           << ": no table with columns 'fault', 'default reaction', 'exit' under '## The table'";
  return rows;
}

// docs/faults.md is the spec: every fault of the code has its row there with the same default
// reaction and exit code, and every row there is a fault of the code. Rows are read from both
// sides, so a fault added to one and not the other fails here.
TEST(FaultSettings, StartsFromTheDefaultTable) {
  const std::map<std::string, DocRow> doc = documented_fault_table();
  ASSERT_FALSE(doc.empty());
  const FaultSettings f;
  for (std::size_t i = 0; i < kFaultKindCount; ++i) {
    const auto kind = static_cast<FaultKind>(i);
    const std::string name(to_string(kind));
    EXPECT_EQ(f.reaction(kind), default_reaction(kind)) << name;
    const auto it = doc.find(name);
    if (it == doc.end()) {
      ADD_FAILURE() << name << " has no row in docs/faults.md's table";
      continue;
    }
    EXPECT_EQ(to_string(f.reaction(kind)), it->second.reaction)
        << name << ": default reaction in code vs docs/faults.md:" << it->second.line;
    EXPECT_EQ(static_cast<int>(exit_code(kind)), it->second.exit)
        << name << ": exit code in code vs docs/faults.md:" << it->second.line;
  }
  for (const auto& [name, row] : doc)
    EXPECT_TRUE(fault_kind_from_string(name))
        << "docs/faults.md:" << row.line << " lists " << name << ", which the code does not have";
  EXPECT_EQ(doc.size(), kFaultKindCount);
  EXPECT_EQ(f.auto_retries, 0u);
  EXPECT_EQ(f.stale_feedback_ticks, 0u);
}

}  // namespace
}  // namespace jointd
