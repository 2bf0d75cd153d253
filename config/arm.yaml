# A deployment on a real arm: one CiA 402 drive in cyclic synchronous torque mode on can0.
# Before the first run set, for each joint, drive.node_id and drive.increments_per_revolution
# (the encoder's counts per joint revolution, after any gearbox), and the limits the
# joint may safely see (limits.max_torque_nm is required); measure or identify the model
# (docs/config.md). Bring the interface up first:
#   ip link set can0 up type can bitrate 1000000
# Then:  jointd --check-config config/arm.yaml && jointd --config config/arm.yaml

controller: combined
control_period_s: 0.001
hold_s: 1.0
on_complete: hold              # keep the arm up at the target until SIGTERM: without brakes it falls when disabled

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

flight_recorder:
  directory: /var/lib/jointd/flight
  pre_fault_s: 5.0
  post_fault_s: 0.5

backend: can
can:
  interface: can0
  bitrate_bit_s: 1000000
  feedback_budget_s: 0.0005    # half the period: the TPDOs of a drive at 1 Mbit/s take ~0.25 ms
  boot_timeout_s: 2.0
  sdo_timeout_s: 0.2
  state_timeout_s: 0.5
  heartbeat_producer_ms: 100
  nmt_on_stop: pre_operational

faults:                        # docs/faults.md: every fault, its detection bound and reaction
  controlled_stop_s: 0.5       # controlled stop: ramp to the gravity-holding torque over this, then disable
  auto_retries: 0              # fault reset and resume from the measured position this many times
  reactions:                   # quick_stop | disable | controlled_stop (the defaults shown)
    stop_requested: controlled_stop
    following_error: controlled_stop

joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory:
      moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.0}]
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits:                    # every key optional but max_torque_nm (docs/config.md, docs/faults.md)
      max_torque_nm: 10.0      # saturation: every command, and the drive's RPDO
      max_torque_rate_nm_s: 10000.0
      min_position_rad: -0.5   # soft limits: outside is a fault
      max_position_rad: 1.5
      max_velocity_rad_s: 4.0
      max_following_error_rad: 0.2
