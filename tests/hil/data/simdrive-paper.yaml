# The simulated drive of the paper's trajectory over vcan: node 1, the nominal pendulum, lock-step
# (deterministic in the guest). Units as config/hil-paper.yaml expects: 2^20 increments per
# revolution, rated torque 10 N·m.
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
    initial_position_rad: 0.0
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
