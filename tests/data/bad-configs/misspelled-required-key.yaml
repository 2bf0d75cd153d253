# expect: control_perod_s: unknown key 'control_perod_s'; did you mean 'control_period_s'? (a required key, not given)
# at: 6:1
# tools: jointd jointsim
# a misspelled required key: named at its own line, not as the missing one at the top
controller: combined
control_perod_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
