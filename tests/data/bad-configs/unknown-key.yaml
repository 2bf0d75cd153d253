# expect: overun: unknown key 'overun'; allowed: adaptation, anchors, arm, arm_moves, backend, can, compensation, control_period_s, controller, faults, flight_recorder, hold_s, joints, learning, mode, on_complete, overrun, realtime, service, sim, telemetry, waypoints; did you mean 'overrun'?
# at: 8:1
# tools: jointd jointsim
# an unknown top-level key (a typo of overrun)
controller: combined
control_period_s: 0.001
realtime: {policy: none}
overun: {max_consecutive: 0}
backend: sim
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
