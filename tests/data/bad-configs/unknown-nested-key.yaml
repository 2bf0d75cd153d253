# expect: joints[0].trajectory.moves[0].dwel_s: unknown key 'dwel_s'; allowed: duration_s, dwell_s, start_delay_s, target_rad; did you mean 'dwell_s'?
# at: 14:61
# tools: jointd jointsim
# an unknown key deep inside a joint (a typo of the optional dwell_s)
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwel_s: 0.5}]}
