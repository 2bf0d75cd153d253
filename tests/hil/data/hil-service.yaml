# jointd in service mode over vcan0 against jointd-simdrive (tests/hil/service_over_vcan.sh):
# the CiA 402 master, one drive at node 1, commands on a control socket.
controller: combined
control_period_s: 0.001
mode: service
realtime: {policy: none}       # the guest's one CPU (docs/design.md)
overrun: {max_consecutive: 0, max_in_window: 0}
flight_recorder: {directory: ""}
backend: can
can:
  interface: vcan0
  feedback_budget_s: 0.2
  boot_timeout_s: 5.0
  sdo_timeout_s: 0.5
  state_timeout_s: 1.0
  heartbeat_producer_ms: 1000  # each drive's 0x1017: the default 10 ms (even 100 ms) is shorter than the loaded
                               #   guest's stalls (seen: heartbeat_lost at 100 ms, with 30..150 ms overruns)
compensation: {delay_ticks: 1}
faults: {controlled_stop_s: 0.2}
service:
  socket_path: /tmp/jointd-hil-service.sock
joints:
  - name: shoulder
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    drive: {node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 10.0, min_position_rad: -0.5, max_position_rad: 1.5, max_following_error_rad: 0.2}
