# expect: joints[0].gains: expected a mapping of keys, got a list
# at: 13:12
# tools: jointd jointsim
# a list where a mapping belongs
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: [10.0, 10.0]
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
