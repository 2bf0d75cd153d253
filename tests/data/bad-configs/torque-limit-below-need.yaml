# expect: joints[0].limits.max_torque_nm: the trajectory needs 27.21 N·m
# at: 12:14
# tools: jointd
# the paper's T = 0.5 s move needs 27 N·m; the limit is 10 and time-scaling is off
controller: combined
control_period_s: 0.001
backend: sim
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 0.5}]}
