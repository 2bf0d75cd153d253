# The paper's simulated drive as a real CiA 402 drive comes out of its box (`profile: as_shipped`,
# hal/simdrive/drive_profile.hpp; every behaviour spelled out in config/simdrive-as-shipped.yaml):
# an event-driven stored mapping of its own, 0x606C in 0.001 rpm (0x60A9), 0x6061 lagging 0x6060
# by 0.5 s, 0x42 expedited answers, a segmented 0x1008, a warning EMCY at boot, bit 12 only once
# 0x1006 and 0x60C2 are written, no SYNC watchdog, the consumer heartbeat jointd writes to 0x1016
# with its 0x6007 reaction. Node 1, lock-step, the nominal pendulum, units as for
# tests/hil/data/simdrive-paper.yaml: 2^20 increments per revolution, 10 N·m rated torque.
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
profile: as_shipped
behaviour:
  # The one change from the box: the motor's rated torque is in the drive (as after the vendor's
  # commissioning tool), since config/hil-paper.yaml, unchanged, has no drive.rated_torque_mnm
  # and the friendly drive's 0x6076 is read-only. 0x6076 = 0 until written: startup_failures.sh.
  rated_torque_written_by_master: false
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
