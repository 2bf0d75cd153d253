#pragma once
// Does a trajectory fit the joint's torque limit? Start-up only (builds trajectory tables,
// allocates); not real-time safe. Used by config loading, before anything moves.
//
// needed = max_k |u_ff(t_k)|, the peak of the model's inverse-dynamics feedforward over the
// trajectory table (the same table, with the same HoldCompensation, that the loop will read).
// allowed = max_torque_nm − feedback_reserve_nm: the feedback's share is not predicted (with an
// exact model it is ~0; under modelling error it is whatever the PD needs), so it is a budget
// the user sets. needed > allowed is refused, unless the trajectory's torque_limit_policy asks
// for time-scaling (or for running it anyway, saturated).
//
// Time-scaling lengthens each move that does not fit, in order, to the shortest duration that
// does (start delays and dwells are kept). A sine-pulse move of duration T needs
// u_ff ≈ I·θ̈ + b·θ̇ + mgl_e·sin θ with θ̈ ∝ 1/T² and θ̇ ∝ 1/T while the path (so the gravity term) is
// the same: the peak falls monotonically with T towards the gravity torque of the path
// (verified on a grid of T in tests/unit/control/torque_feasibility_test.cpp). So the duration is
// found by bisection on the real table: the move's duration is doubled until the prefix of the
// trajectory up to that move fits, then bisected to a relative 1e-6. A limit below the torque
// the path needs at rest (gravity) cannot be met by any duration.

#include "control/joint_limits.hpp"
#include "model/pendulum.hpp"
#include "trajectory/trajectory_table.hpp"

namespace jointd {

enum class TorqueVerdict {
  fits,         ///< needed ≤ allowed: the trajectory runs as given
  scaled,       ///< it did not fit and was time-scaled (spec holds the slower trajectory)
  saturates,    ///< it does not fit and runs as given (policy saturate): the limiter will clip
  too_fast,     ///< it does not fit and the policy is refuse: refuse it
  unreachable,  ///< no duration fits (the limit is below the path's gravity torque): refuse it
};

struct TorqueFeasibility {
  TorqueVerdict verdict = TorqueVerdict::fits;
  double needed_nm = 0.0;         ///< peak |u_ff| of the trajectory as given
  double allowed_nm = 0.0;        ///< max_torque_nm − feedback_reserve_nm
  TrajectorySpec spec;            ///< the trajectory to run: as given, or time-scaled
  double scaled_needed_nm = 0.0;  ///< peak |u_ff| of spec (≤ allowed_nm unless refused)

  bool accepted() const noexcept { return verdict != TorqueVerdict::too_fast && verdict != TorqueVerdict::unreachable; }
};

/// Checks `spec` (with its torque_limit_policy and feedback_reserve_nm) against limits.max_torque_nm.
TorqueFeasibility check_torque_feasibility(const TrajectorySpec& spec, const PendulumParams& model,
                                           const JointLimits& limits, double period_s,
                                           HoldCompensation compensation = {});

}  // namespace jointd
