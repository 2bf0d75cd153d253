# tests/hil/data/simdrive-two-buses.yaml's three nodes as they come out of their box (`profile:
# as_shipped`, as tests/hil/data/simdrive-as-shipped.yaml: their own event-driven mapping, 0x606C
# in 0.001 rpm, 0x6061 lagging by 0.5 s, 0x42 answers, EMCY 0x8110 at boot, bit 12 only once 0x1006
# and 0x60C2 are written, no SYNC watchdog, a fault on losing jointd's heartbeat), for vcan1 in
# hil.two_buses_as-shipped_over_vcan, beside the friendly drives on vcan0: config/hil-two-buses.yaml
# must commission both kinds in one run. The same one change from the box as
# simdrive-as-shipped.yaml: 0x6076 = 10 N·m is in the drive already.
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5    # as shipped there is no SYNC watchdog: this only ends a stop without SYNC
heartbeat_ms: 0
plant_substeps: 10
profile: as_shipped
behaviour:
  rated_torque_written_by_master: false
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - node_id: 2
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - node_id: 3
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
