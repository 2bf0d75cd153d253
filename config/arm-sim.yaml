# jointd on the in-process coupled plant: config/arm.yaml's six joints as the six-joint arm of
# config/arm.urdf (the UR5's published dynamic parameters; its sources are in the file), combined
# controller with the arm's RNE feedforward, every joint moving at once, then a controlled stop.
# Run by:  jointd --config config/arm-sim.yaml      offline:  jointsim --config config/arm-sim.yaml
# The limits are the URDF's <limit> (effort 150 N·m for the first three joints, 28 N·m for the
# wrists; velocity 3.15 rad/s) and the soft position limits of config/arm.yaml. The gains follow
# each joint's inertia (M_jj: 3.5 kg·m² at the base down to 1.5e-4 kg·m² at the last wrist).
# Every key is documented in docs/config.md.

controller: combined
control_period_s: 0.001
hold_s: 1.0
on_complete: controlled_stop

realtime:
  policy: ignore               # runs without SCHED_FIFO too (the plant is lock-step)

overrun:
  max_consecutive: 3
  window_ticks: 1000
  max_in_window: 50

faults:
  controlled_stop_s: 0.5

backend: sim
sim:
  delay_ticks: 1               # what the CANopen drives of config/arm.yaml have
  plant_substeps: 10

arm: {urdf: arm.urdf, base_link: base_link, tip_link: tool0}

joints:
  - name: shoulder_pan
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory:
      moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
  - name: shoulder_lift
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory:
      moves: [{target_rad: 0.5, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
  - name: elbow
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory:
      moves: [{target_rad: 0.5, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
  - name: wrist_1
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 1.0}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
  - name: wrist_2
    gains: {kp_nm_per_rad: 2.0, kd_nms_per_rad: 0.2}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
  - name: wrist_3
    gains: {kp_nm_per_rad: 0.1, kd_nms_per_rad: 0.01}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    limits: {min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
