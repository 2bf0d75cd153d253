# expect: joints[0].drive.mapping: the TPDOs must carry statusword 0x6041 and position actual 0x6064 (docs/drives.md, "PDO mapping")
# at: 16:7
# tools: jointd jointsim
# a TPDO mapping the drive could send but jointd cannot run on: no statusword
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
      mapping:
        rpdos: [{objects: [0x60400010, 0x60710010]}]
        tpdos: [{objects: [0x60640020, 0x60770010]}]
      node_id: 1
      increments_per_revolution: 1048576
