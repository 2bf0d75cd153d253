# expect: joints[0].drive.velocity_unit: 0x60A9 code 0x00014700 is not one jointd converts; allowed: revolutions (0xB4) per second (0x03) or minute (0x47) times 10^-9 … 10^9 (0xFDB44700 = 0.001 rpm), increments_per_s, rpm
# at: 18:7
# tools: jointd jointsim
# metres per minute: a linear unit on a rotary joint
controller: combined
control_period_s: 0.001
realtime: {policy: none}
backend: can
can: {interface: vcan0}
joints:
  - model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0}]}
    limits: {max_torque_nm: 10.0}
    drive:
      node_id: 1
      increments_per_revolution: 1048576
      velocity_unit: 0x00014700
