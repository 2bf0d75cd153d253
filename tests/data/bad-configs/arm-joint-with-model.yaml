# expect: joints[0].model: with arm: the joint's dynamics are the URDF's (arm.urdf; the simulated arm's: arm.plant_urdf); allowed: no model, model_file or plant
# at: 14:5
# tools: jointd jointsim
# with arm: a joint has no pendulum model of its own
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: sim
arm: {urdf: ../../../config/two-link.urdf, base_link: base_link, tip_link: tool}
joints:
  - name: shoulder
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - name: elbow
    gains: {kp_nm_per_rad: 100.0, kd_nms_per_rad: 20.0}
    trajectory: {moves: [{target_rad: 0.5, duration_s: 1.0}]}
