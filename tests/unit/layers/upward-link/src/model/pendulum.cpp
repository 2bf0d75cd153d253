#include "model/pendulum.hpp"
