# The paper's trajectory over CAN: jointd's CiA 402 master, one drive at node-ID 1 on vcan0
# (jointd-simdrive in the hardware-in-the-loop tests, or any drive that follows docs/design.md's CiA 402
# facts), combined controller at 1 kHz, T = 1 s, nominal model. Run by the hil tests
# (tests/hil/, docs/hil.md):  jointd --config config/hil-paper.yaml

controller: combined
control_period_s: 0.001
hold_s: 0.2
on_complete: quick_stop        # the tests judge the run that ends by itself, as they see it on the bus

realtime:
  policy: none                 # the UML guest has one CPU: a FIFO loop would starve the drive (docs/design.md)
overrun:                       # the guest's timer jitter is milliseconds: overruns are expected and
  max_consecutive: 0           #   harmless here (0 turns a limit off), because the trajectory advances
  window_ticks: 1000           #   per answered SYNC and the simulated drive runs in lock-step
  max_in_window: 0

flight_recorder:               # after a fault, the telemetry around it in a file of its own
  directory: ../out/flight     # relative to this file: out/flight of the repository

backend: can
can:
  interface: vcan0
  bitrate_bit_s: 1000000
  feedback_budget_s: 0.2       # the guest's SYNC → TPDO round trip: 0.5 ms median, a few ms at worst
  boot_timeout_s: 5.0
  sdo_timeout_s: 0.5
  state_timeout_s: 1.0
  heartbeat_producer_ms: 1000  # each drive's 0x1017: the default 10 ms (even 100 ms) is shorter than the loaded
                               #   guest's stalls (seen: heartbeat_lost at 100 ms, with 30..150 ms overruns)
  nmt_on_stop: pre_operational

faults:                        # docs/faults.md: every fault, its detection bound and reaction
  controlled_stop_s: 0.5       # controlled stop: decelerate to rest over at least this, hold, then disable
  auto_retries: 0              # fault reset and resume from the measured position this many times
  reactions:                   # quick_stop | disable | controlled_stop (the defaults shown)
    stop_requested: controlled_stop
    following_error: controlled_stop

joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory:
      moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits:                    # every key optional but max_torque_nm (docs/config.md, docs/faults.md)
      max_torque_nm: 20.0      # saturation: every command, and the drive's RPDO
      max_torque_rate_nm_s: 10000.0
      min_position_rad: -0.5   # soft limits: outside is a fault
      max_position_rad: 1.5
      max_velocity_rad_s: 4.0
      max_following_error_rad: 0.2
