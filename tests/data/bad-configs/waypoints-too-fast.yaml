# expect: waypoints[1]: between waypoint 1 (t_s 1) and 2 (t_s 1.5): joint shoulder: |θ̇_d| reaches 1.004 rad/s at t = 1.074 s, above limits.max_velocity_rad_s 1; allowed: waypoints within the joint's limits, further apart in time where the path is too fast
# at: 21:5
# tools: jointd jointsim
# a path faster than a joint's velocity limit between two waypoints names them, the joint and the value
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 20.0, max_velocity_rad_s: 1.0}
  - name: elbow
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
waypoints:
  - {t_s: 0.0, positions_rad: [0.0, 0.0]}
  - {t_s: 1.0, positions_rad: [0.5, 0.2]}
  - {t_s: 1.5, positions_rad: [1.0, 0.2]}
