# expect: joints[0].drive: node_id 127 is jointd's own (can.master_node_id, its heartbeat's); allowed: any other node-ID, or set can.master_node_id
# at: 15:5
# tools: jointd jointsim
# a drive at the node-ID jointd's heartbeat uses by default
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: vcan0}
joints:
  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    limits: {max_torque_nm: 10.0}
    drive: {node_id: 127, increments_per_revolution: 1048576}
