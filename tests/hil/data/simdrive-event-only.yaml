# The paper's drive (simdrive-paper.yaml) as an Elmo-style drive: event-driven TPDOs only on a change
# of their data (never on entering operational), the heartbeat only on its period (never at an NMT
# state change). With jointd's compact mapping the statusword TPDO2 is event-driven
# (docs/hil.md, hil.imperfect_drives_over_vcan).
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
behaviour:
  event_tpdos_on_start: false
  heartbeat_on_state_change: false
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
