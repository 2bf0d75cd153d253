# expect: joints[1].drive: node_id 1 is already the drive of joint 'shoulder' (joints[0]); allowed: one joint per drive
# at: 21:5
# tools: jointd jointsim
# two joints on one drive
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: vcan0}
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
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
