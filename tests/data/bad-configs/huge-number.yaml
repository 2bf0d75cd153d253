# expect: joints[0].trajectory.moves[0].target_rad: expected a number, got '1e999'; allowed: a finite number in [-100, 100]
# at: 14:39
# tools: jointd jointsim
# a number beyond double (1e999 reads as no number at all)
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1e999, duration_s: 1.0}]}
