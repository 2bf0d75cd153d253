#pragma once
// Config tests: jointd's config loaded from a text (through a temporary file, as a user's would
// be), and the ConfigError message it gives; sim_config_text.hpp writes the daemon tests' texts.

#include <string>

#include "config/daemon_config.hpp"
#include "support/config_error_of.hpp"
#include "support/sim_config_text.hpp"
#include "support/temp_file.hpp"

namespace jointd::test {

/// `file_name` is the temporary file's (messages name it).
inline DaemonConfig load_daemon_text(const std::string& text, const std::string& file_name) {
  TempFile f(file_name, text);
  return load_daemon_config(f.path());
}

/// The message of the ConfigError that loading `text` throws, or "(no error)".
inline std::string daemon_config_error_of(const std::string& text, const std::string& file_name) {
  return config_error_of([&] { load_daemon_text(text, file_name); });
}

}  // namespace jointd::test
