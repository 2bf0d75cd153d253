# Input saturation (the paper's future work) and time-scaling, on the paper's experiment:
# nominal model (plant = model, I = 1.0), 1 kHz, no command delay, T = 1 and 0.5 s, each run with
# the torque saturated to 30, 10 and 5 N·m (and unlimited, the paper's Tables I/III).
# Run by: jointsim --config config/saturation.yaml
#
# limits.max_torque_nm saturates every command (control/joint_limits.hpp, after the controller).
# A trajectory whose feedforward needs more than the limit is refused at start-up by default;
# here `torque_limit_policy: saturate` runs it anyway, to see what saturation does, and the
# `scaled-*` scenarios use `time_scale`: the move is slowed to the shortest duration that fits.
# All keys are documented in docs/config.md.

anchors:
  nominal: &nominal {inertia_kgm2: 1.0, damping_nms: 1.0, gravity_torque_nm: 1.0}
  paper_gains: &paper_gains {kp_nm_per_rad: 10.0, kd_nms_per_rad: 10.0}
  move_T1: &move_T1
    torque_limit_policy: saturate
    moves: [{target_rad: 1.0, duration_s: 1.0, dwell_s: 2.5}]
  move_T05: &move_T05
    torque_limit_policy: saturate
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  move_T05_scaled: &move_T05_scaled
    torque_limit_policy: time_scale
    moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  all_controllers: &all_controllers [feedback, feedforward, combined]

scenarios:
  - name: sat-T1-none
    title: "T = 1 s, no torque limit"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1}]
  - name: sat-T1-30
    title: "T = 1 s, |u| ≤ 30 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1, limits: {max_torque_nm: 30.0}}]
  - name: sat-T1-10
    title: "T = 1 s, |u| ≤ 10 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1, limits: {max_torque_nm: 10.0}}]
  - name: sat-T1-5
    title: "T = 1 s, |u| ≤ 5 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T1, limits: {max_torque_nm: 5.0}}]
  - name: sat-T05-none
    title: "T = 0.5 s, no torque limit"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05}]
  - name: sat-T05-30
    title: "T = 0.5 s, |u| ≤ 30 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05, limits: {max_torque_nm: 30.0}}]
  - name: sat-T05-10
    title: "T = 0.5 s, |u| ≤ 10 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05, limits: {max_torque_nm: 10.0}}]
  - name: sat-T05-5
    title: "T = 0.5 s, |u| ≤ 5 N·m"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05, limits: {max_torque_nm: 5.0}}]
  - name: scaled-T05-10
    title: "T = 0.5 s requested, |u| ≤ 10 N·m, time-scaled"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05_scaled, limits: {max_torque_nm: 10.0}}]
  - name: scaled-T05-5
    title: "T = 0.5 s requested, |u| ≤ 5 N·m, time-scaled"
    controllers: *all_controllers
    joints: [{plant: *nominal, model: *nominal, gains: *paper_gains, trajectory: *move_T05_scaled, limits: {max_torque_nm: 5.0}}]
  # The same with 0.5 N·m of the limit kept for the feedback: the combined controller no longer saturates.
  - name: scaled-T05-10-reserve
    title: "T = 0.5 s requested, |u| ≤ 10 N·m, time-scaled with 0.5 N·m feedback reserve"
    controllers: *all_controllers
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        limits: {max_torque_nm: 10.0}
        trajectory:
          torque_limit_policy: time_scale
          feedback_reserve_nm: 0.5
          moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
  # Everything a real 1 kHz CAN loop has: one tick of delay, compensated, a 10 N·m limit, time-scaled.
  - name: realloop-T05-10
    title: "T = 0.5 s requested, |u| ≤ 10 N·m time-scaled (0.5 N·m reserve), delay 1, compensated"
    controllers: *all_controllers
    delay_ticks: 1
    compensation: {delay_ticks: 1}
    joints:
      - plant: *nominal
        model: *nominal
        gains: *paper_gains
        limits: {max_torque_nm: 10.0}
        trajectory:
          torque_limit_policy: time_scale
          feedback_reserve_nm: 0.5
          moves: [{target_rad: 1.0, duration_s: 0.5, dwell_s: 3.25}]
