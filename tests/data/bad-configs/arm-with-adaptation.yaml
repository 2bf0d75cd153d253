# expect: adaptation: adaptation fits the pendulum's three parameters (I, b, mgl_e) per joint, and with arm: the model is the URDF's rigid-body dynamics, coupled across joints, which has no such parameters; allowed: no adaptation with arm: (learning: is per joint and model-free, and is allowed)
# at: 10:1
# tools: jointd jointsim
# adaptation fits a pendulum per joint: not with arm:
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
adaptation: {enabled: true}
joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
  - name: elbow
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
