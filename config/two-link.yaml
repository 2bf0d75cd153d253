# The two-link arm of config/two-link.urdf (coupled rigid-body dynamics, docs/beyond-the-paper.md
# "An arm"), run by:  jointsim --config config/two-link.yaml [--format json]
#
# 1 kHz, the drive's one tick of command delay, no compensation. The paper's move per joint (one
# sine period of acceleration, smoothed at 30 Hz): shoulder 0 → 1.0 rad, elbow 0 → 0.5 rad, both
# T = 1 s from t = 0, then at rest: a 3 s run, 3001 samples. The feedforward is the arm's inverse
# dynamics (RNE through Orocos KDL); the second scenario gives the controller each joint's own
# pendulum instead (arm.controller_model: pendulums), what jointd could do without the URDF.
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
  - name: two-link
    title: "Two-link arm (config/two-link.urdf): shoulder 0 → 1 rad, elbow 0 → 0.5 rad, T = 1 s, delay 1 tick"
    controllers: [feedback, feedforward, combined]
    control_period_s: 0.001
    delay_ticks: 1
    plant_substeps: 10
    arm: *arm
    joints: *joints
  - name: two-link-pendulums
    title: "The same arm, the controller's model each joint's own pendulum (I = M_jj(0), mgl_e = |g_j| at π/2)"
    controllers: [combined]
    control_period_s: 0.001
    delay_ticks: 1
    plant_substeps: 10
    arm: {urdf: two-link.urdf, base_link: base_link, tip_link: tool, controller_model: pendulums}
    joints: *joints
