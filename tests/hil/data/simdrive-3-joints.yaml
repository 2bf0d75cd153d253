# Three simulated drives on one bus (nodes 1, 2, 3), lock-step, for tests/hil/data/hil-3-joints.yaml:
# each node's pendulum equals that joint's model there.
mode: lockstep
period_s: 0.001
sync_timeout_s: 0.5
heartbeat_ms: 0
plant_substeps: 10
# The friendly drive, but with statusword bit 12 in CST as real drives set it: jointd waits for it
# after enabling (joints[].drive.follows_command_bit, default true).
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - node_id: 2
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 0.5, damping_nms: 0.5, gravity_torque_nm: 2.0}
  - node_id: 3
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 0.2, damping_nms: 0.1, gravity_torque_nm: 0.5}
