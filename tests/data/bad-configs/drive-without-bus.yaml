# expect: joints[1].drive.bus: missing; allowed: left, right
# at: 24:12
# tools: jointd jointsim
# two buses, and a joint that does not say which one it is on
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can:
  buses:
    - {name: left, interface: can0}
    - {name: right, interface: can1}
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 1, increments_per_revolution: 1048576, bus: left}
    limits: {max_torque_nm: 10.0}
  - name: elbow
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0}
