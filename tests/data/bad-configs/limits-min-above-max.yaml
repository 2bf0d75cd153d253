# expect: joints[0].limits.max_position_rad: must be above min_position_rad; allowed: a finite number in (1, 100]
# at: 12:37
# tools: jointd
# soft limits the wrong way round
controller: combined
control_period_s: 0.001
backend: sim
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {min_position_rad: 1.0, max_position_rad: 0.5}
    trajectory: {moves: [{target_rad: 0.8, duration_s: 1.0}]}
