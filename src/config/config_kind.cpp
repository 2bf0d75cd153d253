#include "config/config_kind.hpp"

#include <array>
#include <utility>

#include "config/yaml_reader.hpp"

namespace jointd {

namespace {

// The keys that show each kind, in order; the first found names it. A jointd config has
// `backend` (a jointd config may have `joints` too, a simdrive config has no `backend`), and is
// also told by its other required keys last, so that a misspelled backend still leaves it one.
struct KindKeys {
  ConfigKind kind;
  std::array<std::string_view, 4> keys;
};
constexpr std::array<KindKeys, 5> kKindKeys{{
    {ConfigKind::jointd, {"backend"}},
    {ConfigKind::simulation, {"scenarios"}},
    {ConfigKind::report, {"sections"}},
    {ConfigKind::simdrive, {"period_s", "profile", "behaviour", "nodes"}},
    {ConfigKind::jointd, {"controller", "control_period_s", "joints"}},
}};

// The kind and the key that shows it.
std::optional<std::pair<ConfigKind, std::string_view>> find_kind(const YamlMap& root) {
  for (const KindKeys& k : kKindKeys)
    for (std::string_view key : k.keys)
      if (!key.empty() && root.has(key)) return std::pair{k.kind, key};
  return std::nullopt;
}

}  // namespace

std::string_view describe(ConfigKind kind) {
  switch (kind) {
    case ConfigKind::jointd: return "a jointd config";
    case ConfigKind::simulation: return "a jointsim simulation config";
    case ConfigKind::report: return "a jointsim report config";
    case ConfigKind::simdrive: return "a jointd-simdrive config";
  }
  return "a config";
}

std::string_view program_of(ConfigKind kind) {
  switch (kind) {
    case ConfigKind::jointd: return "jointd --config";
    case ConfigKind::simulation: return "jointsim --config";
    case ConfigKind::report: return "jointsim report --sections";
    case ConfigKind::simdrive: return "jointd-simdrive --config";
  }
  return "";
}

std::optional<ConfigKind> config_kind(const std::string& path) {
  const auto found = find_kind(load_yaml_file(path));
  if (!found) return std::nullopt;
  return found->first;
}

void expect_config_kind(const std::string& path, ConfigKind expected) {
  // A reading of its own, so that the keys looked for do not become allowed keys of the caller's.
  const YamlMap root = load_yaml_file(path);
  const auto found = find_kind(root);
  if (!found || found->first == expected) return;
  const std::string other(program_of(found->first));
  root.fail(found->second, "this is " + std::string(describe(found->first)) + ", read by " + other + ", not " +
                               std::string(describe(expected)) + "; allowed: run it with " + other + ", or give " +
                               std::string(program_of(expected)) + " " + std::string(describe(expected)) +
                               " (docs/config.md)");
}

}  // namespace jointd
