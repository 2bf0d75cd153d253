#pragma once
// The one exception type of the CAN layer, thrown only while setting up (opening a socket): the
// message names the interface and what to do about it. Per-frame calls report status values.

#include <stdexcept>

namespace jointd::can {

class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace jointd::can
