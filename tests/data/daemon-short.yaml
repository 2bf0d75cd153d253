# A short jointd run for the tests: one 0.3 s move at 1 kHz on the in-process plant, with a
# 20 % inertia error and one tick of command delay so that every term of the loop matters.
controller: combined
control_period_s: 0.001
hold_s: 0.1
on_complete: quick_stop   # the run ends by itself (the default, hold, waits for SIGTERM)
realtime: {policy: ignore, priority: 80}
overrun: {max_consecutive: 0, max_in_window: 0}   # the tests judge behaviour, not this machine's timing
telemetry: {ring_capacity_samples: 4096}
backend: sim
sim: {delay_ticks: 1, plant_substeps: 10}
joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.2, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 0.3, dwell_s: 0.05}]}
  - name: elbow
    plant: {inertia_kgm2: 0.5, damping_nms: 0.2, gravity_torque_nm: 2.0}
    model: {inertia_kgm2: 0.5, damping_nms: 0.2, gravity_torque_nm: 2.0}
    gains: {kp_nm_per_rad: 30.0, kd_nms_per_rad: 5.0}
    trajectory: {initial_position_rad: 0.2, moves: [{target_rad: -0.4, duration_s: 0.2}]}
