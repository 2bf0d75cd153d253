#include "config/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ios>
#include <optional>
#include <sstream>

namespace jointd {

namespace {

std::string describe_node(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing (null)";
    default: return "an undefined value";
  }
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The key node of `key` in mapping `map`, or an undefined node.
YAML::Node find_key(const YAML::Node& map, std::string_view key) {
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->first;
  return YAML::Node(YAML::NodeType::Undefined);
}

double read_number(const YAML::Node& v, const YamlLocation& where, const Range& allowed) {
  double d = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, d))
    where.fail(v.Mark(), "expected a number, got " + describe_node(v) + "; allowed: " + allowed.describe());
  if (!allowed.contains(d))
    where.fail(v.Mark(), "value " + describe_node(v) + " is out of range; allowed: " + allowed.describe());
  return d;
}

std::int64_t read_integer(const YAML::Node& v, const YamlLocation& where, std::int64_t min, std::int64_t max) {
  const std::string allowed = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  long long i = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, i))
    where.fail(v.Mark(), "expected an integer, got " + describe_node(v) + "; allowed: " + allowed);
  if (i < min || i > max) where.fail(v.Mark(), "value " + describe_node(v) + " is out of range; allowed: " + allowed);
  return i;
}

// Whether `longer` is `shorter` with a unit suffix: "target_rad" of "target", "duration_s" of
// "duration" (one more '_'-separated word, itself without '_').
bool adds_unit_suffix(std::string_view shorter, std::string_view longer) {
  if (shorter.empty() || longer.size() < shorter.size() + 2 || !longer.starts_with(shorter)) return false;
  const std::string_view suffix = longer.substr(shorter.size());
  return suffix[0] == '_' && suffix.find('_', 1) == std::string_view::npos;
}

// The known name closest to `name`, when it is close enough to be a typo of it: at most 2 edits,
// and fewer than half the name's length (so that "a" is no typo of "b"), or the name without
// (or with) its unit suffix. Ties: the first in order; a typo before a suffix.
std::string closest_name(const std::string& name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d > 0 && d < best_distance && 2 * d < std::max(name.size(), k.size())) {
      best = k;
      best_distance = d;
    }
  }
  if (best.empty())
    for (const std::string& k : known)
      if (adds_unit_suffix(name, k) || adds_unit_suffix(k, name)) return k;
  return best;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& known) {
  const std::string guess = closest_name(name, known);
  return guess.empty() ? "" : "; did you mean '" + guess + "'?";
}

std::string read_choice(const YAML::Node& v, const YamlLocation& where, const std::vector<std::string>& choices) {
  if (v.IsScalar())
    for (const auto& c : choices)
      if (v.Scalar() == c) return c;
  where.fail(v.Mark(), "value " + describe_node(v) + " is not allowed; allowed: one of " + join(choices) +
                           (v.IsScalar() ? did_you_mean(v.Scalar(), choices) : ""));
}

// The first tab of the file, up to the line of a syntax error (`error`), that is not in a comment:
// yaml-cpp reports a tab as the structure error it causes ("illegal block entry" a column later,
// "end of map not found"), which does not say that the tab is the mistake.
std::optional<YAML::Mark> first_tab(const std::string& path, const YAML::Mark& error) {
  std::ifstream in(path);
  std::string line;
  for (int number = 0; std::getline(in, line) && (error.is_null() || number <= error.line); ++number) {
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos || line.find('#') < tab) continue;
    YAML::Mark mark;
    mark.line = number;
    mark.column = static_cast<int>(tab);
    return mark;
  }
  return std::nullopt;
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? v <= min : v < min) return false;
  if (max_exclusive ? v >= max : v > max) return false;
  return true;
}

std::string Range::describe() const {
  std::ostringstream s;
  s.precision(12);
  s << "a finite number";
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max)
    s << " in " << (min_exclusive ? "(" : "[") << min << ", " << max << (max_exclusive ? ")" : "]");
  else if (has_min)
    s << (min_exclusive ? " > " : " >= ") << min;
  else if (has_max)
    s << (max_exclusive ? " < " : " <= ") << max;
  return s.str();
}

YamlLocation YamlLocation::child(std::string_view key) const {
  return {file_, path_.empty() ? std::string(key) : path_ + "." + std::string(key)};
}

YamlLocation YamlLocation::element(std::size_t index) const {
  return {file_, path_ + "[" + std::to_string(index) + "]"};
}

void YamlLocation::fail(const YAML::Mark& mark, const std::string& message) const {
  std::ostringstream s;
  s << *file_;
  if (!mark.is_null()) s << ':' << mark.line + 1 << ':' << mark.column + 1;
  s << ": " << (path_.empty() ? "(top level)" : path_) << ": " << message;
  throw ConfigError(s.str());
}

YamlMap::YamlMap(const YAML::Node& node, YamlLocation where)
    : node_(node), where_(std::move(where)), mark_(node.Mark()) {
  if (!node_.IsMap()) where_.fail(mark_, "expected a mapping of keys, got " + describe_node(node_));
  std::set<std::string, std::less<>> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) where_.fail(it->first.Mark(), "keys must be plain names");
    if (!seen.insert(it->first.Scalar()).second)
      where_.child(it->first.Scalar()).fail(it->first.Mark(), "duplicate key; allowed: each key once in a mapping");
  }
}

bool YamlMap::has(std::string_view key) const {
  known_.emplace(key);
  return find_key(node_, key).IsDefined();
}

bool YamlMap::is_map(std::string_view key) const {
  if (!has(key)) return false;
  const YAML::Node& cnode = node_;
  return cnode[std::string(key)].IsMap();
}

YAML::Node YamlMap::value(std::string_view key) {
  if (!has(key)) {
    // A key of the file that is no key of this map and a typo of the missing one: the mistake
    // is at that key's line, and it is the same "unknown key" finish() would report.
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string& k = it->first.Scalar();
      if (!known_.contains(k) && closest_name(k, {std::string(key)}) == key)
        where_.child(k).fail(it->first.Mark(), "unknown key '" + k + "'" + did_you_mean(k, {std::string(key)}) +
                                                   " (a required key, not given)");
    }
    where_.fail(mark_, "missing required key '" + std::string(key) + "'");
  }
  read_.emplace(key);
  const YAML::Node& cnode = node_;
  return cnode[std::string(key)];
}

void YamlMap::fail(std::string_view key, const std::string& message) const {
  const YAML::Node k = find_key(node_, key);
  where_.child(key).fail(k.IsDefined() ? k.Mark() : mark_, message);
}

double YamlMap::number(std::string_view key, const Range& allowed) {
  return read_number(value(key), where_.child(key), allowed);
}

double YamlMap::number_or(std::string_view key, double fallback, const Range& allowed) {
  return has(key) ? number(key, allowed) : fallback;
}

std::int64_t YamlMap::integer(std::string_view key, std::int64_t min, std::int64_t max) {
  return read_integer(value(key), where_.child(key), min, max);
}

std::int64_t YamlMap::integer_or(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max) {
  return has(key) ? integer(key, min, max) : fallback;
}

bool YamlMap::boolean_or(std::string_view key, bool fallback) {
  if (!has(key)) return fallback;
  const YAML::Node v = value(key);
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
    where_.child(key).fail(v.Mark(), "expected true or false, got " + describe_node(v));
  return b;
}

std::string YamlMap::string(std::string_view key) {
  const YAML::Node v = value(key);
  if (!v.IsScalar()) where_.child(key).fail(v.Mark(), "expected a string, got " + describe_node(v));
  return v.Scalar();
}

std::string YamlMap::string_or(std::string_view key, std::string fallback) { return has(key) ? string(key) : fallback; }

std::string YamlMap::choice(std::string_view key, const std::vector<std::string>& choices) {
  return read_choice(value(key), where_.child(key), choices);
}

std::string YamlMap::choice_or(std::string_view key, std::string fallback, const std::vector<std::string>& choices) {
  return has(key) ? choice(key, choices) : fallback;
}

YamlMap YamlMap::map(std::string_view key) { return YamlMap(value(key), where_.child(key)); }

YamlList YamlMap::list(std::string_view key) { return YamlList(value(key), where_.child(key)); }

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

void YamlMap::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string& k = it->first.Scalar();
    if (read_.contains(k)) continue;
    const std::vector<std::string> known(known_.begin(), known_.end());
    where_.child(k).fail(it->first.Mark(), "unknown key '" + k + "'; allowed: " + join(known) + did_you_mean(k, known));
  }
}

YamlList::YamlList(const YAML::Node& node, YamlLocation where) : node_(node), where_(std::move(where)) {
  if (!node_.IsSequence()) where_.fail(node_.Mark(), "expected a list, got " + describe_node(node_));
}

YamlMap YamlList::map(std::size_t index) const { return YamlMap(node_[index], where_.element(index)); }

std::string YamlList::choice(std::size_t index, const std::vector<std::string>& choices) const {
  return read_choice(node_[index], where_.element(index), choices);
}

std::int64_t YamlList::integer(std::size_t index, std::int64_t min, std::int64_t max) const {
  return read_integer(node_[index], where_.element(index), min, max);
}

double YamlList::number(std::size_t index, const Range& allowed) const {
  return read_number(node_[index], where_.element(index), allowed);
}

YamlMap load_yaml_file(const std::string& path) {
  auto file = std::make_shared<const std::string>(path);
  // A directory opens as a stream and fails only when read, with an std::ios_base::failure.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, not a config file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the file");
  } catch (const YAML::DeepRecursion& e) {  // its own message says "bad file"
    YamlLocation(file, "").fail(e.mark, "not valid YAML: nested too deeply (the parser stops at depth " +
                                            std::to_string(e.depth()) + "); allowed: fewer levels");
  } catch (const YAML::Exception& e) {
    if (const std::optional<YAML::Mark> tab = first_tab(path, e.mark))
      YamlLocation(file, "").fail(*tab,
                                  "not valid YAML: a tab; allowed: spaces (YAML does not allow tabs for "
                                  "indentation)");
    YamlLocation(file, "").fail(e.mark, "not valid YAML: " + e.msg);
  } catch (const std::ios_base::failure& e) {
    throw ConfigError(path + ": cannot read the file (" + e.code().message() + ")");
  }
  // An empty document (no content, or only comments) has no position: it is the file's start.
  if (root.IsNull() && root.Mark().is_null())
    YamlLocation(file, "").fail(YAML::Mark(), "the file has no settings; expected a mapping of keys");
  return YamlMap(root, YamlLocation(file, ""));
}

}  // namespace jointd
