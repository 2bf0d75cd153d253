# The paper's drive (simdrive-paper.yaml) answering SYNC at its next internal cycle: the synchronous
# TPDOs (sampled at the SYNC) go out 0.3..1 ms after it, uniform, seeded
# (docs/hil.md, hil.imperfect_drives_over_vcan).
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
behaviour:
  sync_answer_delay_min_s: 0.0003
  sync_answer_delay_max_s: 0.001
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
