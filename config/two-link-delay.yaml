# The two-link arm of config/two-link.urdf under 0, 1 and 2 ticks of command delay, each without
# and with delay compensation (docs/beyond-the-paper.md, "Delay compensation on the arm"), run by:
#   jointsim --config config/two-link-delay.yaml [--format json]
#
# config/two-link.yaml's arm, gains and moves (shoulder 0 → 1.0 rad, elbow 0 → 0.5 rad, T = 1 s,
# 3 s at 1 kHz). With compensation the tables are advanced by the delay and the feedback acts on
# the whole arm's state predicted over the torques in flight (src/control/arm_predictor.hpp).
# All keys are documented in docs/config.md.

anchors:
  arm: &arm {urdf: two-link.urdf, base_link: base_link, tip_link: tool}
  joints: &joints
    - name: shoulder
      gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
      trajectory:
        initial_position_rad: 0.0
        filter_cutoff_hz: 30.0
        moves: [{target_rad: 1.0, duration_s: 1.0, start_delay_s: 0.0, dwell_s: 2.0}]
    - name: elbow
      gains: {kp_nm_per_rad: 50.0, kd_nms_per_rad: 10.0}
      trajectory:
        initial_position_rad: 0.0
        filter_cutoff_hz: 30.0
        moves: [{target_rad: 0.5, duration_s: 1.0, start_delay_s: 0.0, dwell_s: 2.0}]

scenarios:
  - name: delay-0
    title: "Two-link arm, delay 0 ticks, no compensation"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    arm: *arm
    joints: *joints
  - name: delay-0-compensated
    title: "Two-link arm, delay 0 ticks, compensated"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 0
    plant_substeps: 10
    compensation: {delay_ticks: 0}
    arm: *arm
    joints: *joints
  - name: delay-1
    title: "Two-link arm, delay 1 tick, no compensation"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 1
    plant_substeps: 10
    arm: *arm
    joints: *joints
  - name: delay-1-compensated
    title: "Two-link arm, delay 1 tick, compensated"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 1
    plant_substeps: 10
    compensation: {delay_ticks: 1}
    arm: *arm
    joints: *joints
  - name: delay-2
    title: "Two-link arm, delay 2 ticks, no compensation"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 2
    plant_substeps: 10
    arm: *arm
    joints: *joints
  - name: delay-2-compensated
    title: "Two-link arm, delay 2 ticks, compensated"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 2
    plant_substeps: 10
    compensation: {delay_ticks: 2}
    arm: *arm
    joints: *joints
