# expect: control_period_s: expected a number, got 'fast'; allowed: a finite number in [0.0001, 0.1]
# at: 6:19
# tools: jointd jointsim
# a word where a number belongs
controller: combined
control_period_s: fast
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
