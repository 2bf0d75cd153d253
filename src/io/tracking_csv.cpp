#include "io/tracking_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace jointd {

void write_tracking_csv_columns(std::FILE* f, double time_s, std::size_t joint, double desired_rad, double position_rad,
                                double velocity_rad_s, double feedforward_nm, double feedback_nm, double torque_nm) {
  std::fprintf(f, "%.6f,%zu,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g", time_s, joint, desired_rad, position_rad,
               velocity_rad_s, position_rad - desired_rad, feedforward_nm, feedback_nm, torque_nm);
}

namespace {

constexpr std::size_t kColumns = 9;

std::array<std::string_view, kColumns> split_columns(std::string_view line, std::size_t& found) {
  std::array<std::string_view, kColumns> fields{};
  found = 0;
  while (found < kColumns) {
    const std::size_t comma = line.find(',');
    fields[found++] = line.substr(0, comma);
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return fields;
}

}  // namespace

std::vector<TrackingCsvRow> read_tracking_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const std::array<std::string_view, kColumns> expected = [] {
    std::size_t n = 0;
    return split_columns(kTrackingCsvColumns, n);
  }();
  auto fail = [&](std::size_t line, const std::string& message) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + message);
  };

  std::string text;
  // A flight record (loop/flight_recorder.hpp) starts with '#' comment lines before the header.
  std::size_t header_line = 1;
  bool have_header = false;
  while ((have_header = static_cast<bool>(std::getline(in, text))) && !text.empty() && text.front() == '#')
    ++header_line;
  if (!have_header) fail(header_line, "empty file: expected the header " + std::string(kTrackingCsvColumns));
  if (!text.empty() && text.back() == '\r') text.pop_back();
  std::size_t found = 0;
  const auto header = split_columns(text, found);
  for (std::size_t c = 0; c < kColumns; ++c) {
    if (c >= found)
      fail(header_line, "missing column '" + std::string(expected[c]) + "' (the header must start with " +
                            std::string(kTrackingCsvColumns) + ")");
    if (header[c] != expected[c])
      fail(header_line, "column " + std::to_string(c + 1) + " is '" + std::string(header[c]) + "', expected '" +
                            std::string(expected[c]) + "' (the header must start with " +
                            std::string(kTrackingCsvColumns) + ")");
  }

  std::vector<TrackingCsvRow> rows;
  for (std::size_t line = header_line + 1; std::getline(in, text); ++line) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    const auto fields = split_columns(text, found);
    if (found < kColumns)
      fail(line, "expected at least " + std::to_string(kColumns) + " fields, got " + std::to_string(found));
    std::array<double, kColumns> v{};
    for (std::size_t c = 0; c < kColumns; ++c) {
      const std::string_view f = fields[c];
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v[c]);
      if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v[c]))
        fail(line, std::string(expected[c]) + ": '" + std::string(f) + "' is not a finite number");
    }
    if (v[1] < 0 || v[1] != std::floor(v[1]))
      fail(line, "joint: '" + std::string(fields[1]) + "' is not a joint index");
    rows.push_back({v[0], static_cast<std::size_t>(v[1]), v[2], v[3], v[4], v[5], v[6], v[7], v[8]});
  }
  return rows;
}

}  // namespace jointd
