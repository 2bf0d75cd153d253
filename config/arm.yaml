# A deployment on a real arm: six CiA 402 drives in cyclic synchronous torque mode, three on each
# of two CAN buses (can0: shoulder and elbow, can1: the wrist), node-IDs 1..3 on each. Before the
# first run set, for each joint, drive.node_id, drive.increments_per_revolution (the encoder's
# counts per motor revolution) and gear_ratio, and the limits the joint may safely see
# (limits.max_torque_nm is required), and the arm's URDF (arm:, below; docs/config.md). jointd
# configures each drive at every start from its drive: block; docs/drives.md says what it writes
# and how to set each key from the drive's manual. Every can: key, and every drive: key on the
# first joint, is shown with its default. Bring the interfaces up first:
#   ip link set can0 up type can bitrate 1000000 && ip link set can1 up type can bitrate 1000000
# Then:  jointd --check-config config/arm.yaml && jointd --config config/arm.yaml
#
# Why two buses and the compact mapping (docs/drives.md, "The bus timing budget"): with
# docs/design.md's default mapping a joint costs 335 bits per cycle, and three joints at 1 kHz
# are 106 % of a 1 Mbit/s bus (refused). The compact mapping costs 210, so each bus carries, as
# `jointd --check-config config/arm.yaml` prints it:
#   bus can0: 3 drives at 1000 Hz, 1 Mbit/s: cycle 685 bits = 68.5 % of the period (SYNC 55,
#     TPDOs 405, RPDOs 225), average load 68.5 %; latency chain 0.935 ms of the 1 ms period
#     (drive latency 0.2 ms, compute 0.05 ms); 6 event-driven PDO(s) sent on change, not counted
#   bus can1: the same
# under the 70 % warning. A fourth joint on a bus, a slower drive (drive_latency_s above 0.265 ms)
# or a sync_counter_overflow (SYNC 65 bits: 69.5 %) leaves little or no room: the latency chain
# must end before the next SYNC.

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
  buses:                       # one entry per CAN interface; each joint's drive.bus names one
    - {name: can0, interface: can0, bitrate_bit_s: 1000000}   # sync_counter_overflow: 0x1019 when given (2..240)
    - {name: can1, interface: can1, bitrate_bit_s: 1000000}   # virtual: false (true for vcan: the budget is a note)
  # feedback_budget_s: 0.00066 # leave out: derived, SYNC + the bus's TPDOs (0.46 ms) + drive_latency_s
  drive_latency_s: 0.0002      # a drive's SYNC → first TPDO reaction, for the derived budget and the latency chain
  boot_timeout_s: 2.0          # for the boot-up after NMT reset communication (then once more after reset node)
  sdo_timeout_s: 0.2
  sdo_retries: 2               # an SDO without an answer is sent again this often
  state_timeout_s: 0.5
  mode_switch_timeout_s: 5.0   # 0x6061 polled until it shows CST (10)
  heartbeat_producer_ms: 100   # each drive's 0x1017 (default 10; 0: the drives send none)
  tpdo_event_timer_ms: 10      # each event-driven TPDO's 0x18xx:05: the compact mapping's statusword at least every 10 ms
  tpdo_inhibit_time_100us: 0   # each event-driven TPDO's 0x18xx:03
  rpdo_deadline_periods: 100   # each synchronous RPDO's 0x14xx:05 (the drive's deadline, where it has one): 100 ms at 1 kHz
  emcy_inhibit_time_100us: 100 # each drive's 0x1015: at most one EMCY per 10 ms
  master_node_id: 127          # jointd's own heartbeat on 0x77F on every bus; no drive may use this node-ID
  master_heartbeat_ms: 100     # jointd's heartbeat period (0: none)
  drive_consumer_time_ms: 300  # each drive's 0x1016:01: stop (abort_connection_option) 300 ms after jointd's last heartbeat
  nmt_on_stop: pre_operational

faults:                        # docs/faults.md: every fault, its detection bound and reaction
  controlled_stop_s: 0.5       # controlled stop: decelerate to rest over at least this, hold, then disable
  auto_retries: 0              # fault reset and resume from the measured position this many times
  reactions:                   # quick_stop | disable | controlled_stop (the defaults shown)
    stop_requested: controlled_stop
    following_error: controlled_stop

# The arm's rigid-body model: config/arm.urdf (a UR5 from Universal Robots' published parameters;
# replace it with your arm's URDF). The joints below are its driven joints, by name and in chain
# order; their limits default to the URDF's <limit> and may only be tighter (docs/config.md).
# Gains: each joint's loop at about 10 rad/s, critically damped, for the UR5's inertia about each
# joint (as config/hil-arm.yaml, which runs them against the simulated arm): retune for your arm.
arm: {urdf: arm.urdf, base_link: base_link, tip_link: tool0}

joints:
  - name: shoulder_pan
    gains: {kp_nm_per_rad: 17.5, kd_nms_per_rad: 3.5}
    trajectory:
      moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 1.0}]
    drive:
      bus: can0
      node_id: 1
      increments_per_revolution: 1048576  # per motor revolution
      gear_ratio: 1.0              # motor revolutions per joint revolution
      direction: 1                 # -1: the drive's positive sense is the joint's negative
      position_offset_inc: 0       # the encoder reading at θ = 0 (or zero_at_start: true)
      zero_at_start: false
      velocity_unit: auto          # 0x60A9 if the drive has it, else increments/s; or increments_per_s | rpm | 0x00B44700
      rated_torque_mnm: 0          # 0: read 0x6076; > 0: write it (drives that ship with 0)
      # expected_vendor_id: 0x0000029C     # 0x1018:01, refused when different (not checked when left out)
      # expected_product_code: 0x00001234  # 0x1018:02
      follows_command_bit: true    # wait for statusword bit 12 in CST; false for drives without it
      # quick_stop_option_code: 2  # 0x605A, written only when given
      abort_connection_option: quick_stop  # 0x6007: none | fault | disable_voltage | quick_stop
      write_max_torque: true       # 0x6072 from limits.max_torque_nm
      mapping: compact             # docs/drives.md: target torque every SYNC, controlword on change;
                                   # position and velocity every SYNC, statusword on change
    limits:                    # every key optional but max_torque_nm (docs/config.md, docs/faults.md)
      max_torque_nm: 150.0      # saturation: every command, and the drive's RPDO
      max_torque_rate_nm_s: 10000.0
      min_position_rad: -0.5   # soft limits: outside is a fault
      max_position_rad: 1.5
      max_velocity_rad_s: 3.0
      max_following_error_rad: 0.2
  - name: shoulder_lift
    gains: {kp_nm_per_rad: 358, kd_nms_per_rad: 72}
    trajectory:
      moves: [{target_rad: 0.5, duration_s: 1.0, dwell_s: 1.0}]
    drive: {bus: can0, node_id: 2, increments_per_revolution: 1048576, gear_ratio: 1.0, mapping: compact}
    limits: {max_torque_nm: 150.0, max_torque_rate_nm_s: 10000.0, min_position_rad: -0.5, max_position_rad: 1.5,
             max_velocity_rad_s: 3.0, max_following_error_rad: 0.2}
  - name: elbow
    gains: {kp_nm_per_rad: 71, kd_nms_per_rad: 14}
    trajectory:
      moves: [{target_rad: 0.5, duration_s: 1.0, dwell_s: 1.0}]
    drive: {bus: can0, node_id: 3, increments_per_revolution: 1048576, gear_ratio: 1.0, mapping: compact}
    limits: {max_torque_nm: 150.0, max_torque_rate_nm_s: 10000.0, min_position_rad: -0.5, max_position_rad: 1.5,
             max_velocity_rad_s: 3.0, max_following_error_rad: 0.2}
  - name: wrist_1
    gains: {kp_nm_per_rad: 1.93, kd_nms_per_rad: 0.39}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    drive: {bus: can1, node_id: 1, increments_per_revolution: 1048576, gear_ratio: 1.0, mapping: compact}
    limits: {max_torque_nm: 28.0, max_torque_rate_nm_s: 10000.0, min_position_rad: -0.5, max_position_rad: 1.5,
             max_velocity_rad_s: 3.0, max_following_error_rad: 0.2}
  - name: wrist_2
    gains: {kp_nm_per_rad: 0.42, kd_nms_per_rad: 0.084}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    drive: {bus: can1, node_id: 2, increments_per_revolution: 1048576, gear_ratio: 1.0, mapping: compact}
    limits: {max_torque_nm: 28.0, max_torque_rate_nm_s: 10000.0, min_position_rad: -0.5, max_position_rad: 1.5,
             max_velocity_rad_s: 3.0, max_following_error_rad: 0.2}
  - name: wrist_3
    gains: {kp_nm_per_rad: 0.015, kd_nms_per_rad: 0.003}
    trajectory:
      moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 1.0}]
    drive: {bus: can1, node_id: 3, increments_per_revolution: 1048576, gear_ratio: 1.0, mapping: compact}
    limits: {max_torque_nm: 28.0, max_torque_rate_nm_s: 10000.0, min_position_rad: -0.5, max_position_rad: 1.5,
             max_velocity_rad_s: 3.0, max_following_error_rad: 0.2}
