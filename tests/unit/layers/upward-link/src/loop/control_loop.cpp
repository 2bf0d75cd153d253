#include "loop/control_loop.hpp"
