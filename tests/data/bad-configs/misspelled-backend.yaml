# expect: backnd: unknown key 'backnd'; did you mean 'backend'? (a required key, not given)
# at: 8:1
# tools: jointd jointsim
# a misspelled backend: still a jointd config, and jointsim reads it as one
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backnd: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
