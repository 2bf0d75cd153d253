# The simulated drives of config/hil-two-buses.yaml: one jointd-simdrive process per interface
# (vcan0 and vcan1) runs this file, three nodes each (node-IDs 1, 2, 3), lock-step, every node the
# nominal pendulum of the paper's move. Units as tests/hil/data/simdrive-paper.yaml: 2^20
# increments per revolution, 10 N·m rated torque; the friendly drive with statusword bit 12.
mode: lockstep
period_s: 0.001
# The drive's own SYNC watchdog, far above config/hil-two-buses.yaml's 1 s feedback budget: a loaded
# host stalls the whole guest between two ticks (seen: 2 s and more at load average 13 on 2 cores),
# and a drive that stops itself then ends a run jointd had no reason to stop. These tests judge
# jointd's reactions, not the drive's watchdog (hil.faults_over_vcan does that).
sync_timeout_s: 10.0
heartbeat_ms: 0
plant_substeps: 10
nodes:
  - node_id: 1
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - node_id: 2
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  - node_id: 3
    rated_torque_mnm: 10000
    increments_per_revolution: 1048576
    plant: {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
