# expect: joints[0].name: joint 'elbow' is driven joint 1 of the chain base_link → tool of tests/data/bad-configs/../../../config/two-link.urdf, not 0: the joints must be listed in chain order; allowed: the URDF's driven joints in chain order (shoulder, elbow): joint 0 here is 'shoulder'
# at: 11:5
# tools: jointd jointsim
# the URDF chain is shoulder, elbow: listed the other way round
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
joints:
  - name: elbow
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
