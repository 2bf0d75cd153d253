# expect: joints: expected 1 to 8 joints, got 9
# at: 11:3
# tools: jointd jointsim
# nine joints (at most 8)
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: vcan0}
joints:
  - name: j1
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j2
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j3
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j4
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 4, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j5
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 5, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j6
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 6, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j7
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 7, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j8
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 8, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: j9
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 9, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
