# expect: joints: the run is 15000003185 ticks (1.5e+06 s at 0.0001 s) x 1 joint(s) = 1.5e+10 trajectory samples; allowed: at most 33554432 (precomputed at start-up, 72 bytes each): shorten the moves or hold_s, or lengthen control_period_s
# at: 9:1
# tools: jointd jointsim
# durations that are each in range but make a run far too long to precompute
controller: combined
control_period_s: 0.0001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1000000}]}
