# expect: learning: only for mode: service, where every run of a named trajectory of service.trajectories is a repetition (docs/operating.md); a oneshot run moves once and cannot bring the arm back to rest at the move's start for the next repetition; allowed: mode: service, or learning in a jointsim scenario config (config/adaptive.yaml)
# at: 9:1
# tools: jointd jointsim
# learning in a oneshot run (jointd learns across the repetitions of a named service trajectory)
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
learning: {repetitions: 3}
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
