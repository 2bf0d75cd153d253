# Six joints on two CAN buses in one 1 kHz loop: joints 1-3 on vcan0 and joints 4-6 on vcan1,
# node-IDs 1, 2, 3 on each bus (node-IDs are unique per bus, not across buses). Every joint runs
# the paper's move (1.0 rad in duration_s 1.0 after the default start delay, duration_s/2), the
# nominal model and the combined controller, against a drive that follows docs/design.md's
# CiA 402 facts with docs/design.md's default mapping, which jointd writes by SDO (docs/drives.md).
# The hil test hil.two_buses_over_vcan runs it against one jointd-simdrive process per interface
# (tests/hil/data/simdrive-two-buses.yaml); the guest settings are config/hil-paper.yaml's, see
# its comments. By hand (docs/hil.md):  jointd --config config/hil-two-buses.yaml
#
# Why both buses are `virtual: true`. The default mapping costs a joint RPDO1 (4 bytes, 95 bits)
# + TPDO1 (8 bytes, 135 bits) + TPDO2 (5 bytes, 105 bits) per cycle, worst case with stuffing,
# and each bus one SYNC (55 bits): three joints are 1060 bits per 1 ms, 106 % of a real
# 1 Mbit/s bus, which jointd's bus-timing check refuses. vcan has no bitrate: its frames take no
# wire time, so the budget that matters on a real bus does not exist here. `virtual: true` says
# exactly that: jointd prints each bus's load at 1 Mbit/s (what the same joints would cost on a
# real bus) and does not enforce it. Claiming a higher bitrate instead would not be true of any
# bus. A real arm uses the compact mapping or fewer joints per bus: config/arm.yaml.

controller: combined
control_period_s: 0.001
hold_s: 0.1
on_complete: quick_stop        # the test judges the run that ends by itself, as it sees it on the bus

realtime:
  policy: none                 # the UML guest has one CPU: a FIFO loop would starve the drives
overrun:                       # the guest's timer jitter is milliseconds; the trajectory advances
  max_consecutive: 0           #   per answered SYNC and the drives run in lock-step (docs/hil.md)
  window_ticks: 1000
  max_in_window: 0

flight_recorder:               # after a fault, the telemetry around it in a file of its own
  directory: ../out/flight     # relative to this file: out/flight of the repository

backend: can
can:
  buses:
    - {name: vcan0, interface: vcan0, bitrate_bit_s: 1000000, virtual: true}
    - {name: vcan1, interface: vcan1, bitrate_bit_s: 1000000, virtual: true}
  feedback_budget_s: 1.0       # the guest's SYNC → TPDO round trip is 0.5 ms median, a few ms at worst, but
                               #   a loaded host stalls the whole guest: at load average 10-17 on 2 cores
                               #   a 0.5 s gap was seen (docs/hil.md); the lock-step run does not mind waiting
  drive_consumer_time_ms: 3000 # each drive's 0x1016 on jointd's 100 ms heartbeat: the default 300 ms stopped
                               #   every drive mid-run when a loaded host stalled the guest (EMCY 0x8130)
  boot_timeout_s: 5.0
  sdo_timeout_s: 0.5
  state_timeout_s: 1.0
  heartbeat_producer_ms: 1000  # each drive's 0x1017: the default 10 ms, even 100 ms, is shorter than the
                               #   loaded guest's stalls (0.5 s seen, as for drive_consumer_time_ms)
  nmt_on_stop: pre_operational

joints:
  - name: j1
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
  - name: j2
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
  - name: j3
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
  - name: j4
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
  - name: j5
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
  - name: j6
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0, max_following_error_rad: 0.2}
