# jointd on the in-process plant: two joints follow timed waypoints (as a planner such as MoveIt
# gives them), interpolated C² by one quintic per segment, then hold. Run by:
#   jointd --config config/waypoints.yaml          (until SIGTERM: on_complete hold)
#   jointsim --config config/waypoints.yaml        (offline: the tracking table)
# The path is checked at load against every position, velocity and torque limit. Every key is
# documented in docs/config.md ("arm_moves and waypoints").

controller: combined
control_period_s: 0.001
hold_s: 0.5
on_complete: controlled_stop
realtime: {policy: ignore}     # runs without SCHED_FIFO too (a warning)

backend: sim
sim: {delay_ticks: 0, plant_substeps: 2}

# Velocities not given are estimated (the mean of the slopes around a waypoint, 0 at a turn);
# accelerations are 0 at both ends and central differences of the velocities inside.
waypoints:
  - {t_s: 0.0, positions_rad: [0.0, 0.0]}
  - {t_s: 1.0, positions_rad: [0.5, 0.3]}
  - {t_s: 2.0, positions_rad: [1.0, 0.2], velocities_rad_s: [0.4, 0.0]}
  - {t_s: 3.0, positions_rad: [0.8, -0.2]}
  - {t_s: 4.0, positions_rad: [0.8, -0.2]}

joints:
  - name: shoulder
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    model: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
    limits: {max_torque_nm: 20.0, min_position_rad: -0.5, max_position_rad: 1.5, max_velocity_rad_s: 2.0,
             max_following_error_rad: 0.2}
  - name: elbow
    plant: {inertia_kgm2: 0.5, damping_nms: 0.5, gravity_torque_nm: 0.5}
    model: {inertia_kgm2: 0.5, damping_nms: 0.5, gravity_torque_nm: 0.5}
    gains: {kp_nm_per_rad: 10.0, kd_nms_per_rad: 5.0}
    limits: {max_torque_nm: 10.0, min_position_rad: -1.0, max_position_rad: 1.0, max_velocity_rad_s: 2.0,
             max_following_error_rad: 0.2}
