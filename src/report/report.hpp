#pragma once
// `jointsim report`: runs every section of a report list (config/report.yaml,
// config/report_config.hpp) on the offline simulator and writes, into one folder, a markdown
// document per `document` named in the list (DIR/<document>.md: each section's table and figure
// links) with the figures beside it (PNG, and the CSV and gnuplot script behind each).
// Deterministic: the same configs give the same tables. Not real-time; throws ConfigError or
// std::runtime_error.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace jointd {

/// Writes the report; `progress` gets one line per section. Returns the documents written.
std::vector<std::filesystem::path> write_report(const std::string& sections_path, const std::filesystem::path& out_dir,
                                                std::ostream& progress);

}  // namespace jointd
