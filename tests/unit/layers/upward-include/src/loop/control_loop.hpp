#pragma once
#include "hal/joint_bus.hpp"
#include "model/pendulum.hpp"
