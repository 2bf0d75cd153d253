# hil.arm_over_vcan's released arm (tests/hil/arm_released.sh): the arm of simdrive-arm.yaml powered
# on at rest where config/hil-arm.yaml's moves end (every joint at its target), away from every
# equilibrium, and never enabled: no SYNC, no torque. Its own clock lets it fall from power-on
# (hal/simdrive/arm_plant.hpp), and the positions it reports by SDO must be those of the same arm
# integrated in-process (tests/hil/arm_fall.cpp, check_arm_fall.py). Nodes in the URDF's chain order.
mode: lockstep
period_s: 0.001
sync_timeout_s: 10.0
heartbeat_ms: 0
plant_substeps: 10
arm: {urdf: ../../../config/arm.urdf, base_link: base_link, tip_link: tool0}
nodes:
  - {interface: vcan0, node_id: 1, joint: shoulder_pan, rated_torque_mnm: 10000, increments_per_revolution: 1048576,
     initial_position_rad: 0.5}
  - {interface: vcan0, node_id: 2, joint: shoulder_lift, rated_torque_mnm: 50000, increments_per_revolution: 1048576,
     initial_position_rad: 1.8707963267948966}
  - {interface: vcan0, node_id: 3, joint: elbow, rated_torque_mnm: 20000, increments_per_revolution: 1048576,
     initial_position_rad: 0.4}
  - {interface: vcan1, node_id: 1, joint: wrist_1, rated_torque_mnm: 5000, increments_per_revolution: 1048576,
     initial_position_rad: -1.4997630478738029}
  - {interface: vcan1, node_id: 2, joint: wrist_2, rated_torque_mnm: 200, increments_per_revolution: 1048576,
     initial_position_rad: -1.2707963267948965}
  - {interface: vcan1, node_id: 3, joint: wrist_3, rated_torque_mnm: 10, increments_per_revolution: 1048576,
     initial_position_rad: 0.3}
