# expect: backend: this is a jointd config, read by jointd --config, not a jointd-simdrive config; allowed: run it with jointd --config, or give jointd-simdrive --config a jointd-simdrive config (docs/config.md)
# at: 8:1
# tools: jointd-simdrive
# a jointd config given to the simulated drive (it said "faults: expected a list, got a mapping")
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
faults: {controlled_stop_s: 0.5}
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
