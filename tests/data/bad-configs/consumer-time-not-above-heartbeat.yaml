# expect: can.drive_consumer_time_ms: value 100 is not above master_heartbeat_ms (100): every drive would stop between two heartbeats; allowed: 0 (off) or > 100 (3 × is the default)
# at: 12:3
# tools: jointd jointsim
# the drive's consumer time equal to the master's heartbeat period
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can:
  interface: vcan0
  master_heartbeat_ms: 100
  drive_consumer_time_ms: 100
joints:
  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    limits: {max_torque_nm: 10.0}
    drive: {node_id: 1, increments_per_revolution: 1048576}
