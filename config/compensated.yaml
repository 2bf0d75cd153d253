# The paper's combined controller on a real loop's timing, compensated: 1 kHz zero-order hold and
# one tick of command delay (what a CiA 402 drive has), nominal model (plant = model, I = 1.0).
# Run by: jointsim --config config/compensated.yaml [--format json]
#
# `compensation` makes the trajectory table hold, for tick k, the inverse dynamics averaged over
# the interval [t_{k+1}, t_{k+2}) on which that tick's torque will act, and makes the PD act on
# the state predicted one tick ahead with the model and the torque already sent (see
# docs/beyond-the-paper.md, "Discretisation and delay"). Goal: E_max ≤ 1e-5 rad for T = 1 and
# T = 0.5 s, 100× below the paper's combined rows (1.0e-3, 1.3e-3 rad).
# All keys are documented in docs/config.md.

anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
  move_T1: &move_T1
    moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]
  move_T05: &move_T05
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]

scenarios:
  - name: compensated-T1
    title: "Compensated, delay 1 tick, I = 1.0 kg·m², T = 1 s"
    controllers: [combined]
    control_period_s: 0.001
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: compensated-T05
    title: "Compensated, delay 1 tick, I = 1.0 kg·m², T = 0.5 s"
    controllers: [combined]
    control_period_s: 0.001
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
