#pragma once
#include "util/monotonic_clock.hpp"
