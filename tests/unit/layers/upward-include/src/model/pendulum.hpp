#pragma once
// A made-up tree for scripts/check-layers (tests/unit/CMakeLists.txt): an upward include.
#include "loop/control_loop.hpp"
