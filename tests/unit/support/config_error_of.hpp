#pragma once
// Config tests: the message of the ConfigError a reading throws, for tests that check each
// refusal's text (file:line:column, key path, what is allowed).

#include <string>
#include <utility>

#include "config/config_error.hpp"

namespace jointd::test {

/// The message of the ConfigError that `read()` throws, or "(no error)" when it throws none.
template <typename Read>
std::string config_error_of(Read&& read) {
  try {
    std::forward<Read>(read)();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace jointd::test
