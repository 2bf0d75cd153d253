# expect: joints[0].drive.eds: tests/data/bad-configs/eds/statusword-not-mappable.eds: TPDO1 entry 1 [1A00sub1] maps 0x6041:00 (16 bits): [6041] '6041' is not PDO-mappable (PDOMapping=0) (docs/drives.md, "Checking the config against the EDS")
# at: 15:61
# tools: jointd jointsim
# the vendor's EDS says the statusword cannot go in a PDO: the default mapping cannot run on it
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
    drive: {node_id: 1, increments_per_revolution: 1048576, eds: eds/statusword-not-mappable.eds}
