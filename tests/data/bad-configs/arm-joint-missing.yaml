# expect: joints: lists 1 joint(s) but the chain base_link → tool of tests/data/bad-configs/../../../config/two-link.urdf drives 2 (shoulder, elbow): no entry for 'elbow'; allowed: every driven joint, in chain order
# at: 10:1
# tools: jointd jointsim
# the URDF drives shoulder and elbow; the config lists only shoulder
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
