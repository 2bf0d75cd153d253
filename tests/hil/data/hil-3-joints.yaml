# Three joints on one bus over vcan0 against tests/hil/data/simdrive-3-joints.yaml: the same loop
# as config/hil-paper.yaml (see its comments for the guest settings), each joint its own move.
controller: combined
control_period_s: 0.001
hold_s: 0.1
on_complete: quick_stop
realtime: {policy: none}
overrun: {max_consecutive: 0, max_in_window: 0}
backend: can
can:
  interface: vcan0
  bitrate_bit_s: 1000000   # 3 drives at 1 kHz need 106 % of 1 Mbit/s: vcan has no bitrate, a real bus would not do
  virtual: true            # so the timing budget is printed, not enforced (docs/config.md)
  feedback_budget_s: 0.2
  boot_timeout_s: 5.0
  sdo_timeout_s: 0.5
  state_timeout_s: 1.0
  heartbeat_producer_ms: 1000  # each drive's 0x1017: the default 10 ms (even 100 ms) is shorter than the loaded
                               #   guest's stalls (seen: heartbeat_lost at 100 ms, with 30..150 ms overruns)
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    trajectory: {moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 0.2}]}
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0}
  - name: elbow
    model: {inertia_kgm2: 0.5, damping_nms: 0.5, gravity_torque_nm: 2.0}
    gains: {kp_nm_per_rad: 20.0, kd_nms_per_rad: 5.0}
    trajectory: {moves: [{target_rad: -0.5, duration_s: 0.8, dwell_s: 0.2}]}
    drive: {node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 20.0}
  - name: wrist
    model: {inertia_kgm2: 0.2, damping_nms: 0.1, gravity_torque_nm: 0.5}
    gains: {kp_nm_per_rad: 8.0, kd_nms_per_rad: 1.0}
    trajectory: {moves: [{target_rad: 0.7, duration_s: 0.6, dwell_s: 0.5}]}
    drive: {node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 5.0}
