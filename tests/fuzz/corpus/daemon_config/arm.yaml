# A deployment on a real arm: one CiA 402 drive in cyclic synchronous torque mode on can0.
# Before the first run set, for each joint, drive.node_id and drive.increments_per_revolution
# (the encoder's counts per joint revolution, after any gearbox), and a torque_limit_nm the joint
# may safely see; measure or identify the model (docs/config.md). Bring the interface up first:
#   ip link set can0 up type can bitrate 1000000
# Then:  jointd --check-config config/arm.yaml && jointd --config config/arm.yaml

controller: combined
control_period_s: 0.001
hold_s: 1.0

realtime:
  policy: enforce
  priority: 80
  cpu_affinity: [1]

overrun:
  max_consecutive: 3
  window_ticks: 1000
  max_in_window: 10

telemetry:
  csv_path: /var/lib/jointd/telemetry.csv

backend: can
can:
  interface: can0
  bitrate_bit_s: 1000000
  feedback_budget_s: 0.0005    # half the period: the TPDOs of a drive at 1 Mbit/s take ~0.25 ms
  boot_timeout_s: 2.0
  sdo_timeout_s: 0.2
  state_timeout_s: 0.5
  heartbeat_producer_ms: 100
  stop: quick_stop
  nmt_on_stop: pre_operational

joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory:
      moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.0}]
    drive: {node_id: 1, increments_per_revolution: 1048576, torque_limit_nm: 10.0}
