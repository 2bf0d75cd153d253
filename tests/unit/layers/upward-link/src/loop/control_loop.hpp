#pragma once
#include "model/pendulum.hpp"
