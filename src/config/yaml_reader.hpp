#pragma once
// Typed, validated reading of a YAML document. Every failure throws ConfigError naming the
// file, line and column, the key path, the bad value and what is allowed. A mapping rejects
// keys it was never asked for (finish()) and duplicate keys, so typos cannot pass silently.
// Start-up only.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_error.hpp"

namespace jointd {

/// Allowed interval of a number; both ends inclusive unless marked exclusive.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe() const;
};

class YamlMap;
class YamlList;

/// Where a node is: the file and the key path, for messages.
class YamlLocation {
 public:
  YamlLocation(std::shared_ptr<const std::string> file, std::string path)
      : file_(std::move(file)), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  YamlLocation child(std::string_view key) const;
  YamlLocation element(std::size_t index) const;
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const;

 private:
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

class YamlMap {
 public:
  YamlMap(const YAML::Node& node, YamlLocation where);

  bool has(std::string_view key) const;
  /// Whether the key is present and a mapping (a key whose value may be a name or a mapping).
  bool is_map(std::string_view key) const;
  double number(std::string_view key, const Range& allowed);
  double number_or(std::string_view key, double fallback, const Range& allowed);
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  bool boolean_or(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string_or(std::string_view key, std::string fallback);
  /// A string that must be one of `choices`.
  std::string choice(std::string_view key, const std::vector<std::string>& choices);
  std::string choice_or(std::string_view key, std::string fallback, const std::vector<std::string>& choices);
  YamlMap map(std::string_view key);
  YamlList list(std::string_view key);
  /// Accepts the key, if present, without reading it (a block that only holds YAML anchors).
  void ignore(std::string_view key) {
    known_.emplace(key);
    read_.emplace(key);
  }

  /// Rejects the first key that was never read, listing the keys this map was asked for; a key
  /// close to one of them (edit distance 1 or 2, less than half its length, or the same name
  /// without or with its unit suffix: target for target_rad) also gets "did you mean 'x'?". A
  /// required key that is missing while such a typo of it is present fails the same way, at the
  /// typo's line.
  void finish() const;
  /// Fails at the key's position (or the map's when absent).
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  const YamlLocation& where() const { return where_; }
  const YAML::Mark& mark() const { return mark_; }

 private:
  YAML::Node value(std::string_view key);  // marks the key as read; throws when missing

  YAML::Node node_;
  YamlLocation where_;
  YAML::Mark mark_;
  std::set<std::string, std::less<>> read_;
  mutable std::set<std::string, std::less<>> known_;  // every key asked for (has, read, ignore)
};

class YamlList {
 public:
  YamlList(const YAML::Node& node, YamlLocation where);
  std::size_t size() const { return node_.size(); }
  YamlMap map(std::size_t index) const;
  /// Whether the element is a mapping (a list whose elements may be a value or a mapping).
  bool is_map(std::size_t index) const { return node_[index].IsMap(); }
  /// Element as a string that must be one of `choices`.
  std::string choice(std::size_t index, const std::vector<std::string>& choices) const;
  std::int64_t integer(std::size_t index, std::int64_t min, std::int64_t max) const;
  double number(std::size_t index, const Range& allowed) const;
  [[noreturn]] void fail(const std::string& message) const { where_.fail(node_.Mark(), message); }
  /// Fails at element `index`'s position, its path list[index].
  [[noreturn]] void fail_at(std::size_t index, const std::string& message) const {
    where_.element(index).fail(node_[index].Mark(), message);
  }

 private:
  YAML::Node node_;
  YamlLocation where_;
};

/// A row of a choice's table: the name in the file and the value it reads as.
template <typename Enum>
struct NamedValue {
  std::string_view name;
  Enum value;
};

/// A string at `key` that must be one of `table`'s names (the message lists them), as its value.
template <typename Enum, std::size_t N>
Enum enum_choice(YamlMap& map, std::string_view key, const std::array<NamedValue<Enum>, N>& table) {
  std::vector<std::string> names;
  for (const NamedValue<Enum>& row : table) names.emplace_back(row.name);
  const std::string name = map.choice(key, names);  // one of the names: the row is found
  return std::find_if(table.begin(), table.end(), [&](const NamedValue<Enum>& row) { return row.name == name; })->value;
}

template <typename Enum, std::size_t N>
Enum enum_choice_or(YamlMap& map, std::string_view key, Enum fallback, const std::array<NamedValue<Enum>, N>& table) {
  return map.has(key) ? enum_choice(map, key, table) : fallback;
}

/// Levenshtein distance (insertions, deletions, substitutions; each 1) between two keys.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// Parses the file; YAML syntax errors and unreadable files become ConfigError.
YamlMap load_yaml_file(const std::string& path);

}  // namespace jointd
