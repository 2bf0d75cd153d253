# expect: joints[0].drive.eds: tests/data/bad-configs/eds/no-such-drive.eds: cannot be read (expected the drive's EDS file, CiA 306)
# at: 15:61
# tools: jointd jointsim
# drive.eds names a file that is not there (relative to this file)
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
    drive: {node_id: 1, increments_per_revolution: 1048576, eds: eds/no-such-drive.eds}
