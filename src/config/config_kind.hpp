#pragma once
// Which program reads a config file, told from its top-level keys, so that a file given to the
// wrong program is named for what it is ("this is a jointd-simdrive config, read by
// jointd-simdrive --config") rather than reported as a jointd config missing its keys.
// Start-up only.

#include <optional>
#include <string>
#include <string_view>

namespace jointd {

enum class ConfigKind {
  jointd,      ///< backend (or controller, control_period_s, joints: one of them may be misspelled)
  simulation,  ///< jointsim --config: scenarios
  report,      ///< jointsim report --sections: sections
  simdrive,    ///< jointd-simdrive --config: period_s, profile, behaviour or nodes
};

/// What the kind is called in messages ("a jointsim simulation config") and the command that
/// reads it ("jointsim --config").
std::string_view describe(ConfigKind kind);
std::string_view program_of(ConfigKind kind);

/// The kind of the config file at `path`, or nullopt when its top-level keys show none (then the
/// caller reads it as its own kind, whose reader names what is wrong). Throws ConfigError for a
/// file that is no YAML mapping.
std::optional<ConfigKind> config_kind(const std::string& path);

/// Throws ConfigError at the key that shows the kind when the file at `path` is a config of
/// another kind than `expected`, naming the program that reads it.
void expect_config_kind(const std::string& path, ConfigKind expected);

}  // namespace jointd
