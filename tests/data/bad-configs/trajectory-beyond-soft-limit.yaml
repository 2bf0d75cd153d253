# expect: joints[0].trajectory.moves[0].target_rad: the target 1.6 rad is above limits.max_position_rad 1.5: the run would stop with a position_limit fault; allowed: positions within [-0.5, 1.5]
# at: 14:16
# tools: jointd jointsim
# a target beyond the soft limit: refused at load, not a position_limit fault (exit 6) mid-move
controller: combined
control_period_s: 0.001
backend: sim
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {min_position_rad: -0.5, max_position_rad: 1.5}
    trajectory:
      moves: [{target_rad: 1.6, duration_s: 1.0}]
