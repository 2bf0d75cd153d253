# expect: faults.reactions.bus_off: controlled_stop needs working feedback and commands
# at: 9:15
# tools: jointd
# a controlled stop cannot ride out a bus that is gone
controller: combined
control_period_s: 0.001
backend: sim
faults:
  reactions: {bus_off: controlled_stop}
joints:
  - plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
