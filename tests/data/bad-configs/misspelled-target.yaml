# expect: joints[0].trajectory.moves[0].target: unknown key 'target'; did you mean 'target_rad'? (a required key, not given)
# at: 14:27
# tools: jointd jointsim
# target: for target_rad: the unit suffix left out
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target: 1.0, duration_s: 1.0}]}
