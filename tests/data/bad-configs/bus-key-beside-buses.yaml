# expect: can.interface: with can.buses each bus has its own interface; allowed: put it in the buses' entries
# at: 10:3
# tools: jointd jointsim
# the one-bus key beside the list of buses
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can:
  interface: can0
  buses:
    - {name: left, interface: can0}
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    drive: {node_id: 1, increments_per_revolution: 1048576, bus: left}
    limits: {max_torque_nm: 10.0}
