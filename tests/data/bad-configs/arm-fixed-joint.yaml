# expect: joints[1].name: joint 'tool_joint' is a fixed joint of tests/data/bad-configs/../../../config/two-link.urdf (between links link2 and tool): nothing to drive; allowed: the URDF's driven joints in chain order (shoulder, elbow): joint 1 here is 'elbow'
# at: 14:5
# tools: jointd jointsim
# a fixed joint of the URDF is not a joint jointd drives
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
  - name: tool_joint
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
