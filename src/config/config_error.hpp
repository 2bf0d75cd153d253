#pragma once
// The one exception type of configuration loading. Its message is complete and meant for the
// user: "FILE:LINE:COLUMN: KEY.PATH: what is wrong; allowed: what would be right".

#include <stdexcept>

namespace jointd {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace jointd
