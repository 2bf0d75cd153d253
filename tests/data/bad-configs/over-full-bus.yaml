# expect: can: bus can0: 3 drives at 1000 Hz, 1 Mbit/s: cycle
# at: 9:1
# tools: jointd jointsim
# three default-mapped drives on one real 1 Mbit/s bus at 1 kHz: 106 % of the period
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: can0}
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: elbow
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
  - name: wrist
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
