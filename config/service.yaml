# jointd as a service on the in-process simulated plant: enables the joint, holds it where it is,
# and takes commands on a control socket (docs/operating.md):
#   jointd --config config/service.yaml &
#   jointctl --socket /tmp/jointd-control.sock move --joint 0 --to 0.5 --in 1.0
#   jointctl --socket /tmp/jointd-control.sock watch
controller: combined
control_period_s: 0.001
mode: service

realtime: {policy: ignore, priority: 80}
overrun: {max_consecutive: 3, window_ticks: 1000, max_in_window: 50}
telemetry: {ring_capacity_samples: 8192}
flight_recorder: {directory: ../out/flight}   # relative to this file: out/flight of the repository
backend: sim
sim: {delay_ticks: 1, plant_substeps: 2}
compensation: {delay_ticks: 1}   # the hold- and delay-compensated controller (docs/beyond-the-paper.md)

faults:
  controlled_stop_s: 0.5

service:
  socket_path: /tmp/jointd-control.sock
  move_while_moving: queue
  trajectories:
    - name: paper
      joints: [{joint: shoulder, moves: [{target_rad: 1.0, duration_s: 1.0, start_delay_s: 0.0}]}]
    - name: home
      joints: [{joint: shoulder, moves: [{target_rad: 0.0, duration_s: 1.0, start_delay_s: 0.0}]}]

joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 20.0, min_position_rad: -0.5, max_position_rad: 1.5, max_velocity_rad_s: 4.0,
             max_following_error_rad: 0.2}
