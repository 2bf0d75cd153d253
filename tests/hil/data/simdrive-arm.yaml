# One jointd-simdrive for config/hil-arm.yaml: six nodes on two interfaces (node-IDs 1, 2, 3 on
# vcan0 and on vcan1), one coupled arm behind them, the URDF jointd's config names (config/arm.urdf,
# a UR5), lock-step: the first SYNC of each cycle on either bus steps the arm
# (hal/simdrive/arm_plant.hpp). Every node starts at rest where config/hil-arm.yaml's trajectories
# start (a stable hanging equilibrium). Rated torques per joint as config/hil-arm.yaml says.
# Timing settings as tests/hil/data/simdrive-two-buses.yaml (see its comments).
mode: lockstep
period_s: 0.001
sync_timeout_s: 10.0
heartbeat_ms: 0
plant_substeps: 10
arm: {urdf: ../../../config/arm.urdf, base_link: base_link, tip_link: tool0}
nodes:
  - {interface: vcan0, node_id: 1, joint: shoulder_pan, rated_torque_mnm: 10000, increments_per_revolution: 1048576,
     initial_position_rad: 0.0}
  - {interface: vcan0, node_id: 2, joint: shoulder_lift, rated_torque_mnm: 50000, increments_per_revolution: 1048576,
     initial_position_rad: 1.5707963267948966}
  - {interface: vcan0, node_id: 3, joint: elbow, rated_torque_mnm: 20000, increments_per_revolution: 1048576,
     initial_position_rad: 0.0}
  - {interface: vcan1, node_id: 1, joint: wrist_1, rated_torque_mnm: 5000, increments_per_revolution: 1048576,
     initial_position_rad: -1.799763047873803}
  - {interface: vcan1, node_id: 2, joint: wrist_2, rated_torque_mnm: 200, increments_per_revolution: 1048576,
     initial_position_rad: -1.5707963267948966}
  - {interface: vcan1, node_id: 3, joint: wrist_3, rated_torque_mnm: 10, increments_per_revolution: 1048576,
     initial_position_rad: 0.0}
