# The six-joint arm (config/arm.urdf, a UR5) over vcan0 and vcan1 against ONE jointd-simdrive that
# serves all six nodes with one coupled plant (tests/hil/data/simdrive-arm.yaml: the same URDF, so
# the plant is the controller's model): the HIL test hil.arm_over_vcan, every joint's tracking
# within the CAN bound of jointsim on this same file (docs/hil.md). By hand:
#   jointd-simdrive --config tests/hil/data/simdrive-arm.yaml &   # its nodes name vcan0 and vcan1
#   jointd --config config/hil-arm.yaml
#
# The arm starts at rest in a stable equilibrium, hanging (shoulder_lift π/2, wrist_1 −1.79976 rad,
# wrist_2 −π/2; shoulder_pan and wrist_3 turn no mass against gravity): g(q) there is below 1e-14 N·m
# in every joint, so it stays put while jointd commissions the drives one by one (a drive not yet
# enabled applies no torque). Every joint moves by the paper's sine pulse from there and back is
# not asked: one move, then the test's quick stop.
# Gains: each joint's closed loop at about 10 rad/s, critically damped, from the arm's inertia about
# that joint at the start (M_jj: 0.175, 3.58, 0.710, 0.0193, 0.00422, 0.000150 kg·m²): kp = 100·M_jj,
# kd = 20·M_jj (at 30 rad/s jointsim's run of this file oscillated, wrist_1 up to 3.9 rad/s); the feedforward (the arm's inverse dynamics) does the rest. The wrists' inertias
# are the link's alone (the URDF has no rotor inertia), hence their small gains. Each drive's rated
# torque (0x6076, tests/hil/data/simdrive-arm.yaml) is chosen so that its ‰ resolution suits the
# joint's torques: wrist_3 needs 0.8 mN·m at most, and with 0x6076 = 100 mN·m its 0.1 mN·m steps
# over kp = 0.015 N·m/rad were 3e-3 rad of E_max (measured); 10 mN·m gives 0.01 mN·m steps and at
# most 0.33 N·m (its max_torque_nm 0.3).
# Guest settings as config/hil-two-buses.yaml (see its comments for each): both buses virtual.

controller: combined
control_period_s: 0.001
hold_s: 0.1
on_complete: quick_stop

realtime:
  policy: none
overrun:
  max_consecutive: 0
  window_ticks: 1000
  max_in_window: 0

flight_recorder:
  directory: ../out/flight

backend: can
can:
  buses:
    - {name: vcan0, interface: vcan0, bitrate_bit_s: 1000000, virtual: true}
    - {name: vcan1, interface: vcan1, bitrate_bit_s: 1000000, virtual: true}
  feedback_budget_s: 1.0
  drive_consumer_time_ms: 3000
  boot_timeout_s: 5.0
  sdo_timeout_s: 0.5
  state_timeout_s: 1.0
  heartbeat_producer_ms: 1000
  nmt_on_stop: pre_operational

arm: {urdf: arm.urdf, base_link: base_link, tip_link: tool0}

joints:
  - name: shoulder_pan
    gains: {kp_nm_per_rad: 17.5, kd_nms_per_rad: 3.5}
    trajectory: {initial_position_rad: 0.0, moves: [{target_rad: 0.5, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 50, max_following_error_rad: 0.2}
  - name: shoulder_lift
    gains: {kp_nm_per_rad: 358, kd_nms_per_rad: 72}
    trajectory: {initial_position_rad: 1.5707963267948966, moves: [{target_rad: 1.8707963267948966, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 150, max_following_error_rad: 0.2}
  - name: elbow
    gains: {kp_nm_per_rad: 71, kd_nms_per_rad: 14}
    trajectory: {initial_position_rad: 0.0, moves: [{target_rad: 0.4, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan0, node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 100, max_following_error_rad: 0.2}
  - name: wrist_1
    gains: {kp_nm_per_rad: 1.93, kd_nms_per_rad: 0.39}
    trajectory: {initial_position_rad: -1.799763047873803, moves: [{target_rad: -1.4997630478738029, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 1, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 28, max_following_error_rad: 0.2}
  - name: wrist_2
    gains: {kp_nm_per_rad: 0.42, kd_nms_per_rad: 0.084}
    trajectory: {initial_position_rad: -1.5707963267948966, moves: [{target_rad: -1.2707963267948965, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 2, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 5, max_following_error_rad: 0.2}
  - name: wrist_3
    gains: {kp_nm_per_rad: 0.015, kd_nms_per_rad: 0.003}
    trajectory: {initial_position_rad: 0.0, moves: [{target_rad: 0.3, duration_s: 1.0, dwell_s: 0.5}]}
    drive: {bus: vcan1, node_id: 3, increments_per_revolution: 1048576}
    limits: {max_torque_nm: 0.3, max_following_error_rad: 0.2}
