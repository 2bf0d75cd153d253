# The paper's drive (simdrive-paper.yaml) at a 20 ms SYNC period with CANopenNode's SYNC consumer:
# from the first SYNC on, no SYNC for 1.5 x 0x1006 (30 ms once jointd writes 0x1006 = 20000 us)
# -> EMCY 0x8100 and pre-operational, as CANopenNode's Linux reference device does
# (docs/hil.md, hil.strict-watchdog_over_vcan). 20 ms rather than 1 ms: the guest's timers jitter
# by milliseconds, which a 1.5 ms watchdog would see as lost SYNCs on every run.
mode: lockstep
period_s: 0.02
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
behaviour:
  strict_sync_watchdog: true
  sync_watchdog_factor: 1.5
  sync_error_behaviour: pre_operational
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
