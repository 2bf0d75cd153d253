#pragma once
// Iterative learning on the offline simulator: the run's move is repeated run.learning.repetitions
// times, each repetition from rest at the trajectory's start (the arm is brought back between
// repetitions), and after each one every joint's correction table learns from its error
// (control/iterative_learning.hpp). Not real-time; allocates.

#include "sim/simulator.hpp"

namespace jointd {

/// The last repetition's result, with each joint's E_max per repetition in repetition_e_max_rad.
/// Precondition: run.learning.enabled().
SimResult simulate_learning(const SimRun& run, bool record_ticks);

/// simulate_learning when the run learns, simulate otherwise.
SimResult simulate_run(const SimRun& run, bool record_ticks);

}  // namespace jointd
