# expect: joints[0].trajectory.initial_position_rad: the initial position 2.5 rad is above limits.max_position_rad 2: the run would stop with a position_limit fault; allowed: positions within [-2, 2]
# at: 15:18
# tools: jointd jointsim
# a start beyond the soft limit is that, not a torque problem (it was "the trajectory needs 107.8 N·m")
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 20.0, min_position_rad: -2.0, max_position_rad: 2.0}
    trajectory: {initial_position_rad: 2.5, moves: [{target_rad: 1.0, duration_s: 0.3}]}
