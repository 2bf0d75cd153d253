# The paper's drive (simdrive-paper.yaml) on a lossy bus: the synchronous TPDOs of every 200th SYNC
# and of 0.2 % of the others (seeded) are not sent, and TPDO1 of every 70th SYNC comes twice
# (docs/hil.md, hil.imperfect_drives_over_vcan).
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
behaviour:
  skip_sync_every_n: 200
  skip_sync_probability: 0.002
  duplicate_tpdo_every_n: 70
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
