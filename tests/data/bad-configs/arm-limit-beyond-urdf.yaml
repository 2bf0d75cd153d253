# expect: joints[1].limits.max_torque_nm: 45 is beyond the URDF's <limit effort> 30 for joint 'elbow'; allowed: at most 30
# at: 17:14
# tools: jointd jointsim
# a torque limit above the URDF's <limit effort="30">
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
  - name: elbow
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
    limits: {max_torque_nm: 45.0}
