# expect: joints[0].trajectory.moves[0].target_rad: the target 45 rad is above limits.max_position_rad 2: the run would stop with a position_limit fault (moves[0].target_rad 45 is more than 2π: degrees by mistake? 45° is 0.785398 rad); allowed: positions within [-2, 2]
# at: 15:27
# tools: jointd jointsim
# a target in degrees: a position mistake with the hint, not a torque problem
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
    trajectory: {moves: [{target_rad: 45, duration_s: 1.0}]}
