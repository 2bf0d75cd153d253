# expect: waypoints[0]: waypoint 0 (t_s 0.5): the first waypoint's t_s is 0.5; allowed: 0 (where the arm is when it starts)
# at: 20:5
# tools: jointd jointsim
# waypoints start at t_s 0, where the arm is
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
  - {t_s: 0.5, positions_rad: [0.0, 0.0]}
  - {t_s: 2.0, positions_rad: [0.5, 0.2]}
